// The grid of a foreign array (.npy/.npz/.h5/.mat written by other tools) stated on the command
// line: `--grid 'x:lo:hi:n,y:lo:hi:n'` and `--periodic NAME[,NAME]` (docs/formats.md).
#pragma once
#include <string>
#include <vector>

#include "hjtab/tables/grid.hpp"

namespace hjtab::formats {

struct ForeignGrid {
  // Replaces the grid the file or its sidecar states (node counts must match the array's shape);
  // a periodic axis's hi is the period end, as in a sidecar.
  std::vector<Axis> axes;
  // Axes (by name) made periodic, on top of what --grid, the sidecar or the file states.
  std::vector<std::string> periodic;
  bool empty() const { return axes.empty() && periodic.empty(); }
};

// Parses --grid and --periodic (either may be empty); throws kInvalidArgument naming the option
// and the bad field (n >= 2, lo < hi, finite numbers, unique names).
ForeignGrid parse_foreign_grid(const std::string& grid, const std::string& periodic);

}  // namespace hjtab::formats
