// Plant, range finder and references against closed forms.
#include "hjtab/sim/plant.hpp"

#include <catch2/catch.hpp>
#include <cmath>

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
