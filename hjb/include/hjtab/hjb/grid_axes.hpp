// The per-axis numbers of a grid that the solvers' interpolation kernels read in their hot loops,
// and the one rule they share for locating a coordinate's cell.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb {

template <std::size_t D>
struct GridAxes {
  std::array<double, D> lo{}, inv_h{};
  std::array<std::size_t, D> n{}, stride{};
  std::array<bool, D> periodic{};

  explicit GridAxes(const Grid& grid) {
    if (grid.ndim() != D)
      throw Error(ErrorCode::kInvalidArgument, "grid has " + std::to_string(grid.ndim()) +
                                                   " axes, the model has " + std::to_string(D) +
                                                   " states");
    for (std::size_t k = 0; k < D; ++k) {
      const Axis& a = grid.axis(k);
      lo[k] = a.lo;
      inv_h[k] = 1.0 / a.spacing();
      n[k] = a.n;
      periodic[k] = a.periodic;
      stride[k] = grid.stride(k);
    }
  }

  // Whether coordinate y on axis k has no cell: NaN, or infinite on a periodic axis.
  bool unlocatable(std::size_t k, double y) const {
    return std::isnan(y) || (periodic[k] && std::isinf(y));
  }

  // The cell of a locatable coordinate y on axis k: lower node i (at most n - 2, or n - 1 on a
  // periodic axis, whose upper node is then 0) and fraction t. A non-periodic coordinate beyond
  // the axis is clamped when `clamp`, else false (feet on the boundary up to 1e-9 cells are in).
  bool locate(std::size_t k, double y, bool clamp, std::size_t& i, double& t) const {
    double s = (y - lo[k]) * inv_h[k];
    const double nd = static_cast<double>(n[k]);
    if (periodic[k]) {
      s -= nd * std::floor(s / nd);
      i = static_cast<std::size_t>(s);
      if (i >= n[k]) i = n[k] - 1;  // s rounded up to n
    } else {
      constexpr double kSlack = 1e-9;
      if (s < 0.0) {
        if (!clamp && s < -kSlack) return false;
        s = 0.0;
      } else if (s > nd - 1.0) {
        if (!clamp && s > nd - 1.0 + kSlack) return false;
        s = nd - 1.0;
      }
      i = static_cast<std::size_t>(s);
      if (i > n[k] - 2) i = n[k] - 2;
    }
    t = s - static_cast<double>(i);
    return true;
  }

  // The node after i on axis k (wrapping on a periodic axis).
  std::size_t next(std::size_t k, std::size_t i) const { return i + 1 == n[k] ? 0 : i + 1; }
};

}  // namespace hjtab::hjb
