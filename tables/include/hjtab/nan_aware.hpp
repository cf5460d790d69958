// NaN-aware reductions for error measures and convergence tests: std::max / std::min drop a NaN
// operand (a NaN compares false), so a NaN error would read as 0 and pass every bound check.
#pragma once
#include <cmath>
#include <cstddef>
#include <limits>

namespace hjtab {

// max(a, b), NaN if either is NaN (the NaN sticks through a running reduction).
inline double nan_aware_max(double a, double b) {
  if (std::isnan(a)) return a;
  return (b > a || std::isnan(b)) ? b : a;
}
// min(a, b), NaN if either is NaN.
inline double nan_aware_min(double a, double b) {
  if (std::isnan(a)) return a;
  return (b < a || std::isnan(b)) ? b : a;
}

// A running max |e| that records the first index where e is NaN (so a refusal can name it).
struct MaxAbsError {
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  double max = 0.0;
  std::size_t first_nan = kNone;

  void add(double e, std::size_t where) {
    if (std::isnan(e)) {
      if (first_nan == kNone) first_nan = where;
    } else if (std::fabs(e) > max) {
      max = std::fabs(e);
    }
  }
  bool has_nan() const { return first_nan != kNone; }
  // The max, or NaN when any error was NaN: never less than a NaN error.
  double value() const { return has_nan() ? std::numeric_limits<double>::quiet_NaN() : max; }
};

}  // namespace hjtab
