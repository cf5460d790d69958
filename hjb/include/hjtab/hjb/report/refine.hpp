// A finer solve of one situation of a built TableSet, from the spec its metadata records: the
// reference of the interpolation-error study where no closed form exists.
#pragma once
#include <cstddef>

#include "hjtab/hjb/problem.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::hjb::report {

// The grid with `factor` times as many cells per axis; every node of `grid` is a node of it.
Grid refined_grid(const Grid& grid, std::size_t factor);

// The grid with `factor` times fewer cells per axis, whose nodes are nodes of `grid`. Throws
// hjtab::Error (kUnsupported) naming the axis whose cell count `factor` does not divide.
Grid coarsened_grid(const Grid& grid, std::size_t factor);

// Re-solves situation k of `set` (written by `hjtab build`) on refined_grid(set.grid(), factor).
// Throws hjtab::Error (kUnsupported) when the metadata holds no spec to solve again.
Table solve_refined(const TableSet& set, std::size_t k, std::size_t factor,
                    const SolveObserver& observer = {});

// Re-solves situation k of `set` on `grid` (same spec and situation parameters).
Table solve_on_grid(const TableSet& set, std::size_t k, const Grid& grid,
                    const SolveObserver& observer = {});

}  // namespace hjtab::hjb::report
