// The leader-follower formation: the frame followers receive from the leader's poses (course over
// ground, held while the leader is slow, turned at a bounded rate) and the slot's safe reference.
#pragma once
#include <array>
#include <cstddef>
#include <vector>

#include "hjtab/hjt_geometry.h"

namespace hjtab::sim {

// The formation's heading from the leader's positions: the course over the last `window` seconds,
// updated only while the leader moved at least `min_speed` on average over it (a stalled leader's
// course is noise), followed at most at `max_rate` rad/s (a slot `s` m from the leader moves at
// max_rate * s on top of the leader's speed, which the followers must be able to match).
class FormationFrame {
 public:
  FormationFrame(double heading, double dt, double window, double min_speed, double max_rate);
  // One leader position per dt; returns the heading followers use now.
  double update(const std::array<double, 2>& leader_xy);
  double heading() const { return heading_; }

 private:
  std::vector<std::array<double, 2>> track_;  // ring of the last window/dt + 1 positions
  std::size_t next_ = 0, filled_ = 0;
  double heading_, dt_, window_, min_speed_, max_rate_;
};

// A follower's reference for its formation slot: the slot itself, or, while the slot lies within
// `clearance` of a known circle (the leader's penalties and the follower's own; `clearance` is
// where the penalty ends), the nearest point at that distance on the follower's side of the
// circle, i.e. of the line through its centre along the formation heading (a slot on the far
// side is mirrored across that line first). Heading for a slot inside an obstacle's penalty
// holds the follower in the penalty's local minimum in front of it; this reference moves around
// the obstacle on the follower's flank as the slot crosses it.
std::array<double, 2> slot_reference(const std::array<double, 2>& slot,
                                     const std::array<double, 2>& follower, double heading,
                                     const hjt_circle* circles, std::size_t count,
                                     double clearance);

}  // namespace hjtab::sim
