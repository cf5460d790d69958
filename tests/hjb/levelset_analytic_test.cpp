// Level-set solver against the analytic expanding circle: error and convergence order per scheme,
// plus reach-avoid around a wall (geodesic time to reach), float vs double, threads, gradient.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "hjtab/hjb/levelset/solver.hpp"
#include "levelset_test_models.hpp"

using namespace hjtab;
using namespace hjtab::hjb::levelset;

namespace {

Grid square(double half, std::size_t n) {
  return Grid({Axis{"x", -half, half, n, false, ""}, Axis{"y", -half, half, n, false, ""}});
}

// phi_0 = |x - c| - r0 with c = (-5, 0) outside [-2, 2]^2, so the kink of the cone never enters
// the domain and the exact solution |x - c| - r0 - t is smooth there (the issue's |x| - r0 - t,
// shifted). The error is measured in [0, 0.5] x [-0.5, 0.5], 1.5 away from the edges: linear
// ghost extrapolation leaks an O(dx^2) error a few cells in from the outflow edges, which would
// otherwise cap every scheme at second order. V is linear in t, so the measured order is spatial.
double expansion_error(Scheme scheme, Integrator integrator, std::size_t n, Precision precision) {
  const double t = 0.5, r0 = 0.5, cx = -5.0;
  LevelSetProblem prob;
  prob.grid = square(2.0, n);
  prob.boundary = {Boundary::kExtrapolate, Boundary::kExtrapolate};
  std::vector<double> x(2);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0] - cx, x[1]) - r0);
  }
  LevelSetOptions opt;
  opt.scheme = scheme;
  opt.integrator = integrator;
  opt.set = SetKind::kReachSet;
  opt.precision = precision;
  opt.cfl = 0.5;
  opt.final_time = t;
  opt.threads = 1;
  const LevelSetResult res = solve_levelset(test::Expansion2D{}, prob, opt);
  double err = 0.0;
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    if (x[0] < 0.0 || x[0] > 0.5 || std::abs(x[1]) > 0.5) continue;
    err = std::max(err, std::abs(res.values.back()[f] - (std::hypot(x[0] - cx, x[1]) - r0 - t)));
  }
  return err;
}

void check_order(const char* name, Scheme s, Integrator i, double min_order, double max_error) {
  const double e1 = expansion_error(s, i, 41, Precision::kDouble);
  const double e2 = expansion_error(s, i, 81, Precision::kDouble);
  const double e3 = expansion_error(s, i, 161, Precision::kDouble);
  const double o1 = std::log2(e1 / e2), o2 = std::log2(e2 / e3);
  std::printf("expansion %-6s errors %.3e %.3e %.3e orders %.2f %.2f\n", name, e1, e2, e3, o1, o2);
  CHECK(o1 >= min_order);
  CHECK(o2 >= min_order);
  CHECK(e3 <= max_error);
}

}  // namespace

TEST_CASE("expanding circle: errors and convergence orders", "[hjb][levelset]") {
  // Measured (dx 0.1 -> 0.05 -> 0.025): orders 1.00/1.00, 2.06/2.03, 3.00/2.90, 5.00/5.01 and
  // finest errors 1.3e-3, 1.1e-6, 2.0e-8, 3.4e-12; the thresholds leave a margin.
  SECTION("upwind1 / Euler is first order") {
    check_order("eno1", Scheme::kUpwind1, Integrator::kEuler, 0.9, 1.5e-3);
  }
  SECTION("eno2 / rk2 is second order") {
    check_order("eno2", Scheme::kEno2, Integrator::kRk2, 1.9, 1.3e-6);
  }
  SECTION("eno3 / rk3 is third order") {
    check_order("eno3", Scheme::kEno3, Integrator::kRk3, 2.7, 2.5e-8);
  }
  SECTION("weno5 / rk3 is fifth order") {
    check_order("weno5", Scheme::kWeno5, Integrator::kRk3, 4.5, 1e-11);
  }
}

TEST_CASE("float precision agrees with double", "[hjb][levelset]") {
  const double ed = expansion_error(Scheme::kWeno5, Integrator::kRk3, 41, Precision::kDouble);
  const double ef = expansion_error(Scheme::kWeno5, Integrator::kRk3, 41, Precision::kFloat);
  // float round-off (1e-7 relative on values of order 2) is far below the scheme's error here.
  CHECK(std::abs(ef - ed) < 1e-5);
}

TEST_CASE("reach-avoid: time to reach around a wall is the geodesic distance", "[hjb][levelset]") {
  const double r0 = 0.3;
  LevelSetProblem prob;
  prob.grid = square(1.5, 121);
  std::vector<double> x(2);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - r0);
    // Wall [0.5, 0.7] x [-0.6, 0.6], negative inside (box by corners).
    prob.obstacle.push_back(std::max({0.5 - x[0], x[0] - 0.7, -0.6 - x[1], x[1] - 0.6}));
  }
  LevelSetOptions opt;
  opt.scheme = Scheme::kWeno5;
  opt.final_time = 2.0;
  opt.time_to_reach = true;
  const LevelSetResult res = solve_levelset(test::Expansion2D{}, prob, opt);
  const std::vector<double>& v = res.values.back();
  for (std::size_t f = 0; f < v.size(); ++f) REQUIRE(v[f] >= -prob.obstacle[f] - 1e-12);
  const Table ttr = res.time_to_reach_table(-1.0);
  // Behind the wall at (1.2, 0): around the corner (0.7, 0.6), along the wall top, then straight.
  const double geodesic = std::hypot(0.5, 0.6) + 0.2 + (std::hypot(0.5, 0.6) - r0);
  const double p[2] = {1.2, 0.0}, q[2] = {-1.2, 0.0};
  std::printf("wall: ttr %.4f geodesic %.4f, free side %.4f exact %.4f\n", ttr(p), geodesic, ttr(q),
              1.2 - r0);
  // max(V, -obstacle) on a grid smears the wall by up to a cell (dx = 0.025): the front then goes
  // around the wall grown by one cell, whose geodesic is the upper bound.
  const double thick = std::hypot(0.525, 0.625) + 0.25 + (std::hypot(0.475, 0.625) - r0);
  CHECK(ttr(p) >= geodesic - 0.01);
  CHECK(ttr(p) <= thick);
  CHECK(ttr(q) == Approx(1.2 - r0).margin(0.01));  // free side: straight line, dx/2 accuracy
  const double inside[2] = {0.6, 0.0};
  CHECK(ttr(inside) == -1.0);  // inside the obstacle: never reached
}

TEST_CASE("two threads give the same values as one", "[hjb][levelset]") {
  LevelSetProblem prob;
  prob.grid = square(1.0, 161);  // above kParallelMinNodes, so a team of two really runs
  std::vector<double> x(2);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 0.4);
  }
  LevelSetOptions opt;
  opt.final_time = 0.1;
  opt.threads = 1;
  const LevelSetResult a = solve_levelset(test::Expansion2D{}, prob, opt);
  opt.threads = 2;
  const LevelSetResult b = solve_levelset(test::Expansion2D{}, prob, opt);
  CHECK(b.summary.threads == 2);
  CHECK(a.values.back() == b.values.back());  // per-node work is independent of the split
  // Near the origin the tube value is min over the reachable ball: -r0 (the cone's bottom).
  const double o[2] = {0.0, 0.0};
  CHECK(a.to_table_set().table(0)(o) == Approx(-0.4).margin(0.02));
}

TEST_CASE("gradient_at is exact for multilinear data, periodic axes wrap", "[hjb][levelset]") {
  const Grid g({Axis{"x", -1, 1, 11, false, ""}, Axis{"th", 0, 2 * M_PI, 16, true, ""}});
  std::vector<double> v(g.size()), x(2);
  for (std::size_t f = 0; f < g.size(); ++f) {
    g.node_coordinates(f, x);
    v[f] = 2.0 * x[0] + 0.5 * std::sin(x[1]);
  }
  const Table t(g, v);
  const double p[2] = {0.33, 6.2};  // in the wrapping cell between the last node and 2 pi
  const std::vector<double> grad = gradient_at(t, p);
  CHECK(grad[0] == Approx(2.0).margin(1e-12));
  // Central differences of sin: cos(x) sin(h)/h, interpolated; h = pi/8.
  CHECK(grad[1] == Approx(0.5 * std::cos(6.2)).margin(0.03));
  CHECK(optimal_control_at(test::Expansion2D{}, t, p)[0] < -0.9);
}

TEST_CASE("options and problems are validated with field names", "[hjb][levelset]") {
  LevelSetOptions opt;
  opt.cfl = 1.5;
  std::string why;
  CHECK_FALSE(opt.is_valid(&why));
  CHECK(why.find("levelset.cfl") != std::string::npos);
  opt.cfl = 0.75;
  opt.output_times = {0.5, 0.2};
  CHECK_FALSE(opt.is_valid(&why));
  CHECK(why.find("ascending") != std::string::npos);
  LevelSetProblem prob;
  prob.grid = square(1.0, 8);
  prob.target.assign(10, 0.0);
  CHECK_THROWS_WITH(prob.validate(), Catch::Contains("found 10 values, expected 64"));
  CHECK_THROWS_WITH(parse_scheme("weno7"), Catch::Contains("expected one of upwind1, eno2"));
}
