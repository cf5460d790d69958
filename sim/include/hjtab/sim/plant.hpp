// Plant, sensor and reference models of the closed loop: RK4 on the kinematic vehicle with a
// current, a sweeping range finder with noise, the leader's sinusoid and the triangle offsets.
#pragma once
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "hjtab/sim/scenario.hpp"

namespace hjtab::sim {

using Pose = std::array<double, 3>;  // x, y, psi

// x' = u cos psi + cx, y' = u sin psi + cy, psi' = r (unicycle and auv_kinematic alike), RK4.
Pose rk4_step(const Pose& s, double u, double r, const std::array<double, 2>& current, double dt);

// A beam that sweeps back and forth between -delta_max and +delta_max at `rate` rad/s.
class RangeFinder {
 public:
  RangeFinder(double delta_max, double rate, double max_range, double noise, std::uint64_t seed);
  double angle() const { return angle_; }
  // Range to the nearest true obstacle along the beam (noise added), or INFINITY beyond max range.
  double measure(const Pose& pose, const std::vector<TrueObstacle>& obstacles);
  void advance(double dt);

 private:
  double delta_max_, rate_, max_range_, noise_, angle_, dir_ = 1;
  std::mt19937_64 rng_;
};

// Distance along the ray from (x, y) at angle th to circle o, or INFINITY.
double ray_circle(double x, double y, double th, const TrueObstacle& o);

// The leader's reference point and tangent heading at time t.
std::array<double, 3> path_reference(const SinusoidPath& p, double t);

// A follower's reference from the leader's position and course: offset (ahead, left).
std::array<double, 2> follower_reference(const std::array<double, 2>& leader_xy, double course,
                                         const std::array<double, 2>& offset);

}  // namespace hjtab::sim
