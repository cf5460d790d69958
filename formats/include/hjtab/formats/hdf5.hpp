// HDF5 (libhdf5) <-> TableSet: one dataset per situation (chunked, optionally deflated), the grid
// and metadata as attributes; readable with h5py. Foreign files: one float dataset by name.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/foreign_grid.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::formats {

struct H5WriteOptions {
  ValueType value_type = ValueType::kFloat64;
  int deflate_level = 0;  // 0: no compression; 1..9: shuffle + deflate
};

// Datasets situation_<k> (attributes 'parameters', 'metadata'), coord_<k>; root attributes
// grid_min, grid_max, grid_n, grid_periodic, parameter_names (JSON) and hjtab (JSON description).
void write_h5(const std::filesystem::path& path, const TableSet& set, const H5WriteOptions& o = {});
// `variable` picks one dataset of a foreign file; empty: situation_<k>, else the only dataset.
// max_memory: bytes a read may need (0: the machine's memory); a larger declared array is
// refused before it is allocated. A foreign file's grid: `grid`, else the root attributes
// grid_min/grid_max (max = the last node, helperOC's convention), else the sidecar FILE.json;
// none is refused with the sidecar to write.
TableSet read_h5(const std::filesystem::path& path, const std::string& variable = "",
                 std::uint64_t max_memory = 0, const ForeignGrid& grid = {});

}  // namespace hjtab::formats
