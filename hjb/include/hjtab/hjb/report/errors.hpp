// Interpolation and compression error measurements for reports: random off-grid points, the
// multilinear and Proposition 3 (Kuhn simplex) estimates, and the bound max|V_i - V_j| + c delta.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb::report {

// `count` points uniform in the grid's box (periodic axes over their full period), row-major.
std::vector<double> random_points(const Grid& grid, std::size_t count, std::uint64_t seed);

// Seed Proposition 3 on the Kuhn simplex of x's cell (the runtime's HJT_INTERP_SIMPLEX): the
// n + 1 vertices reached from the lower corner by stepping axes in decreasing fractional order,
// the simplex gradient, and the inverse-distance blend of V_i = V(x_i) + grad V . (x - x_i).
// `spread` receives max |V(x_i) - V(x_j)| over the simplex.
double simplex_estimate(const Grid& grid, std::span<const double> values, std::span<const double> x,
                        double* spread = nullptr);

// c of Proposition 3: the largest finite-difference gradient norm over the grid's cells.
double gradient_bound(const Grid& grid, std::span<const double> values);
// delta of Proposition 3: the largest distance between neighbouring nodes (the cell diagonal).
double cell_diagonal(const Grid& grid);

struct ErrorStats {
  double max = 0, mean = 0, rms = 0;
  std::size_t count = 0;
};
ErrorStats error_stats(const std::vector<double>& errors);

struct InterpolationStudy {
  std::vector<double> multilinear_errors, simplex_errors, bounds;  // one per point
  ErrorStats multilinear, simplex;
  double c = 0, delta = 0;
  std::size_t bound_violations = 0;  // points where the simplex error exceeds its bound
};

// |estimate - reference(x)| at `points` (row-major, grid.ndim() each).
InterpolationStudy interpolation_study(
    const Grid& grid, std::span<const double> values,
    const std::function<double(std::span<const double>)>& reference,
    const std::vector<double>& points);

struct CompressionStudy {
  double node_max = 0;               // max over every node of |decoded - raw|
  std::vector<double> point_errors;  // |interp(decoded) - interp(raw)| at the points
  ErrorStats points;
};
CompressionStudy compression_study(const Grid& grid, std::span<const double> raw,
                                   std::span<const double> decoded,
                                   const std::vector<double>& points);

// Counts of `values` in `bins` equal bins over [0, max]: the histograms of the report.
std::vector<std::size_t> histogram(const std::vector<double>& values, std::size_t bins, double max);

}  // namespace hjtab::hjb::report
