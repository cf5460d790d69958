// NPY (numpy's array format, v1.0-3.0) and NPZ (a zip of .npy, via libzip): parse, encode, and
// TableSet <-> file with the grid as extra arrays (npz) or a JSON sidecar FILE.json (npy).
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/foreign_grid.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::formats {

// One parsed array: the raw bytes as stored plus what is needed to interpret them.
struct NpyArray {
  std::vector<std::size_t> shape;  // empty for a 0-d array
  bool fortran_order = false;
  char kind = 'f';  // 'f' float, 'i' int, 'u' unsigned, 'b' bool, 'S' bytes
  std::size_t item_size = 8;
  bool big_endian = false;
  std::vector<unsigned char> data;

  std::size_t count() const;               // number of elements
  std::vector<double> to_doubles() const;  // numeric kinds, in C order
  std::string to_text() const;             // kind 'S', 0-d or 1 element: the bytes up to a NUL
};

// Parses .npy bytes; throws hjtab::Error (kFormat) naming `name` and the field (magic, header,
// descr, shape, data length) on anything malformed, truncated or unsupported.
NpyArray parse_npy(std::span<const unsigned char> bytes, const std::string& name);

// Encodes values given in C order as float64 or float32, little-endian, `version` 1, 2 or 3;
// with fortran_order the values are stored column-major (and the header says so).
std::vector<unsigned char> encode_npy(const std::vector<double>& c_values,
                                      const std::vector<std::size_t>& shape, ValueType type,
                                      int version = 1, bool fortran_order = false);
std::vector<unsigned char> encode_npy_int64(const std::vector<long long>& values,
                                            const std::vector<std::size_t>& shape);
std::vector<unsigned char> encode_npy_bool(const std::vector<bool>& values);
std::vector<unsigned char> encode_npy_bytes(const std::string& text);  // 0-d '|S<n>'

struct NpyWriteOptions {
  ValueType value_type = ValueType::kFloat64;
  int version = 1;
  bool fortran_order = false;  // .npy only; npz arrays are always C order
  bool compress = false;       // npz: deflate instead of store
  bool sidecar = true;         // .npy: write FILE.json with the grid and metadata
};

// .npy holds one situation: a set with several is refused (kInvalidArgument) naming the count.
void write_npy(const std::filesystem::path& path, const TableSet& set,
               const NpyWriteOptions& o = {});
// Reads the array; the grid comes from `grid` (--grid) or the strict sidecar FILE.json, and an
// array with neither is refused with the sidecar to write (docs/formats.md).
TableSet read_npy(const std::filesystem::path& path, std::uint64_t max_memory = 0,
                  const ForeignGrid& grid = {});

// npz: value_<k> per situation, coord_<k>, grid_min/max/n/periodic, parameters, hjtab (JSON).
void write_npz(const std::filesystem::path& path, const TableSet& set,
               const NpyWriteOptions& o = {});
// `variable` picks one array of a foreign npz; empty: value_<k>, else the only array.
// An npz without --var must hold only value arrays and grid data (an extra member is refused by
// name), and a grid_n must equal the values' shape. max_memory as read_h5. A foreign npz's grid:
// `grid`, else grid_min/grid_max (max = the last node, helperOC's convention), else the sidecar
// FILE.json; none is refused with the sidecar to write.
TableSet read_npz(const std::filesystem::path& path, const std::string& variable = "",
                  std::uint64_t max_memory = 0, const ForeignGrid& grid = {});

}  // namespace hjtab::formats
