// Fixed-dimension multilinear interpolation for the solver's hot loop: corner indices and
// weights of a point (periodic wrap, clamping or out-of-domain detection), no allocation.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "hjtab/error.hpp"
#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb {

template <std::size_t D>
class GridKernel {
 public:
  static constexpr std::size_t kCorners = std::size_t{1} << D;

  explicit GridKernel(const Grid& grid) {
    if (grid.ndim() != D)
      throw Error(ErrorCode::kInvalidArgument, "grid has " + std::to_string(grid.ndim()) +
                                                   " axes, the model has " + std::to_string(D) +
                                                   " states");
    for (std::size_t k = 0; k < D; ++k) {
      const Axis& a = grid.axis(k);
      lo_[k] = a.lo;
      inv_h_[k] = 1.0 / a.spacing();
      n_[k] = a.n;
      periodic_[k] = a.periodic;
      stride_[k] = grid.stride(k);
    }
  }

  // Corner indices and weights of y. A coordinate beyond a non-periodic axis is clamped when
  // `clamp`, otherwise the function returns false (y outside the domain) and fills nothing. A NaN
  // coordinate gives NaN weights (so the interpolated value is NaN and the caller's check sees
  // it) on defined corners: a NaN converted to an index would be undefined behaviour.
  bool corners(const double* y, bool clamp, std::size_t* idx, double* w) const {
    std::array<std::size_t, D> i0, i1;
    std::array<double, D> t;
    for (std::size_t k = 0; k < D; ++k) {
      double s = (y[k] - lo_[k]) * inv_h_[k];
      const double n = static_cast<double>(n_[k]);
      if (std::isnan(s) || (periodic_[k] && std::isinf(s))) {
        i0[k] = 0;
        i1[k] = n_[k] > 1 ? 1 : 0;
        t[k] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      if (periodic_[k]) {
        s -= n * std::floor(s / n);
        std::size_t i = static_cast<std::size_t>(s);
        if (i >= n_[k]) i = n_[k] - 1;  // s rounded up to n
        i0[k] = i;
        i1[k] = i + 1 == n_[k] ? 0 : i + 1;
        t[k] = s - static_cast<double>(i);
      } else {
        constexpr double kSlack = 1e-9;  // feet on the boundary up to rounding are inside
        if (s < 0.0) {
          if (!clamp && s < -kSlack) return false;
          s = 0.0;
        } else if (s > n - 1.0) {
          if (!clamp && s > n - 1.0 + kSlack) return false;
          s = n - 1.0;
        }
        std::size_t i = static_cast<std::size_t>(s);
        if (i > n_[k] - 2) i = n_[k] - 2;
        i0[k] = i;
        i1[k] = i + 1;
        t[k] = s - static_cast<double>(i);
      }
    }
    for (std::size_t c = 0; c < kCorners; ++c) {
      std::size_t flat = 0;
      double weight = 1.0;
      for (std::size_t k = 0; k < D; ++k) {
        const bool up = (c >> (D - 1 - k)) & 1u;
        flat += (up ? i1[k] : i0[k]) * stride_[k];
        weight *= up ? t[k] : 1.0 - t[k];
      }
      idx[c] = flat;
      w[c] = weight;
    }
    return true;
  }

  // Interpolated value of `values` at y; false (value untouched) when y is outside and !clamp.
  bool interpolate(const double* values, const double* y, bool clamp, double& value) const {
    std::array<std::size_t, kCorners> idx;
    std::array<double, kCorners> w;
    if (!corners(y, clamp, idx.data(), w.data())) return false;
    double s = 0.0;
    for (std::size_t c = 0; c < kCorners; ++c) s += w[c] * values[idx[c]];
    value = s;
    return true;
  }

  bool periodic(std::size_t k) const { return periodic_[k]; }
  double period(std::size_t k) const { return static_cast<double>(n_[k]) / inv_h_[k]; }

 private:
  std::array<double, D> lo_{}, inv_h_{};
  std::array<std::size_t, D> n_{}, stride_{};
  std::array<bool, D> periodic_{};
};

}  // namespace hjtab::hjb
