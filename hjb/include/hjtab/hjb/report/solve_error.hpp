// An a-posteriori estimate of a built situation's solve error max |V_h - V| over its nodes, from
// two coarser solves of its own spec (Richardson extrapolation with the observed order); used by
// `hjtab compress --tol auto` to spend the compression error as a fraction of it.
#pragma once
#include <cstddef>
#include <string>

#include "hjtab/hjb/problem.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::hjb::report {

struct SolveErrorEstimate {
  std::string method;          // "richardson, observed order" or "richardson, nominal order"
  std::size_t nodes_2h = 0;    // nodes of the grid with twice the spacing
  std::size_t nodes_4h = 0;    // 0: not solved (the cell counts are not divisible by 4)
  double diff_h_2h = 0;        // max |V_h - V_2h| over the 2h nodes (finite values only)
  double diff_2h_4h = 0;       // max |V_2h - V_4h| over the 4h nodes (NaN without the 4h solve)
  double observed_order = 0;   // log2(diff_2h_4h / diff_h_2h), both at the 4h nodes; NaN if none
  double order = 1;            // the order used: the observed one clamped to [0.5, 2], else nominal
  double estimate = 0;         // diff_h_2h / (2^order - 1)
};

// Solves situation k of `set` (written by `hjtab build`) again on the grids with 2x and, where
// every axis allows, 4x the spacing. Throws hjtab::Error (kUnsupported) when the metadata holds
// no spec or an axis's cell count is odd.
SolveErrorEstimate estimate_solve_error(const TableSet& set, std::size_t k,
                                        const SolveObserver& observer = {});

// The estimate from the three node-value arrays (the pure arithmetic, for tests): v_h on `h`,
// v_2h on coarsened_grid(h, 2), v_4h on coarsened_grid(h, 4) (empty: none, use nominal_order).
SolveErrorEstimate richardson_estimate(const Grid& h, const std::vector<double>& v_h,
                                       const std::vector<double>& v_2h,
                                       const std::vector<double>& v_4h, double nominal_order);

}  // namespace hjtab::hjb::report
