// Control sampling, state penalties and the Kruzkov back-transform of the semi-Lagrangian solver.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "hjtab/error.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"

namespace hjtab::hjb {

std::vector<std::vector<double>> control_samples(const std::vector<double>& lo,
                                                 const std::vector<double>& hi,
                                                 const std::vector<std::size_t>& n) {
  std::vector<std::vector<double>> axes(lo.size());
  for (std::size_t k = 0; k < lo.size(); ++k) {
    if (n[k] == 0) throw Error(ErrorCode::kInvalidArgument, "control_samples: 0 samples");
    const bool full_turn = std::abs(hi[k] - lo[k] - 2 * std::numbers::pi) < 1e-12;
    if (n[k] == 1) {
      axes[k].push_back(0.5 * (lo[k] + hi[k]));
      continue;
    }
    const double steps = static_cast<double>(full_turn ? n[k] : n[k] - 1);
    for (std::size_t i = 0; i < n[k]; ++i)
      axes[k].push_back(lo[k] + (hi[k] - lo[k]) * static_cast<double>(i) / steps);
  }
  std::vector<std::vector<double>> out{{}};
  for (const auto& a : axes) {
    std::vector<std::vector<double>> grown;
    for (const auto& prefix : out)
      for (double v : a) {
        grown.push_back(prefix);
        grown.back().push_back(v);
      }
    out.swap(grown);
  }
  return out;
}

namespace {
// Penalty for signed distance d to an obstacle (negative inside).
double obstacle_penalty(const Problem& p, double d) {
  if (d >= p.penalty_margin) return 0.0;
  return p.penalty_weight * (p.penalty_margin - d);
}
}  // namespace

double state_penalty(const Problem& p, const double* x, std::size_t dim) {
  double s = 0.0;
  if (dim >= 2) {
    for (const auto& c : p.circles)
      s += obstacle_penalty(p, std::hypot(x[0] - c.cx, x[1] - c.cy) - c.radius);
    for (const auto& b : p.boxes) {
      const double dx = std::max(b.xlo - x[0], x[0] - b.xhi);
      const double dy = std::max(b.ylo - x[1], x[1] - b.yhi);
      const double d = (dx > 0 || dy > 0) ? std::hypot(std::max(dx, 0.0), std::max(dy, 0.0))
                                          : std::max(dx, dy);
      s += obstacle_penalty(p, d);
    }
  }
  for (const auto& c : p.constraints) {
    if (c.axis >= dim) continue;
    const double v = std::max({c.lo - x[c.axis], x[c.axis] - c.hi, 0.0});
    s += p.penalty_weight * v;
  }
  return s;
}

double kruzkov_to_time(double v, double cap) {
  if (v <= 0.0) return 0.0;
  if (v >= 1.0) return cap;
  return std::min(-std::log1p(-v), cap);
}

}  // namespace hjtab::hjb
