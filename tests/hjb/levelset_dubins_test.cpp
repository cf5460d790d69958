// Dubins car BRT (helperOC tutorial grid): time to reach along a straight ray and after a turn
// against exact Dubins path lengths, the tube's values, and the optimal turn direction.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <limits>

#include "hjtab/hjb/levelset/models.hpp"
#include "hjtab/hjb/levelset/solver.hpp"

using namespace hjtab;
using namespace hjtab::hjb::levelset;

namespace {

// Shortest time (v = 1, turn radius 1) from (px, py, heading th0) to the disc of radius R at the
// origin by a turn of s (either side) then a straight line: curve-straight paths are optimal to
// reach a disc. Brute force over s.
double dubins_time_to_disc(double px, double py, double th0, double R) {
  double best = std::numeric_limits<double>::infinity();
  for (int side = -1; side <= 1; side += 2) {
    // Turning with omega = side about the centre on that side of the heading.
    const double cx = px - side * std::sin(th0), cy = py + side * std::cos(th0);
    for (int k = 0; k <= 20000; ++k) {
      const double s = 2 * M_PI * k / 20000.0, th = th0 + side * s;
      const double qx = cx + side * std::sin(th), qy = cy - side * std::cos(th);
      const double dx = std::cos(th), dy = std::sin(th);
      // Straight: smallest t >= 0 with |q + t d| <= R.
      const double b = qx * dx + qy * dy, c = qx * qx + qy * qy - R * R;
      double t;
      if (c <= 0)
        t = 0;
      else if (b >= 0 || b * b < c)
        continue;
      else
        t = -b - std::sqrt(b * b - c);
      best = std::min(best, s + t);
    }
  }
  return best;
}

}  // namespace

TEST_CASE("Dubins car BRT: times to reach and values", "[hjb][levelset][dubins]") {
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -5, 5, 41, false, ""}, Axis{"y", -5, 5, 41, false, ""},
                    Axis{"th", -M_PI, M_PI, 41, true, "rad"}});
  std::vector<double> x(3);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 1.0);
  }
  LevelSetOptions opt;
  opt.final_time = 2.0;
  opt.time_to_reach = true;
  opt.output_times = {1.0, 2.0};
  opt.threads = 1;
  const LevelSetResult r = solve_levelset(Dubins{}, prob, opt);
  const TableSet set = r.to_table_set();
  REQUIRE(set.size() == 2);
  REQUIRE(set.parameter_names() == std::vector<std::string>{"t"});
  const Table& v = set.table(1);
  const Table ttr = r.time_to_reach_table(99.0);

  // Heading at the target (th = -pi is a node): straight line, TTR = x - 1, V = max(x - 2, 0) - 1.
  // Tolerance 0.06 (a quarter cell, dx = 0.25): measured TTR errors are below 0.002, V errors
  // below 0.02; V is compared off the cone's tip (V = -1 at the origin), a kink the scheme
  // rounds off.
  for (double px : {1.5, 2.0, 2.5, 3.0, 3.5}) {
    const double p[3] = {px, 0.0, -M_PI};
    std::printf("dubins ray x=%.1f: ttr %.4f (exact %.4f) V %.4f (exact %.4f)\n", px, ttr(p),
                px - 1, v(p), std::max(px - 2, 0.0) - 1);
    if (px <= 2.5) CHECK(ttr(p) == Approx(px - 1).margin(0.06));
    if (px >= 2.5) CHECK(v(p) == Approx(px - 3).margin(0.06));
  }
  // Off the ray, at nodes (the TTR varies by ~5 s/rad in heading here, so no interpolation):
  // a right turn, then straight. Measured errors on this 41^3 grid are below 0.025.
  const Grid& g = prob.grid;
  for (auto [j, k] : {std::pair<std::size_t, std::size_t>{26, 20}, {25, 19}, {27, 18}, {29, 17}}) {
    const std::size_t id[3] = {20, j, k};
    const double y = g.axis(1).coordinate(j), th = g.axis(2).coordinate(k);
    const double exact = dubins_time_to_disc(0.0, y, th, 1.0);
    const double got = r.time_to_reach[g.flat_index(id)];
    std::printf("dubins (0,%.2f,%.3f): ttr %.4f exact %.4f\n", y, th, got, exact);
    CHECK(got == Approx(exact).margin(0.06));
  }
  const double q[3] = {0.0, 1.5, 0.0};
  // The optimal turn there is clockwise, toward the target below.
  CHECK(optimal_control_at(Dubins{}, v, q)[0] == -1.0);
  const double q2[3] = {0.0, -1.5, 0.0};
  CHECK(optimal_control_at(Dubins{}, v, q2)[0] == 1.0);
  // Far away or heading away beyond reach in 2 s: outside the tube.
  const double far[3] = {4.5, 0.0, 0.0};
  CHECK(v(far) > 0.5);
  CHECK(ttr(far) == 99.0);
}

TEST_CASE("Unicycle: one speed is the Dubins car, a speed range reaches more",
          "[hjb][levelset][unicycle]") {
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -3, 3, 21, false, ""}, Axis{"y", -3, 3, 21, false, ""},
                    Axis{"th", -M_PI, M_PI, 20, true, "rad"}});
  std::vector<double> x(3);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 1.0);
  }
  // First order / Euler under CFL <= 1 is a monotone scheme: the discrete solutions then obey
  // the comparison principle node by node (H_unicycle <= H_dubins gives V_unicycle <= V_dubins).
  LevelSetOptions opt;
  opt.scheme = Scheme::kUpwind1;
  opt.integrator = Integrator::kEuler;
  opt.final_time = 1.0;
  opt.threads = 1;
  const std::vector<double> dub = solve_levelset(Dubins{}, prob, opt).values.back();
  Unicycle one;
  one.v_min = one.v_max = 1.0;
  CHECK(solve_levelset(one, prob, opt).values.back() == dub);  // min(q, q) = q: same arithmetic
  Unicycle range;
  range.v_min = -0.5;  // reversing too: a superset of Dubins' controls, so V can only be lower
  const std::vector<double> uni = solve_levelset(range, prob, opt).values.back();
  double lower = 0.0;
  for (std::size_t i = 0; i < dub.size(); ++i) {
    REQUIRE(uni[i] <= dub[i] + 1e-12);
    lower = std::max(lower, dub[i] - uni[i]);
  }
  CHECK(lower > 0.1);  // and strictly lower somewhere (heading away, reversing helps)
  // Reversing at speed 0.5 from (1.5, 0) heading away: 0.5 / 0.5 = 1 s to the disc.
  const double p[3] = {1.5, 0.0, 0.0};
  const std::vector<double> c = optimal_control_at(range, Table(prob.grid, uni), p);
  CHECK(c[0] == -0.5);
}
