// Axis location shared by hjt_value and the controller: periodic wrap and outside distance that
// stay finite for every finite coordinate (no NaN reaches an index conversion).
#pragma once
#include <cfloat>
#include <cmath>
#include <cstdint>

namespace hjtab::runtime::detail {

// Cells from lo of x on a periodic axis of n nodes, wrapped to [0, n).
inline double periodic_cells(double x, double lo, double spacing, double inv_spacing, double n) {
  double t = (x - lo) * inv_spacing;
  if (t >= 0.0 && t < n) return t;
  if (!(std::fabs(t) < 0x1p52)) {
    // No fraction left, or x - lo overflowed: reduce by the period first (fmod is exact).
    const double period = n * spacing;
    t = (std::fmod(x, period) - std::fmod(lo, period)) * inv_spacing;
  }
  t -= n * std::floor(t / n);
  return t >= 0.0 && t < n ? t : 0.0;  // t == n: the rounding of a tiny negative t
}

// Half the distance by which x lies below lo (> 0) or above hi: halves cannot overflow.
inline double outside_half(double x, double lo, double hi) {
  if (x < lo) return 0.5 * lo - 0.5 * x;
  if (x > hi) return 0.5 * x - 0.5 * hi;
  return 0.0;
}

// Euclidean norm of h[0..n), scaled where the squares would overflow or underflow.
inline double scaled_norm(const double* h, std::uint32_t n) {
  double s = 0.0, m = 0.0;
  for (std::uint32_t k = 0; k < n; ++k) {
    s += h[k] * h[k];
    m = std::fabs(h[k]) > m ? std::fabs(h[k]) : m;
  }
  if (s >= DBL_MIN && s <= DBL_MAX) return std::sqrt(s);
  if (m == 0.0 || !(m <= DBL_MAX)) return m;  // inside, or an infinite component
  s = 0.0;
  for (std::uint32_t k = 0; k < n; ++k) s += (h[k] / m) * (h[k] / m);
  return m * std::sqrt(s);
}

}  // namespace hjtab::runtime::detail
