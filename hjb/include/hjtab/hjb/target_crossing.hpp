// Where a straight step meets the ball target of a minimum-time problem, for the second-order
// semi-Lagrangian option: the time a foot needs to enter the target (instead of a full step, whose
// overshoot is the first-order scheme's error of about one step) and the time a target node needs
// to leave it backwards (its smooth extension T = -t inside, so the cubic stencil sees no kink).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace hjtab::hjb::detail {

// The smallest s in [0, 1] with |p + s q| = r, for |p| > r >= |p + q| (p the start relative to the
// centre, q the step, m coordinates): the fraction of the step taken before it enters the ball.
inline double ball_entry_fraction(const double* p, const double* q, std::size_t m, double r) {
  double pq = 0.0, qq = 0.0, pp = 0.0;
  for (std::size_t k = 0; k < m; ++k) pq += p[k] * q[k], qq += q[k] * q[k], pp += p[k] * p[k];
  if (!(qq > 0.0)) return 0.0;
  const double disc = std::max(pq * pq - qq * (pp - r * r), 0.0);
  // The smaller root, written without cancellation: (pp - r^2) / (-pq + sqrt(disc)).
  const double den = -pq + std::sqrt(disc);
  const double s = den > 0.0 ? (pp - r * r) / den : 0.0;
  return std::clamp(s, 0.0, 1.0);
}

// The largest s >= 0 with |p + s q| = r for |p| <= r: the steps q from p inside the ball until it
// leaves; infinite when q = 0.
inline double ball_exit_steps(const double* p, const double* q, std::size_t m, double r) {
  double pq = 0.0, qq = 0.0, pp = 0.0;
  for (std::size_t k = 0; k < m; ++k) pq += p[k] * q[k], qq += q[k] * q[k], pp += p[k] * p[k];
  if (!(qq > 0.0)) return INFINITY;
  const double disc = std::max(pq * pq - qq * (pp - r * r), 0.0);
  return std::max((-pq + std::sqrt(disc)) / qq, 0.0);
}

}  // namespace hjtab::hjb::detail
