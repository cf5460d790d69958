// Vectorised value and gradient queries with the onboard runtime's arithmetic (hjt_value):
// multilinear interpolation, periodic wrap, clamp + outside_slope x distance outside the box.
#pragma once
#include <cstddef>
#include <span>

#include "hjtab/tables/grid.hpp"

namespace hjtab::python {

// values[n] = V(points[n, :]); points row-major (count x ndim). Returns how many lay outside.
std::size_t query_values(const Grid& grid, std::span<const double> values, double outside_slope,
                         const double* points, std::size_t count, double* out);
// grad[n, k] = dV/dx_k at points[n, :] (the cell's slope; 0 along a clamped axis, plus the
// outside penalty's slope).
void query_gradients(const Grid& grid, std::span<const double> values, double outside_slope,
                     const double* points, std::size_t count, double* out);

}  // namespace hjtab::python
