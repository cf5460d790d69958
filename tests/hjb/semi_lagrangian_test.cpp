// Semi-Lagrangian solver against closed forms: minimum time to a disk (order of convergence),
// Zermelo with a current, discounted LQ (Riccati), finite horizon; VI vs PI; thread independence.
#include <omp.h>

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"

using namespace hjtab;
using namespace hjtab::hjb;
using Catch::Detail::Approx;

namespace {

Grid square(std::size_t n, double half) {
  return Grid({{"x", -half, half, n, false, "m"}, {"y", -half, half, n, false, "m"}});
}

// L-inf error of the minimum time to a disk of radius r about the origin (vmax = 1).
double disk_error(std::size_t n, Scheme scheme, FootScheme foot, std::size_t* sweeps = nullptr) {
  const Grid g = square(n, 1.0);
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.25;
  SolverOptions o;
  o.scheme = scheme;
  o.foot = foot;
  o.control_samples = {2, 64};  // speeds 0 and vmax, 64 headings
  o.tolerance = 1e-10;
  SolveSummary s;
  const auto v = solve_semi_lagrangian(Integrator2{.vmax = 1.0}, g, p, o, s);
  if (sweeps) *sweeps = s.iterations;
  double err = 0.0;
  std::array<double, 2> x;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    const double exact = std::max(std::hypot(x[0], x[1]) - 0.25, 0.0);
    err = std::max(err, std::abs(kruzkov_to_time(v[i], 1e3) - exact));
  }
  return err;
}

}  // namespace

TEST_CASE("control samples: ends included, a full turn omits its upper end", "[hjb][sl]") {
  const auto s = control_samples({0.0, -std::numbers::pi}, {1.0, std::numbers::pi}, {3, 4});
  REQUIRE(s.size() == 12);
  CHECK(s[0][0] == 0.0);
  CHECK(s[4][0] == 0.5);
  CHECK(s[1][1] == Approx(-std::numbers::pi / 2));
  CHECK(s[3][1] == Approx(std::numbers::pi / 2));
}

TEST_CASE("min time to a disk: first-order convergence with Euler feet", "[hjb][sl]") {
  const double e1 = disk_error(25, Scheme::kPolicyIteration, FootScheme::kEuler);
  const double e2 = disk_error(49, Scheme::kPolicyIteration, FootScheme::kEuler);
  const double e3 = disk_error(97, Scheme::kPolicyIteration, FootScheme::kEuler);
  const double order1 = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
  INFO("errors " << e1 << " " << e2 << " " << e3 << " orders " << order1 << " " << order2);
  CHECK(e3 < 0.03);
  CHECK(order1 > 0.7);
  CHECK(order2 > 0.7);
  CHECK(order2 < 1.5);
}

namespace {
// Zermelo: time to reach point d from the origin... here d = target - vehicle, current w, speed 1.
double zermelo_point(double dx, double dy, double wx, double wy) {
  const double dw = dx * wx + dy * wy, a = 1.0 - (wx * wx + wy * wy);
  return (std::sqrt(dw * dw + a * (dx * dx + dy * dy)) - dw) / a;
}
// Exact time to a disk: the best point of its boundary (the vehicle starts outside).
double zermelo_disk(double x, double y, double r, double wx, double wy) {
  double best = INFINITY;
  for (int k = 0; k < 2000; ++k) {
    const double t = 2 * std::numbers::pi * k / 2000.0;
    best = std::min(best, zermelo_point(r * std::cos(t) - x, r * std::sin(t) - y, wx, wy));
  }
  return best;
}
}  // namespace

TEST_CASE("min time with a constant current: Zermelo closed form", "[hjb][sl]") {
  const Grid g = square(61, 1.0);
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.05;
  SolverOptions o;
  o.control_samples = {2, 64};
  o.tolerance = 1e-10;
  SolveSummary s;
  const Integrator2 m{.vmax = 1.0, .current = {0.5, 0.0}};
  const auto v = solve_semi_lagrangian(m, g, p, o, s);
  double err = 0.0;
  std::array<double, 2> x;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    if (std::hypot(x[0], x[1]) < 0.3) continue;
    err = std::max(err, std::abs(kruzkov_to_time(v[i], 1e3) -
                                 zermelo_disk(x[0], x[1], 0.05, 0.5, 0.0)));
  }
  INFO("L-inf error away from the target " << err << ", dx " << g.axis(0).spacing());
  CHECK(err < 2.5 * g.axis(0).spacing());
  // Upstream of the target the current helps: T = (|d| - r) / (vmax + |w|).
  const std::array<double, 2> up{-0.8, 0.0};
  CHECK(kruzkov_to_time(g.interpolate(v, up), 1e3) == Approx(0.75 / 1.5).epsilon(0.05));
  const std::array<double, 2> down{0.8, 0.0};
  CHECK(kruzkov_to_time(g.interpolate(v, down), 1e3) == Approx(0.75 / 0.5).epsilon(0.05));
}

TEST_CASE("discounted LQ for the double integrator matches the Riccati solution", "[hjb][sl]") {
  const double lambda = 1.0;
  // Riccati ODE to its steady state: A~' P + P A~ - P B R^-1 B' P + Q = 0, A~ = A - lambda/2 I.
  Eigen::Matrix2d a;
  a << -lambda / 2, 1, 0, -lambda / 2;
  Eigen::Vector2d b(0, 1);
  Eigen::Matrix2d q = Eigen::Matrix2d::Identity(), pm = Eigen::Matrix2d::Zero();
  for (int k = 0; k < 200000; ++k)
    pm += 1e-4 * (a.transpose() * pm + pm * a - pm * b * b.transpose() * pm + q);
  const Eigen::Matrix2d residual = a.transpose() * pm + pm * a - pm * b * b.transpose() * pm + q;
  REQUIRE(residual.norm() < 1e-9);

  const Grid g({{"p", -1.5, 1.5, 61, false, "m"}, {"v", -1.5, 1.5, 61, false, "m/s"}});
  Problem p;
  p.kind = ProblemKind::kDiscounted;
  p.discount_rate = lambda;
  p.q = {1.0, 1.0};
  p.r = {1.0};
  SolverOptions o;
  o.control_samples = {81};
  o.dt = 0.01;
  o.tolerance = 1e-10;
  SolveSummary s;
  const auto v = solve_semi_lagrangian(DoubleIntegrator{.umax = 4.0, .vbound = 1.5}, g, p, o, s);
  double err = 0.0, scale = 0.0;
  std::array<double, 2> x;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    if (std::max(std::abs(x[0]), std::abs(x[1])) > 0.5) continue;
    const Eigen::Vector2d e(x[0], x[1]);
    const double exact = e.dot(pm * e);
    err = std::max(err, std::abs(v[i] - exact));
    scale = std::max(scale, exact);
  }
  INFO("P = " << pm(0, 0) << " " << pm(0, 1) << " " << pm(1, 1) << ", interior L-inf error " << err
              << " of max " << scale << ", " << s.iterations << " sweeps");
  CHECK(s.termination != "max_iterations");
  // Measured 0.0315 of 0.653 (4.83%) here and 0.018 at 121 nodes: first order in dx.
  CHECK(err < 0.052 * scale);
}

TEST_CASE("finite horizon: distance to a disk marched back over T", "[hjb][sl]") {
  const Grid g = square(61, 1.0);
  Problem p;
  p.kind = ProblemKind::kFiniteHorizon;
  p.horizon = 0.4;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.2;
  p.terminal_distance_weight = 1.0;
  SolverOptions o;
  o.control_samples = {2, 64};
  SolveSummary s;
  const auto v = solve_semi_lagrangian(Integrator2{.vmax = 1.0}, g, p, o, s);
  double err = 0.0;
  std::array<double, 2> x;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    err = std::max(err, std::abs(v[i] - std::max(std::hypot(x[0], x[1]) - 0.6, 0.0)));
  }
  INFO("error " << err << " after " << s.iterations << " steps of " << s.dt);
  CHECK(s.termination == "horizon");
  CHECK(s.iterations * s.dt == Approx(0.4));
  CHECK(err < 0.03);
}

TEST_CASE("value and policy iteration agree; PI needs at most a fifth of the sweeps", "[hjb][sl]") {
  // Discounted LQ on a coarse grid: VI contracts by beta = exp(-lambda h) a sweep.
  const Grid g({{"p", -1.5, 1.5, 21, false, "m"}, {"v", -1.5, 1.5, 21, false, "m/s"}});
  Problem p;
  p.kind = ProblemKind::kDiscounted;
  p.discount_rate = 1.0;
  p.q = {1.0, 1.0};
  p.r = {1.0};
  SolverOptions o;
  o.control_samples = {21};
  o.tolerance = 1e-10;
  SolveSummary s1, s2, s3;
  const DoubleIntegrator m{.umax = 4.0, .vbound = 1.5};
  o.scheme = Scheme::kValueIteration;
  o.gauss_seidel = false;  // the textbook (Jacobi) value iteration for the sweep count
  const auto v1 = solve_semi_lagrangian(m, g, p, o, s1);
  o.gauss_seidel = true;
  const auto v3 = solve_semi_lagrangian(m, g, p, o, s3);
  o.scheme = Scheme::kPolicyIteration;
  const auto v2 = solve_semi_lagrangian(m, g, p, o, s2);
  double d = 0.0, d3 = 0.0;
  for (std::size_t i = 0; i < v1.size(); ++i) {
    d = std::max(d, std::abs(v1[i] - v2[i]));
    d3 = std::max(d3, std::abs(v3[i] - v2[i]));
  }
  INFO("Jacobi VI " << s1.iterations << " sweeps, Gauss-Seidel VI " << s3.iterations
                    << " sweeps, PI " << s2.iterations << " sweeps, " << s2.linear_solves
                    << " solves, max differences " << d << " " << d3);
  CHECK(s1.termination == "converged");
  CHECK(s3.termination == "converged");
  CHECK(s1.sweeps == "jacobi");
  CHECK(s3.sweeps == "gauss_seidel");
  CHECK(s2.termination != "max_iterations");
  // VI stops at change 1e-10 of a contraction with factor beta: distance <= 1e-10 / (1 - beta).
  CHECK(d < 1e-10 / (1 - std::exp(-s1.dt)) + 1e-12);
  CHECK(d3 < 1e-10 / (1 - std::exp(-s1.dt)) + 1e-12);
  CHECK(5 * s2.iterations <= s1.iterations);
  // Gauss-Seidel (in place, alternating, self-solved) needs far fewer sweeps than Jacobi.
  CHECK(3 * s3.iterations <= s1.iterations);
  CHECK(s2.linear_solvers.front() == "umfpack");
  // Minimum time: both reach the same table too.
  std::size_t vi_sweeps = 0, pi_sweeps = 0;
  const double e_vi = disk_error(25, Scheme::kValueIteration, FootScheme::kEuler, &vi_sweeps);
  const double e_pi = disk_error(25, Scheme::kPolicyIteration, FootScheme::kEuler, &pi_sweeps);
  CHECK(e_vi == Approx(e_pi).margin(1e-8));
}

TEST_CASE("Heun feet and BiCGSTAB policy evaluation on the unicycle; thread independence",
          "[hjb][sl]") {
  const Grid g({{"x", -1, 1, 17, false, "m"}, {"y", -1, 1, 17, false, "m"},
                {"psi", -std::numbers::pi, std::numbers::pi, 12, true, "rad"}});
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.2;
  SolverOptions o;
  o.foot = FootScheme::kHeun;
  o.control_samples = {2, 5};
  o.tolerance = 1e-10;
  SolveSummary s1, s2, s3;
  const Unicycle m{.vmin = 0.0, .vmax = 1.0, .wmax = 1.0};
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto v1 = solve_semi_lagrangian(m, g, p, o, s1);
  omp_set_num_threads(2);
  const auto v2 = solve_semi_lagrangian(m, g, p, o, s2);
  o.linear_solver = LinearSolver::kBicgstab;
  const auto v3 = solve_semi_lagrangian(m, g, p, o, s3);
  omp_set_num_threads(threads);
  double d12 = 0.0, d13 = 0.0;
  for (std::size_t i = 0; i < v1.size(); ++i) {
    d12 = std::max(d12, std::abs(v1[i] - v2[i]));
    d13 = std::max(d13, std::abs(v1[i] - v3[i]));
  }
  INFO("sweeps " << s1.iterations << " solves " << s1.linear_solves << " wall " << s1.wall_seconds
       << " / " << s2.wall_seconds << " / bicgstab " << s3.wall_seconds);
  CHECK(d12 <= 1e-12);
  CHECK(d13 < 1e-9);
  CHECK(s3.linear_solvers.front() == "bicgstab");
  // Facing the target from (-0.8, 0): a straight run of 0.6 m (the scheme's error is O(dx)).
  const std::array<double, 3> x{-0.8, 0.0, 0.0};
  CHECK(kruzkov_to_time(g.interpolate(v1, x), 1e3) == Approx(0.6).margin(0.1));
  // Facing away: it must turn first, so it takes longer than the straight run.
  const std::array<double, 3> back{-0.8, 0.0, std::numbers::pi - 0.2};
  CHECK(kruzkov_to_time(g.interpolate(v1, back), 1e3) > 1.2);
}

TEST_CASE("refinement study: min time to a disk at 49, 97, 193 nodes", "[hjb][sl][slow]") {
  const double e1 = disk_error(49, Scheme::kPolicyIteration, FootScheme::kEuler);
  const double e2 = disk_error(97, Scheme::kPolicyIteration, FootScheme::kEuler);
  const double e3 = disk_error(193, Scheme::kPolicyIteration, FootScheme::kEuler);
  INFO("errors " << e1 << " " << e2 << " " << e3);
  CHECK(std::log2(e1 / e2) > 0.8);
  CHECK(std::log2(e2 / e3) > 0.8);
  // Heun feet: the same O(dx) floor from the target's edge, no worse than Euler.
  CHECK(disk_error(97, Scheme::kPolicyIteration, FootScheme::kHeun) <= 1.05 * e2);
}
