// Fixed-dimension multilinear interpolation for the solver's hot loop: corner indices and
// weights of a point (periodic wrap, clamping or out-of-domain detection), no allocation.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "hjtab/error.hpp"
#include "hjtab/hjb/grid_axes.hpp"
#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb {

template <std::size_t D>
class GridKernel {
 public:
  static constexpr std::size_t kCorners = std::size_t{1} << D;

  explicit GridKernel(const Grid& grid) : g_(grid) {}

  // Corner indices and weights of y. A coordinate beyond a non-periodic axis is clamped when
  // `clamp`, otherwise the function returns false (y outside the domain) and fills nothing. A NaN
  // coordinate gives NaN weights (so the interpolated value is NaN and the caller's check sees
  // it) on defined corners: a NaN converted to an index would be undefined behaviour.
  bool corners(const double* y, bool clamp, std::size_t* idx, double* w) const {
    return corners(y, clamp, idx, w, [](std::size_t g) { return g; });
  }
  // As above with the axis-0 node indices passed through slab(g): a slab solver maps the global
  // index to its window's local slab (the one place the slab and whole-grid kernels differ).
  template <class SlabMap>
  bool corners(const double* y, bool clamp, std::size_t* idx, double* w, SlabMap&& slab) const {
    std::array<std::size_t, D> i0, i1;
    std::array<double, D> t;
    for (std::size_t k = 0; k < D; ++k) {
      if (g_.unlocatable(k, y[k])) {
        i0[k] = 0;
        i1[k] = g_.n[k] > 1 ? 1 : 0;
        t[k] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      if (!g_.locate(k, y[k], clamp, i0[k], t[k])) return false;
      i1[k] = g_.next(k, i0[k]);
    }
    i0[0] = slab(i0[0]);
    i1[0] = slab(i1[0]);
    for (std::size_t c = 0; c < kCorners; ++c) {
      std::size_t flat = 0;
      double weight = 1.0;
      for (std::size_t k = 0; k < D; ++k) {
        const bool up = (c >> (D - 1 - k)) & 1u;
        flat += (up ? i1[k] : i0[k]) * g_.stride[k];
        weight *= up ? t[k] : 1.0 - t[k];
      }
      idx[c] = flat;
      w[c] = weight;
    }
    return true;
  }

  // Interpolated value of `values` at y; false (value untouched) when y is outside and !clamp.
  bool interpolate(const double* values, const double* y, bool clamp, double& value) const {
    return interpolate(values, y, clamp, value, [](std::size_t g) { return g; });
  }
  template <class SlabMap>
  bool interpolate(const double* values, const double* y, bool clamp, double& value,
                   SlabMap&& slab) const {
    std::array<std::size_t, kCorners> idx;
    std::array<double, kCorners> w;
    if (!corners(y, clamp, idx.data(), w.data(), slab)) return false;
    double s = 0.0;
    for (std::size_t c = 0; c < kCorners; ++c) s += w[c] * values[idx[c]];
    value = s;
    return true;
  }

  bool periodic(std::size_t k) const { return g_.periodic[k]; }
  double period(std::size_t k) const { return static_cast<double>(g_.n[k]) / g_.inv_h[k]; }

 private:
  GridAxes<D> g_;
};

}  // namespace hjtab::hjb
