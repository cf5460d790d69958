// Plant integration, range finder and references (see plant.hpp).
#include "hjtab/sim/plant.hpp"

#include <algorithm>

namespace hjtab::sim {

Pose rk4_step(const Pose& s, double u, double r, const std::array<double, 2>& c, double dt) {
  auto f = [&](const Pose& x) {
    return Pose{u * std::cos(x[2]) + c[0], u * std::sin(x[2]) + c[1], r};
  };
  auto add = [](const Pose& a, const Pose& b, double h) {
    return Pose{a[0] + h * b[0], a[1] + h * b[1], a[2] + h * b[2]};
  };
  const Pose k1 = f(s), k2 = f(add(s, k1, dt / 2)), k3 = f(add(s, k2, dt / 2)),
             k4 = f(add(s, k3, dt));
  Pose out;
  for (int i = 0; i < 3; ++i) out[i] = s[i] + dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  out[2] = std::remainder(out[2], 2 * M_PI);
  return out;
}

RangeFinder::RangeFinder(double delta_max, double rate, double max_range, double noise,
                         std::uint64_t seed)
    : delta_max_(delta_max),
      rate_(rate),
      max_range_(max_range),
      noise_(noise),
      angle_(-delta_max),
      rng_(seed) {}

double ray_circle(double x, double y, double th, const TrueObstacle& o) {
  const double dx = std::cos(th), dy = std::sin(th);
  const double fx = x - o.x, fy = y - o.y;
  const double b = fx * dx + fy * dy, c = fx * fx + fy * fy - o.r * o.r;
  const double disc = b * b - c;
  if (disc < 0) return INFINITY;
  const double t = -b - std::sqrt(disc);
  return t >= 0 ? t : (c <= 0 ? 0.0 : INFINITY);
}

double RangeFinder::measure(const Pose& pose, const std::vector<TrueObstacle>& obstacles) {
  double r = INFINITY;
  for (const auto& o : obstacles)
    r = std::min(r, ray_circle(pose[0], pose[1], pose[2] + angle_, o));
  if (r > max_range_) return INFINITY;
  if (noise_ > 0) r = std::max(0.0, r + std::normal_distribution<double>(0.0, noise_)(rng_));
  return r;
}

void RangeFinder::advance(double dt) {
  angle_ += dir_ * rate_ * dt;
  // Reflect at the limits so the beam dwells on each limit once per half period.
  if (angle_ > delta_max_) angle_ = 2 * delta_max_ - angle_, dir_ = -1;
  if (angle_ < -delta_max_) angle_ = -2 * delta_max_ - angle_, dir_ = 1;
  angle_ = std::clamp(angle_, -delta_max_, delta_max_);
}

std::array<double, 3> path_reference(const SinusoidPath& p, double t) {
  const double s = std::min(p.speed * t, p.length);
  const double th = p.direction * M_PI / 180;
  const double k = 2 * M_PI / p.wavelength;
  const double across = p.amplitude * std::sin(k * s);
  const double slope = p.amplitude * k * std::cos(k * s);
  const double ux = std::cos(th), uy = std::sin(th);
  return {p.origin[0] + s * ux - across * uy, p.origin[1] + s * uy + across * ux,
          th + std::atan(slope)};
}

std::array<double, 2> follower_reference(const std::array<double, 2>& l, double course,
                                         const std::array<double, 2>& off) {
  const double c = std::cos(course), s = std::sin(course);
  return {l[0] + c * off[0] - s * off[1], l[1] + s * off[0] + c * off[1]};
}

}  // namespace hjtab::sim
