// The second-order semi-Lagrangian option (SolverOptions::order = 2) against closed forms:
// minimum time to a disk in a uniform current (Zermelo) and the discounted LQ double integrator
// (Riccati), errors and observed orders on three grids next to order 1; the limited cubic kernel
// (bounded by the cell's corners, exact on cubics without the limiter) and no overshoot at the
// concave kink of a periodic minimum-time problem.
#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "hjtab/hjb/cubic_kernel.hpp"
#include "hjtab/hjb/distributed/sl_slab.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"
#include "hjtab/hjb/spec.hpp"

using namespace hjtab;
using namespace hjtab::hjb;

namespace {

Grid square(std::size_t n, double half) {
  return Grid({{"x", -half, half, n, false, "m"}, {"y", -half, half, n, false, "m"}});
}

// Zermelo: time to reach point d (relative to the vehicle) at speed 1 in the current w.
double zermelo_point(double dx, double dy, double wx, double wy) {
  const double dw = dx * wx + dy * wy, a = 1.0 - (wx * wx + wy * wy);
  return (std::sqrt(dw * dw + a * (dx * dx + dy * dy)) - dw) / a;
}
// The best point of the disk's boundary: 720 samples, then a golden-section refinement.
double zermelo_disk(double x, double y, double r, double wx, double wy) {
  auto t_of = [&](double th) {
    return zermelo_point(r * std::cos(th) - x, r * std::sin(th) - y, wx, wy);
  };
  const double step = 2 * std::numbers::pi / 720;
  double best = INFINITY, at = 0.0;
  for (int k = 0; k < 720; ++k)
    if (const double t = t_of(k * step); t < best) best = t, at = k * step;
  double a = at - step, b = at + step;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 60; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    (t_of(c) < t_of(d) ? b : a) = t_of(c) < t_of(d) ? d : c;
  }
  return std::min(best, t_of(0.5 * (a + b)));
}

// A boat at speed 1 steered by its heading alone, in a uniform current: Integrator2 without the
// speed control, so every control sample is a useful one.
struct Boat {
  static constexpr std::string_view kName = "boat";
  static constexpr std::size_t kStateDim = 2;
  static constexpr std::size_t kControlDim = 1;
  static constexpr bool kSe2Invariant = false;
  static constexpr std::array<int, 3> kSe2Axes = kNoSe2Axes;
  static constexpr std::array<bool, 2> kTranslationAxes{true, true};
  static constexpr std::array<std::string_view, 2> kStateNames{"x", "y"};
  static constexpr std::array<std::string_view, 1> kControlNames{"heading"};
  std::array<double, 2> current{0, 0};
  void dynamics(const double*, const double* u, double* dx) const {
    dx[0] = std::cos(u[0]) + current[0];
    dx[1] = std::sin(u[0]) + current[1];
  }
  std::array<double, 1> control_lower() const { return {-std::numbers::pi}; }
  std::array<double, 1> control_upper() const { return {std::numbers::pi}; }
  double lipschitz_bound() const { return 0.0; }
  double speed_bound() const { return 1.0 + std::hypot(current[0], current[1]); }
  bool se2_invariant() const { return false; }
};
static_assert(Model<Boat>);

struct DiskRun {
  double err = 0.0;      // L-inf error of T over the nodes outside the target
  double inner = 0.0;    // the same on [-0.8, 0.8]^2, 0.2 from the domain's edges
  double seconds = 0.0;  // the solve's wall time
  double updates = 0.0;  // node-control updates
  std::size_t sweeps = 0;
  double wx = 0.0, wy = 0.0;  // where the error is largest
};

constexpr double kRadius = 0.25, kCurrent = 0.5;
constexpr double kCfl = 2.0;

// Minimum time to the disk of radius 0.25 about the origin on [-1, 1]^2 in the current (0.5, 0),
// speed 1, 64 headings: order 1 as the existing tests run it (policy iteration, cfl 1), order 2
// by Jacobi value iteration at its default cfl 2.
DiskRun disk_in_current(std::size_t n, int order, std::size_t headings = 256) {
  const Grid g = square(n, 1.0);
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = kRadius;
  SolverOptions o;
  o.control_samples = {headings};
  o.tolerance = 1e-9;
  o.order = order;
  if (order == 2) o.scheme = Scheme::kValueIteration, o.cfl = kCfl;
  SolveSummary s;
  const Boat m{.current = {kCurrent, 0.0}};
  const auto v = solve_semi_lagrangian(m, g, p, o, s);
  REQUIRE(s.termination != "max_iterations");
  DiskRun r;
  r.seconds = s.wall_seconds;
  r.updates = s.node_control_updates;
  std::array<double, 2> x;
  double wx = 0, wy = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    if (std::hypot(x[0], x[1]) <= kRadius) {
      REQUIRE(v[i] == 0.0);  // the table stores 0 in the target at either order
      continue;
    }
    const double exact = zermelo_disk(x[0], x[1], kRadius, kCurrent, 0.0);
    const double e = std::abs(kruzkov_to_time(v[i], 1e3) - exact);
    if (e > r.err) r.err = e, wx = x[0], wy = x[1];
    if (std::max(std::abs(x[0]), std::abs(x[1])) <= 0.8 + 1e-9) r.inner = std::max(r.inner, e);
  }
  r.sweeps = s.iterations;
  r.wx = wx, r.wy = wy;
  return r;
}

}  // namespace

TEST_CASE("order 2, disk in a current: errors and orders on three grids", "[hjb][sl][order2]") {
  // 256 headings: the heading sampling alone costs (1 - cos(pi / 256)) T <= 1.2e-4 here, under
  // the finest grid's error. Order 1 runs as the other tests do (policy iteration, cfl 1).
  const std::size_t ns[3] = {21, 41, 81};
  DiskRun r1[3], r2[3];
  for (int k = 0; k < 3; ++k) {
    r1[k] = disk_in_current(ns[k], 1);
    r2[k] = disk_in_current(ns[k], 2);
    std::printf(
        "disk in current n=%zu dx=%.4f: order 1 err %.3e (%zu sweeps, %.2f s); order 2 err %.3e, "
        "on [-0.8,0.8]^2 %.3e, worst at (%.3f, %.3f) (%zu sweeps, %.2f s)\n",
        ns[k], 2.0 / static_cast<double>(ns[k] - 1), r1[k].err, r1[k].sweeps, r1[k].seconds,
        r2[k].err, r2[k].inner, r2[k].wx, r2[k].wy, r2[k].sweeps, r2[k].seconds);
  }
  for (int k = 0; k < 3; ++k) CHECK(r2[k].err * 3.0 <= r1[k].err);
  for (int k = 0; k < 2; ++k) {
    const double o1 = std::log2(r1[k].err / r1[k + 1].err);
    const double o2 = std::log2(r2[k].err / r2[k + 1].err);
    std::printf("observed order %zu -> %zu: order 1 %.2f, order 2 %.2f\n", ns[k], ns[k + 1], o1,
                o2);
    CHECK(o2 >= 1.5);
  }
}

TEST_CASE("limited cubic kernel: exact on cubics without the limiter, no new minimum at a kink",
          "[hjb][sl][order2]") {
  const Grid g({{"x", -1.0, 1.2, 9, false, ""}, {"y", 0.0, 2.0, 7, false, ""}});
  std::array<double, 2> x;
  auto cubic = [](double a, double b) {
    return 1 + a - 2 * b + a * a * b - 0.5 * a * a * a + a * a * a * b * b * b;
  };
  std::vector<double> v(g.size()), ramp(g.size());
  const double kink = g.axis(0).lo + 4 * g.axis(0).spacing();  // at a node
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    v[i] = cubic(x[0], x[1]);
    ramp[i] = std::max(x[0] - kink, 0.0);
  }
  const CubicKernel<2> plain(g, false), limited(g, true);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-1.0, 1.2), uy(0.0, 2.0);
  double exact_err = 0.0, plain_min = 0.0, limited_min = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double y[2] = {ux(rng), uy(rng)};
    double a = 0.0, b = 0.0, c = 0.0;
    REQUIRE(plain.interpolate(v.data(), y, false, a));
    exact_err = std::max(exact_err, std::abs(a - cubic(y[0], y[1])));
    REQUIRE(plain.interpolate(ramp.data(), y, false, b));
    REQUIRE(limited.interpolate(ramp.data(), y, false, c));
    plain_min = std::min(plain_min, b);
    limited_min = std::min(limited_min, c);
  }
  INFO("cubic error " << exact_err << ", ramp minimum plain " << plain_min << " limited "
                      << limited_min);
  CHECK(exact_err < 1e-12);  // shifted stencils at the ends included
  CHECK(plain_min < -0.01);  // the plain cubic dips below the ramp's minimum 0 next to the kink
  CHECK(limited_min >= 0.0);
  const double out[2] = {1.3, 1.0};
  double untouched = 5.0;
  CHECK_FALSE(limited.interpolate(ramp.data(), out, false, untouched));
  CHECK(untouched == 5.0);
}

TEST_CASE("order 2 at a concave kink: no overshoot, one maximum, no worse than order 1",
          "[hjb][sl][order2]") {
  // x periodic on [-1, 1), target the band |x| <= 0.2, current 0.3 along x: from x in
  // (0.2, 1.8) the boat goes left at 0.7 or right (around the period) at 1.3, so
  // T = min((x - 0.2) / 0.7, (1.8 - x) / 1.3), a ridge at x = 0.76 with T = 0.8, between nodes.
  const std::size_t n = 48;
  const Grid g({{"x", -1.0, 1.0, n, true, "m"}, {"y", -0.25, 0.25, 6, false, "m"}});
  auto exact = [](double x) {
    const double u = x < 0.2 ? x + 2.0 : x;
    if (std::abs(x) <= 0.2) return 0.0;
    return std::min((u - 0.2) / 0.7, (1.8 - u) / 1.3);
  };
  Problem p;
  p.target_center = {0.0};
  p.target_radius = 0.2;
  double err_kink[3] = {0, 0, 0}, peak[3] = {0, 0, 0};
  int maxima[3] = {0, 0, 0};
  for (int order = 1; order <= 2; ++order) {
    SolverOptions o;
    o.control_samples = {64};  // headings 0 and pi are samples
    o.tolerance = 1e-10;
    o.order = order;
    o.scheme = Scheme::kValueIteration;
    if (order == 2) o.cfl = kCfl;
    SolveSummary s;
    auto v = solve_semi_lagrangian(Boat{.current = {0.3, 0.0}}, g, p, o, s);
    REQUIRE(s.termination == "converged");
    std::array<double, 2> x;
    std::vector<double> row;  // along x at the middle y row, from the target's right edge on
    for (std::size_t i = 0; i < g.size(); ++i) {
      g.node_coordinates(i, x);
      const double t = kruzkov_to_time(v[i], 1e3);
      peak[order] = std::max(peak[order], t);
      double u = x[0] < 0.2 ? x[0] + 2.0 : x[0];
      if (std::abs(u - 0.76) < 3 * g.axis(0).spacing())
        err_kink[order] = std::max(err_kink[order], std::abs(t - exact(x[0])));
      if (i % 6 == 3 && u > 0.2 && u < 1.8) row.emplace_back(t);
    }
    // The row starts at x > 0.2 and wraps: rotate so it runs from 0.2 up to 1.8.
    std::vector<double> path;
    for (std::size_t k = 0; k < n; ++k) {
      const double xk = -1.0 + 2.0 * static_cast<double>(k) / n;
      const double u = xk < 0.2 ? xk + 2.0 : xk;
      if (u > 0.2 && u < 1.8) path.emplace_back(u);
    }
    std::sort(path.begin(), path.end());
    std::vector<double> along;
    for (double u : path) {
      const double xk = u >= 1.0 ? u - 2.0 : u;
      const std::array<double, 2> q{xk, 0.05};
      along.emplace_back(kruzkov_to_time(g.interpolate(v, q), 1e3));
    }
    for (std::size_t k = 1; k + 1 < along.size(); ++k)
      maxima[order] += along[k] > along[k - 1] && along[k] >= along[k + 1];
    std::printf(
        "kink order %d: peak T %.6f (exact 0.8), error within 3 cells of the ridge %.3e, "
        "%d maxima along x\n",
        order, peak[order], err_kink[order], maxima[order]);
  }
  CHECK(peak[2] <= 0.8 + 1e-9);  // no overshoot above the ridge's exact value
  CHECK(maxima[2] == 1);         // no new oscillation
  CHECK(err_kink[2] <= err_kink[1]);
}

TEST_CASE("order 2, discounted LQ double integrator: Riccati on three grids", "[hjb][sl][order2]") {
  const double lambda = 1.0;
  Eigen::Matrix2d a;
  a << -lambda / 2, 1, 0, -lambda / 2;
  Eigen::Vector2d b(0, 1);
  Eigen::Matrix2d q = Eigen::Matrix2d::Identity(), pm = Eigen::Matrix2d::Zero();
  for (int k = 0; k < 200000; ++k)
    pm += 1e-4 * (a.transpose() * pm + pm * a - pm * b * b.transpose() * pm + q);
  auto error = [&](std::size_t n, int order) {
    const Grid g({{"p", -1.5, 1.5, n, false, "m"}, {"v", -1.5, 1.5, n, false, "m/s"}});
    Problem p;
    p.kind = ProblemKind::kDiscounted;
    p.discount_rate = lambda;
    p.q = {1.0, 1.0};
    p.r = {1.0};
    SolverOptions o;
    o.control_samples = {161};
    o.tolerance = 1e-6;  // in cost units (the stop rule's bound), far below the errors (~4e-4)
    o.order = order;
    if (order == 2)
      o.scheme = Scheme::kValueIteration, o.cfl = kCfl;
    else
      o.dt = 0.01;  // as the order-1 Riccati test
    SolveSummary s;
    const auto v = solve_semi_lagrangian(DoubleIntegrator{.umax = 4.0, .vbound = 1.5}, g, p, o, s);
    REQUIRE(s.termination != "max_iterations");
    double err = 0.0;
    std::array<double, 2> x;
    for (std::size_t i = 0; i < g.size(); ++i) {
      g.node_coordinates(i, x);
      if (std::max(std::abs(x[0]), std::abs(x[1])) > 0.5 + 1e-9) continue;
      const Eigen::Vector2d e(x[0], x[1]);
      err = std::max(err, std::abs(v[i] - e.dot(pm * e)));
    }
    std::printf("LQ n=%zu order %d: error on |x| <= 0.5 %.3e (%zu sweeps, dt %.4f, %.2f s)\n", n,
                order, err, s.iterations, s.dt, s.wall_seconds);
    return err;
  };
  // 161 control samples (du = 0.05): their floor r du^2 / 4 / lambda = 6.3e-4 bounds how far
  // order 2 can fall, so its errors level off at ~4e-4 and only the 3x is asserted.
  const std::size_t ns[3] = {16, 31, 61};
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k) e1[k] = error(ns[k], 1), e2[k] = error(ns[k], 2);
  for (int k = 0; k < 2; ++k)
    std::printf("LQ observed order %zu -> %zu: order 1 %.2f, order 2 %.2f\n", ns[k], ns[k + 1],
                std::log2(e1[k] / e1[k + 1]), std::log2(e2[k] / e2[k + 1]));
  for (int k = 0; k < 3; ++k) CHECK(e2[k] * 3.0 <= e1[k]);
}

TEST_CASE("order 2 in a spec: defaults, metadata, refusals; the same table on 1 and 2 threads",
          "[hjb][sl][order2]") {
  const std::string base = R"(
[model]
name = "integrator2d"
vmax = 1.0
current = [0.5, 0.0]
[grid]
axes = [ {name = "x", lo = -1, hi = 1, n = 31}, {name = "y", lo = -1, hi = 1, n = 31} ]
[problem]
target = { center = [0.0, 0.0], radius = 0.25 }
[solver_options]
controls = [2, 64]
order = 2
)";
  const Table t = solve_situation(plan_build(base, "o2.toml"), 0);
  const auto m = nlohmann::json::parse(t.metadata_json);
  CHECK(m["order"] == 2);
  CHECK(m["scheme"] == "value_iteration");
  CHECK(m["sweeps"] == "gauss_seidel");
  CHECK(m["foot"] == "heun");
  CHECK(m["dt"].get<double>() == Approx(2.0 * (2.0 / 30) / 1.5));
  CHECK(m["termination"] == "converged");
  const Table t1 = solve_situation(plan_build(base, "o1.toml", {"solver_options.order=1"}), 0);
  CHECK_FALSE(nlohmann::json::parse(t1.metadata_json).contains("order"));
  auto refused = [&](const std::string& set) {
    try {
      plan_build(base, "o2.toml", {set});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(refused("solver_options.scheme=policy_iteration"),
             Catch::Contains("field 'solver_options.scheme'") &&
                 Catch::Contains("\"value_iteration\" with order = 2"));
  CHECK_THAT(refused("solver_options.foot=euler"),
             Catch::Contains("field 'solver_options.foot'") && Catch::Contains("with order = 2"));
  CHECK_THAT(refused("solver_options.order=3"),
             Catch::Contains("field 'solver_options.order': found 3, expected 1 or 2"));
  // Gauss-Seidel blocks do not depend on the thread count, at order 2 too.
  const Grid g = square(41, 1.0);
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.25;
  SolverOptions o;
  o.order = 2;
  o.scheme = Scheme::kValueIteration;
  o.control_samples = {64};
  o.cfl = kCfl;
  const int threads = omp_get_max_threads();
  SolveSummary s1, s2;
  omp_set_num_threads(1);
  const auto v1 = solve_semi_lagrangian(Boat{.current = {0.5, 0.0}}, g, p, o, s1);
  omp_set_num_threads(2);
  const auto v2 = solve_semi_lagrangian(Boat{.current = {0.5, 0.0}}, g, p, o, s2);
  omp_set_num_threads(threads);
  CHECK(v1 == v2);
  o.scheme = Scheme::kPolicyIteration;
  CHECK_THROWS_WITH(solve_semi_lagrangian(Boat{}, g, p, o, s1),
                    Catch::Contains("policy iteration cannot solve it"));
}

TEST_CASE("order 2: the slab solver (--decompose) refuses it", "[hjb][sl][order2]") {
  const Grid g = square(11, 1.0);
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.25;
  SolverOptions o;
  o.order = 2;
  o.scheme = Scheme::kValueIteration;
  o.gauss_seidel = false;
  SerialSlabComm comm;
  SolveSummary s;
  CHECK_THROWS_WITH(solve_semi_lagrangian_slab(Integrator2{}, g, p, o, comm, s),
                    Catch::Contains("--decompose: solver_options.order = 2 is not in the slab"));
}

TEST_CASE("order 2, finite horizon: the distance to a disk marched back, no dip at its kink",
          "[hjb][sl][order2]") {
  // V(x) = max(|x| - 0.6, 0) after T = 0.4 at speed 1 from the terminal max(|x| - 0.2, 0): a
  // convex kink on the circle |x| = 0.6, where a plain cubic would dip below 0.
  const Grid g = square(61, 1.0);
  Problem p;
  p.kind = ProblemKind::kFiniteHorizon;
  p.horizon = 0.4;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.2;
  p.terminal_distance_weight = 1.0;
  double err[3] = {0, 0, 0}, low[3] = {0, 0, 0};
  for (int order = 1; order <= 2; ++order) {
    SolverOptions o;
    o.control_samples = {2, 64};
    o.order = order;
    if (order == 2) o.cfl = kCfl;
    SolveSummary s;
    const auto v = solve_semi_lagrangian(Integrator2{.vmax = 1.0}, g, p, o, s);
    REQUIRE(s.iterations * s.dt == Approx(0.4));
    std::array<double, 2> x;
    for (std::size_t i = 0; i < g.size(); ++i) {
      g.node_coordinates(i, x);
      err[order] =
          std::max(err[order], std::abs(v[i] - std::max(std::hypot(x[0], x[1]) - 0.6, 0.0)));
      low[order] = std::min(low[order], v[i]);
    }
    std::printf("finite horizon order %d: error %.3e, lowest value %.3e (%zu steps of %.4f)\n",
                order, err[order], low[order], s.iterations, s.dt);
  }
  // The limiter's stated bound: a kink between nodes may be passed by (slope jump 1) x dx / 16
  // per interpolation.
  CHECK(low[2] >= -g.axis(0).spacing() / 16.0);
  CHECK(err[2] * 3.0 <= err[1]);
}
