// Closed-form test fields for the codecs: a kinked minimum-time field over (x, y, heading) with
// a periodic heading axis, and a smooth one. Shared by tests and benchmarks (no solver needed).
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "hjtab/tables/table.hpp"

namespace hjtab::test {

inline double range_of(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi - *lo;
}

inline double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  return worst;
}

inline Grid field_grid(std::size_t nx, std::size_t ny, std::size_t nth) {
  return Grid({{"x", -5.0, 5.0, nx, false, "m"}, {"y", -5.0, 5.0, ny, false, "m"},
               {"heading", -std::numbers::pi, std::numbers::pi, nth, true, "rad"}});
}

// Time to reach a disk (radius 0.5 at the origin) at speed 1 plus the time to turn (rate 1) toward
// it, faded in over the first metre: kinks at the disk edge, at d = 1, and where the heading
// points at (or away from) the target.
inline Table min_time_field(std::size_t nx, std::size_t ny, std::size_t nth) {
  Grid g = field_grid(nx, ny, nth);
  std::vector<double> v(g.size());
  std::vector<double> x(3);
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    const double d = std::max(std::hypot(x[0], x[1]) - 0.5, 0.0);
    double turn = x[2] - std::atan2(-x[1], -x[0]);
    turn = std::remainder(turn, 2.0 * std::numbers::pi);
    v[i] = d + std::min(d, 1.0) * std::fabs(turn);
  }
  return Table(g, std::move(v));
}

// Kinked (|.| and min of the axes) or smooth analytic field on any grid; `spikes` puts values of
// about 1e18 on some nodes: more than 2^50 quantisation steps away from any prediction, so the
// TILED encoders must escape them (and the nodes predicted from them).
inline std::vector<double> any_grid_field(const Grid& g, bool kinked, bool spikes) {
  std::vector<double> v(g.size()), x(g.ndim());
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    double s = 1.0;
    for (std::size_t k = 0; k < g.ndim(); ++k) {
      const double c = 0.7 * static_cast<double>(k + 1);
      s += kinked ? std::fabs(x[k] - 0.3 * c) + 0.5 * std::min(x[k], c) : std::sin(c * x[k] + 0.2);
    }
    if (spikes && i % 97 == 13) s = 1e18 + static_cast<double>(i);
    v[i] = s;
  }
  return v;
}

inline Table smooth_field(std::size_t nx, std::size_t ny, std::size_t nth) {
  Grid g = field_grid(nx, ny, nth);
  std::vector<double> v(g.size());
  std::vector<double> x(3);
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    v[i] = 2.0 + std::sin(0.4 * x[0]) * std::cos(0.3 * x[1]) + 0.5 * std::cos(x[2] - 0.2 * x[0]) + 0.05 * x[1] * x[1];
  }
  return Table(g, std::move(v));
}

}  // namespace hjtab::test
