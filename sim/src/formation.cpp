// Formation frame and slot references (see formation.hpp).
#include "hjtab/sim/formation.hpp"

#include <algorithm>
#include <cmath>

namespace hjtab::sim {

FormationFrame::FormationFrame(double heading, double dt, double window, double min_speed,
                               double max_rate)
    : track_(std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(window / dt)) + 1)),
      heading_(heading),
      dt_(dt),
      window_(static_cast<double>(track_.size() - 1) * dt),
      min_speed_(min_speed),
      max_rate_(max_rate) {}

double FormationFrame::update(const std::array<double, 2>& xy) {
  track_[next_] = xy;
  next_ = (next_ + 1) % track_.size();
  filled_ = std::min(filled_ + 1, track_.size());
  if (filled_ < track_.size()) return heading_;
  const auto& old = track_[next_];  // the oldest: window seconds ago
  const double dx = xy[0] - old[0], dy = xy[1] - old[1];
  if (std::hypot(dx, dy) < min_speed_ * window_) return heading_;
  const double turn = std::remainder(std::atan2(dy, dx) - heading_, 2 * M_PI);
  const double step = max_rate_ * dt_;
  heading_ = std::remainder(heading_ + std::clamp(turn, -step, step), 2 * M_PI);
  return heading_;
}

std::array<double, 2> slot_reference(const std::array<double, 2>& slot,
                                     const std::array<double, 2>& follower, double heading,
                                     const hjt_circle* circles, std::size_t count,
                                     double clearance) {
  const double nx = -std::sin(heading), ny = std::cos(heading);  // left of the heading
  std::array<double, 2> ref = slot;
  // Overlapping circles (the leader's and the follower's own estimate of one obstacle): a few
  // passes push the point out of each in turn.
  for (int pass = 0; pass < 4; ++pass) {
    bool moved = false;
    for (std::size_t i = 0; i < count; ++i) {
      const hjt_circle& c = circles[i];
      const double safe = c.r + clearance;
      double px = ref[0] - c.x, py = ref[1] - c.y;
      if (std::hypot(px, py) >= safe) continue;
      const double lateral = px * nx + py * ny;
      const double own = (follower[0] - c.x) * nx + (follower[1] - c.y) * ny;
      if (lateral * own < 0) px -= 2 * lateral * nx, py -= 2 * lateral * ny;  // mirror
      double d = std::hypot(px, py);
      if (d < 1e-9) {  // at the centre: straight out on the follower's side
        const double s = own >= 0 ? 1.0 : -1.0;
        px = s * nx, py = s * ny, d = 1;
      }
      ref = {c.x + px * safe / d, c.y + py * safe / d};
      moved = true;
    }
    if (!moved) break;
  }
  return ref;
}

}  // namespace hjtab::sim
