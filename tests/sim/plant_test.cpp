// Plant, range finder and references against closed forms.
#include "hjtab/sim/plant.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "hjtab/sim/formation.hpp"

using namespace hjtab::sim;

TEST_CASE("sim: RK4 plant follows the exact arc and drifts with the current", "[sim][plant]") {
  Pose s{1.0, 2.0, 0.3};
  const double u = 0.8, r = 0.5, dt = 0.02;
  const std::array<double, 2> c{0.1, -0.05};
  for (int k = 0; k < 250; ++k) s = rk4_step(s, u, r, c, dt);  // 5 s
  const double T = 5.0, p0 = 0.3;
  const double x = 1.0 + u / r * (std::sin(p0 + r * T) - std::sin(p0)) + c[0] * T;
  const double y = 2.0 - u / r * (std::cos(p0 + r * T) - std::cos(p0)) + c[1] * T;
  CHECK(s[0] == Approx(x).margin(1e-8));
  CHECK(s[1] == Approx(y).margin(1e-8));
  CHECK(s[2] == Approx(std::remainder(p0 + r * T, 2 * M_PI)).margin(1e-12));
}

TEST_CASE("sim: range finder sweeps between the limits and measures circles", "[sim][plant]") {
  const double dmax = M_PI / 3;
  RangeFinder f(dmax, 2.0, 3.0, 0.0, 1);
  double lo = 1, hi = -1;
  for (int k = 0; k < 200; ++k) {
    f.advance(0.01);
    lo = std::min(lo, f.angle()), hi = std::max(hi, f.angle());
    REQUIRE(std::abs(f.angle()) <= dmax + 1e-12);
  }
  CHECK(lo == Approx(-dmax).margin(0.03));
  CHECK(hi == Approx(dmax).margin(0.03));
  // Beam at angle 0 from (0,0) heading +x to a circle at (2, 0) r 0.5: 1.5 m; beyond 3 m: none.
  // Beam along +x from the origin to a circle at (2, 0), r 0.5: 1.5 m.
  CHECK(ray_circle(0, 0, 0, {"o", 2.0, 0.0, 0.5}) == Approx(1.5));
  CHECK(ray_circle(0, 0, 0, {"o", 2.0, 0.6, 0.5}) == INFINITY);
  CHECK(ray_circle(0, 0, M_PI / 4, {"o", 2.0, 2.0, 0.5}) == Approx(std::sqrt(8.0) - 0.5));
  std::vector<TrueObstacle> obs{{"far", 4.0, 0.0, 0.5}};
  RangeFinder h(dmax, 0.0, 4.0, 0.0, 1);  // rate 0: the beam stays at -dmax
  CHECK(h.measure({0, 0, dmax}, obs) == Approx(3.5));
  obs[0].x = 4.6;  // 4.1 m: beyond the range
  CHECK(h.measure({0, 0, dmax}, obs) == INFINITY);
}

TEST_CASE("sim: sinusoid reference and the triangle offsets", "[sim][plant]") {
  SinusoidPath p;
  p.origin = {1, 2};
  p.direction = 90;
  p.speed = 0.5;
  p.amplitude = 1.0;
  p.wavelength = 8;
  p.length = 10;
  const auto a = path_reference(p, 4.0);  // s = 2: a quarter wave, full amplitude to the right
  CHECK(a[0] == Approx(0.0).margin(1e-12));
  CHECK(a[1] == Approx(4.0));
  CHECK(a[2] == Approx(M_PI / 2));            // slope 0 at the crest
  const auto end = path_reference(p, 100.0);  // clamped at the length
  CHECK(end[1] == Approx(12.0));
  const auto f = follower_reference({0, 0}, M_PI / 2, {-1.2, 1.0});  // leader heading +y
  CHECK(f[0] == Approx(-1.0));
  CHECK(f[1] == Approx(-1.2));
}

TEST_CASE("sim: formation frame holds a stalled leader's course and turns at a bounded rate",
          "[sim][formation]") {
  const double dt = 0.02;
  FormationFrame f(M_PI / 2, dt, 1.0, 0.2, 0.2);
  std::array<double, 2> p{0, 0};
  for (int k = 0; k <= 50; ++k) f.update(p = {0.0, 0.4 * dt * k});  // 0.4 m/s along +y
  CHECK(f.heading() == Approx(M_PI / 2).margin(1e-12));
  // Now along +x: the course jumps by pi/2, the frame follows at 0.2 rad/s.
  for (int k = 1; k <= 100; ++k) f.update({p[0] + 0.4 * dt * k, p[1]});  // 2 s
  // The course (over the last second) falls faster than 0.2 rad/s, so the frame turns at the
  // limit from the first step: 0.4 rad in 2 s.
  CHECK(f.heading() == Approx(M_PI / 2 - 0.4).margin(1e-9));
  // A leader creeping sideways at 0.1 m/s (below min_speed): once the last second holds only the
  // creep, the heading no longer moves.
  int k = 1;
  for (; k <= 60; ++k) f.update({p[0] + 0.8, p[1] - 0.1 * dt * k});
  const double held = f.heading();
  for (; k <= 200; ++k) f.update({p[0] + 0.8, p[1] - 0.1 * dt * k});
  CHECK(f.heading() == Approx(held).margin(1e-12));
}

TEST_CASE("sim: a blocked slot is moved to the safe circle on the follower's side",
          "[sim][formation]") {
  const hjt_circle c{0.0, 10.0, 0.5};
  const double clear = 0.5, heading = M_PI / 2;  // formation along +y; left is -x
  // Free slot: unchanged.
  auto r = slot_reference({2.0, 10.0}, {2.0, 8.0}, heading, &c, 1, clear);
  CHECK(r[0] == Approx(2.0));
  CHECK(r[1] == Approx(10.0));
  // Slot inside, on the follower's (right, +x) side: radial projection to radius 1.
  r = slot_reference({0.3, 10.4}, {1.0, 8.0}, heading, &c, 1, clear);
  CHECK(std::hypot(r[0], r[1] - 10.0) == Approx(1.0));
  CHECK(r[0] == Approx(0.6));
  CHECK(r[1] == Approx(10.8));
  // Slot inside on the far side (-x) while the follower is on +x: mirrored, then projected.
  r = slot_reference({-0.3, 10.4}, {1.0, 8.0}, heading, &c, 1, clear);
  CHECK(r[0] == Approx(0.6));
  CHECK(r[1] == Approx(10.8));
  // Two overlapping circles: outside both.
  const hjt_circle two[2] = {c, {0.2, 10.1, 0.5}};
  r = slot_reference({0.3, 10.0}, {1.0, 8.0}, heading, two, 2, clear);
  CHECK(std::hypot(r[0] - two[0].x, r[1] - two[0].y) >= 1.0 - 1e-9);
  CHECK(std::hypot(r[0] - two[1].x, r[1] - two[1].y) >= 1.0 - 1e-9);
  CHECK(r[0] > 0.3);
}
