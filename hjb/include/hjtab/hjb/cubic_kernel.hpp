// Limited tensor-product cubic Lagrange interpolation for the second-order semi-Lagrangian
// option: 4 nodes per axis (shifted inward at non-periodic ends), applied axis by axis, each 1-D
// value clipped to the range of the two nodes bracketing the point (Bermejo-Staniforth limiter),
// widened by an eighth of the smaller second difference where both have one sign (a smooth
// extremum inside the cell, as in Suresh-Huynh's MP limiter). At a kink one second difference
// is ~0, so the value stays in the cell's range: the limiter falls back towards linear and no
// new extremum appears. Fixed-size arrays, no allocation.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/hjb/grid_axes.hpp"
#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb {

template <std::size_t D>
class CubicKernel {
 public:
  static constexpr std::size_t kPoints = [] {
    std::size_t p = 1;
    for (std::size_t k = 0; k < D; ++k) p *= 4;
    return p;
  }();

  // `limit` false drops the clipping (plain cubic Lagrange): only the tests use it, to show
  // the overshoot the limiter removes.
  explicit CubicKernel(const Grid& grid, bool limit = true) : g_(grid), limit_(limit) {}

  // The interpolated value of `values` at y; false (value untouched) when y is outside a
  // non-periodic axis and !clamp (GridKernel's rule, same slack). NaN coordinates give NaN.
  bool interpolate(const double* values, const double* y, bool clamp, double& value) const {
    std::array<std::array<std::size_t, 4>, D> idx;
    std::array<std::array<double, 4>, D> w;
    std::array<unsigned, D> at;  // position of the lower bracketing node in the 4-point stencil
    for (std::size_t k = 0; k < D; ++k) {
      const std::size_t n = g_.n[k];
      if (g_.unlocatable(k, y[k])) {
        value = std::numeric_limits<double>::quiet_NaN();
        return true;
      }
      std::size_t i;
      double t;
      if (!g_.locate(k, y[k], clamp, i, t)) return false;
      if (n < 4) {  // too few nodes for a cubic: linear on this axis
        const std::size_t i1 = g_.periodic[k] ? (i + 1) % n : i + 1;
        idx[k] = {i, i, i1, i1};
        w[k] = {0.0, 1.0 - t, t, 0.0};
        at[k] = 1;
        continue;
      }
      std::size_t b;  // first stencil node
      if (g_.periodic[k]) {
        b = (i + n - 1) % n;
        for (std::size_t q = 0; q < 4; ++q) idx[k][q] = (b + q) % n;
        at[k] = 1;
      } else {
        b = i == 0 ? 0 : std::min(i - 1, n - 4);
        for (std::size_t q = 0; q < 4; ++q) idx[k][q] = b + q;
        at[k] = static_cast<unsigned>(i - b);
      }
      const double x = t + at[k];  // position in stencil units, nodes at 0, 1, 2, 3
      w[k] = {-(x - 1) * (x - 2) * (x - 3) / 6.0, x * (x - 2) * (x - 3) / 2.0,
              -x * (x - 1) * (x - 3) / 2.0, x * (x - 1) * (x - 2) / 6.0};
      for (std::size_t q = 0; q < 4; ++q) idx[k][q] *= g_.stride[k];
    }
    // Gather the 4^D stencil values (axis 0 most significant), then reduce the last axis first.
    std::array<double, kPoints> buf;
    for (std::size_t m = 0; m < kPoints; ++m) {
      std::size_t flat = 0, r = m;
      for (std::size_t k = D; k-- > 0;) {
        flat += idx[k][r & 3u];
        r >>= 2;
      }
      buf[m] = values[flat];
    }
    std::size_t len = kPoints;
    for (std::size_t k = D; k-- > 0;) {
      len /= 4;
      const std::array<double, 4>& wk = w[k];
      const unsigned a = at[k];
      for (std::size_t m = 0; m < len; ++m) {
        const double* p = &buf[4 * m];
        double s = wk[0] * p[0] + wk[1] * p[1] + wk[2] * p[2] + wk[3] * p[3];
        if (limit_) {
          double lo = std::min(p[a], p[a + 1]), hi = std::max(p[a], p[a + 1]);
          // A smooth extremum inside the cell (both second differences of one sign) may pass
          // the bracketing nodes by an eighth of the smaller one: a parabola's vertex lies at
          // most d / 8 beyond its nodes, so parabolas pass exactly. At a kink on a node one
          // difference is 0 and the clip is the cell's range; a kink between nodes looks like a
          // parabola to 4 points and may pass it by (slope jump) x dx / 16 at most.
          const double d1 = p[0] - 2 * p[1] + p[2], d2 = p[1] - 2 * p[2] + p[3];
          if (d1 > 0 && d2 > 0) lo -= 0.125 * std::min(d1, d2);
          if (d1 < 0 && d2 < 0) hi -= 0.125 * std::max(d1, d2);
          s = s < lo ? lo : (s > hi ? hi : s);  // NaN passes through (comparisons false)
        }
        buf[m] = s;
      }
    }
    value = buf[0];
    return true;
  }

 private:
  GridAxes<D> g_;
  bool limit_ = true;
};

}  // namespace hjtab::hjb
