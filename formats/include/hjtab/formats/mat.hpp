// MATLAB .mat (matio), v5 and v7.3, in the helperOC/ToolboxLS layout: `data` (N1 x ... x Nd,
// column-major, situations/time last), `tau`, and the grid struct `g` (dim,min,max,N,dx,vs,bdry).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "hjtab/formats/foreign_grid.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::formats {

enum class MatVersion { kV5, kV73 };

struct MatWriteOptions {
  MatVersion version = MatVersion::kV5;
  std::string variable = "data";
  bool compress = false;
  std::string time_parameter;  // written as tau; empty: the one parameter if named t/time/tau
  bool grid_xs = false;        // also g.xs: per axis the node coordinates in the grid's shape
};

// Writes data, g, tau (when the one parameter is a time t/time/tau) or parameters +
// parameter_names, and `hjtab` (a char JSON description that makes the round trip exact).
void write_mat(const std::filesystem::path& path, const TableSet& set,
               const MatWriteOptions& o = {});
// Reads ours exactly, or a helperOC result: g gives the grid (bdry 'addGhostPeriodic' or a
// function handle, taken as non-periodic), data's trailing axis the situations, tau their times.
// max_memory: as read_h5 (checked on the declared dimensions before matio reads the data).
// Without g: `grid` (--grid) or the sidecar FILE.json, else refused with the sidecar to write.
TableSet read_mat(const std::filesystem::path& path, const std::string& variable = "data",
                  std::uint64_t max_memory = 0, const ForeignGrid& grid = {});

}  // namespace hjtab::formats
