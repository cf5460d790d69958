// Format dispatch by file extension (.hjt .npy .npz .h5 .mat .xml .txt .bin) and the options of
// `hjtab convert`; reading validates, writing is atomic (no partial output on any failure).
#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "hjtab/formats/foreign_grid.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/mat.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::formats {

enum class FileFormat { kHjt, kNpy, kNpz, kH5, kMat, kXml, kText, kBinary };

// Throws kInvalidArgument naming the path and the extensions known.
FileFormat format_from_extension(const std::filesystem::path& path);
const char* format_name(FileFormat f);

struct ConvertOptions {
  std::string variable;  // read: array/dataset/variable of a foreign file; mat write: data name
  std::optional<std::size_t> situation;  // write only this situation
  std::string time_parameter;            // mat: the parameter written as tau
  ValueType value_type = ValueType::kFloat64;
  MatVersion mat_version = MatVersion::kV5;
  int npy_version = 1;
  bool fortran_order = false;  // .npy
  int compression = 0;         // h5 deflate level; npz/mat: compress when > 0
  bool mat_grid_xs = false;    // mat: also write g.xs (helperOC's ndgrid coordinates)
  std::string command;         // provenance of .hjt output
  std::uint64_t max_memory = 0;  // read: bytes an input may need (0: the machine's memory)
  ForeignGrid grid;              // read: --grid / --periodic of a foreign .npy .npz .h5 .mat
  // read .hjt: decodes the archival codecs (zfp, zstd) the runtime does not; the tools pass
  // hjtab::compress::decode (formats stays free of the codecs). Unset: such files are refused.
  std::function<std::vector<double>(const Grid&, std::uint32_t codec,
                                    std::span<const unsigned char> payload)>
      decode_archival;
};

TableSet read_table_set(const std::filesystem::path& path, const ConvertOptions& o = {});
void write_table_set(const std::filesystem::path& path, const TableSet& set,
                     const ConvertOptions& o = {});

// What the output format cannot hold, one line each (empty when nothing is lost).
std::vector<std::string> conversion_losses(FileFormat out, const TableSet& set,
                                           const ConvertOptions& o);

}  // namespace hjtab::formats
