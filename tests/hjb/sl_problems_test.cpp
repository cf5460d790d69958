// Semi-Lagrangian problems against closed forms: disk and box obstacles (shortest paths around
// them), a state constraint (penalised time), exit cost, integrator3d, the AUV kinematic model
// in a current (Zermelo bounds), Gauss-Seidel = Jacobi fixed point, and the tables' outside slope.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"
#include "hjtab/hjb/spec.hpp"

using namespace hjtab;
using namespace hjtab::hjb;
using Catch::Detail::Approx;

namespace {

constexpr double kPi = std::numbers::pi;

Grid square(std::size_t n, double half) {
  return Grid({{"x", -half, half, n, false, "m"}, {"y", -half, half, n, false, "m"}});
}

// Minimum time of the 2-D integrator (vmax = 1, 64 headings) to a disk about (cx, 0).
std::vector<double> integrator_time(const Grid& g, Problem p, double cx, double r,
                                    const Integrator2& m = Integrator2{.vmax = 1.0}) {
  p.kind = ProblemKind::kMinimumTime;
  p.target_center = {cx, 0.0};
  p.target_radius = r;
  SolverOptions o;
  o.scheme = Scheme::kValueIteration;
  o.control_samples = {2, 64};
  o.tolerance = 1e-9;
  SolveSummary s;
  auto v = solve_semi_lagrangian(m, g, p, o, s);
  REQUIRE(s.termination == "converged");
  for (double& x : v) x = kruzkov_to_time(x, 1e3);
  return v;
}

double at(const Grid& g, const std::vector<double>& v, double x, double y) {
  const std::array<double, 2> p{x, y};
  return g.interpolate(v, p);
}

// Zermelo: time from the origin to point d (speed 1 relative to the water, current w).
double zermelo_point(double dx, double dy, double wx, double wy) {
  const double dw = dx * wx + dy * wy, a = 1.0 - (wx * wx + wy * wy);
  return (std::sqrt(dw * dw + a * (dx * dx + dy * dy)) - dw) / a;
}
double zermelo_disk(double x, double y, double r, double wx, double wy) {
  double best = INFINITY;
  for (int k = 0; k < 720; ++k) {
    const double t = 2 * kPi * k / 720.0;
    best = std::min(best, zermelo_point(r * std::cos(t) - x, r * std::sin(t) - y, wx, wy));
  }
  return best;
}

}  // namespace

TEST_CASE("disk obstacle: time = the shortest path around the circle", "[hjb][sl]") {
  // From A = (-0.8, 0) to the target disk (radius 0.05) about B = (0.8, 0) around a disk of
  // radius R = 0.3 at the origin: two tangents sqrt(a^2 - R^2) and the arc R (pi - 2 acos(R/a)).
  const Grid g = square(81, 1.0);
  Problem p;
  p.circles = {{0.0, 0.0, 0.3}};
  p.penalty_weight = 100.0;  // steep enough that cutting into the disk does not pay
  const auto v = integrator_time(g, p, 0.8, 0.05);
  const double a = 0.8, r = 0.3;
  const double exact = 2 * std::sqrt(a * a - r * r) + r * (kPi - 2 * std::acos(r / a)) - 0.05;
  const double t = at(g, v, -0.8, 0.0), dx = g.axis(0).spacing();
  INFO("T(A) " << t << ", shortest path " << exact << ", straight line 1.55, dx " << dx);
  // First order: interpolating across the obstacle's edge inflates it by about a cell, and
  // dL/dR = pi - 2 acos(R / a) = 0.77 (measured +0.047 = 1.9 dx at 81 nodes).
  CHECK(t > exact - 0.5 * dx);
  CHECK(t < exact + 2.5 * dx);
  CHECK(t > 1.55 + 0.1);  // the obstacle lengthens the straight run by 0.114
  // Beside the obstacle's shadow the straight line is free: (-0.8, 0.6) sees B directly.
  CHECK(at(g, v, -0.8, 0.6) == Approx(std::hypot(1.6, 0.6) - 0.05).margin(1.5 * dx));
}

TEST_CASE("box obstacle: a wall is passed over its corners", "[hjb][sl]") {
  // Wall [-0.05, 0.05] x [-1.5, 0.5]: from (-0.5, 0) over (-0.05, 0.5), (0.05, 0.5) to the disk
  // about (0.5, 0): 2 sqrt(0.45^2 + 0.5^2) + 0.1 - 0.05.
  const Grid g = square(81, 1.0);
  Problem p;
  p.boxes = {{-0.05, -1.5, 0.05, 0.5}};
  p.penalty_weight = 1000.0;  // crossing costs W x 0.05^2 = 2.5 s: more than the detour
  const auto v = integrator_time(g, p, 0.5, 0.05);
  const double exact = 2 * std::hypot(0.45, 0.5) + 0.1 - 0.05;
  const double t = at(g, v, -0.5, 0.0), dx = g.axis(0).spacing();
  INFO("T " << t << ", path over the wall " << exact << ", straight 0.95");
  CHECK(t > exact - 0.5 * dx);
  CHECK(t < exact + 2.5 * dx);
  CHECK(t > 0.95 + 0.4);
}

TEST_CASE("state constraint: penalised time = time + weight x integral of the violation",
          "[hjb][sl]") {
  // x <= 0.5 with the target disk (0.05) about (0.8, 0): along y = 0 the best path is straight
  // at full speed (l = 1 + W max(x - 0.5, 0) does not depend on y), so from x0 <= 0.5
  // T = (0.75 - x0) + W 0.25^2 / 2, and from x0 in (0.5, 0.75): (0.75 - x0) + W (0.25^2 - (x0 -
  // 0.5)^2) / 2.
  const Grid g = square(81, 1.0);
  Problem p;
  p.constraints = {{0, -INFINITY, 0.5}, {1, -5.0, 5.0}};  // the second one is never active
  p.penalty_weight = 4.0;
  const auto v = integrator_time(g, p, 0.8, 0.05);
  const double w = 4.0, dx = g.axis(0).spacing();
  double err = 0.0;
  for (double x0 = -0.8; x0 <= 0.7; x0 += 0.1) {
    const double over = std::max(x0 - 0.5, 0.0);
    const double exact = (0.75 - x0) + w * (0.0625 - over * over) / 2;
    err = std::max(err, std::abs(at(g, v, x0, 0.0) - exact));
  }
  INFO("L-inf error along y = 0: " << err << ", dx " << dx);
  CHECK(err < 2.5 * dx);  // first order: the penalty is taken at the node (measured 1.9 dx)
  CHECK(at(g, v, -0.8, 0.0) == Approx(1.55 + w * 0.03125).margin(2.5 * dx));
  CHECK(at(g, v, -0.8, 0.0) > 1.55 + 0.1);  // the violation costs 0.125 s
}

TEST_CASE("exit cost: leaving the box is worth exit_cost", "[hjb][sl]") {
  // Exit worth v_e = 1 - exp(-Te) (Kruzkov): T = min(|x| - r, distance to the boundary + Te).
  const Grid g = square(61, 1.0);
  Problem p;
  p.out_of_domain = OutOfDomain::kExitCost;
  const double te = 0.3;
  p.exit_cost = 1.0 - std::exp(-te);
  const auto v = integrator_time(g, p, 0.0, 0.1);
  double err = 0.0, err_far = 0.0;
  std::array<double, 2> x;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    const double to_target = std::max(std::hypot(x[0], x[1]) - 0.1, 0.0);
    const double to_exit = 1.0 - std::max(std::abs(x[0]), std::abs(x[1])) + te;
    err = std::max(err, std::abs(v[i] - std::min(to_target, to_exit)));
    if (to_exit < to_target - 0.1) err_far = std::max(err_far, std::abs(v[i] - to_exit));
  }
  const double dx = g.axis(0).spacing();
  INFO("L-inf error " << err << ", where the exit wins " << err_far << ", dx " << dx);
  CHECK(err < 1.5 * dx);
  CHECK(err_far < 1.5 * dx);
  // A corner node leaves at once: 0.05 m to the boundary, then the exit cost.
  CHECK(at(g, v, 0.95, 0.95) == Approx(0.05 + te).margin(1.5 * dx));
}

TEST_CASE("integrator3d: minimum time to a ball is distance / vmax", "[hjb][sl]") {
  const Grid g(
      {{"x", -1, 1, 21, false, "m"}, {"y", -1, 1, 21, false, "m"}, {"z", -1, 1, 21, false, "m"}});
  Problem p;
  p.target_center = {0.0, 0.0, 0.0};
  p.target_radius = 0.3;
  SolverOptions o;
  o.scheme = Scheme::kValueIteration;
  o.control_samples = {2, 16, 9};  // speeds 0 and vmax, 16 azimuths, 9 elevations
  o.tolerance = 1e-9;
  SolveSummary s;
  const double vmax = 2.0;
  const auto v = solve_semi_lagrangian(Integrator3{.vmax = vmax}, g, p, o, s);
  double err = 0.0;
  std::array<double, 3> x;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    const double exact = std::max(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - 0.3, 0.0);
    err = std::max(err, std::abs(kruzkov_to_time(v[i], 1e3) - exact / vmax));
  }
  const double dx = g.axis(0).spacing();
  INFO("L-inf error " << err << " s, dx / vmax " << dx / vmax << ", " << s.iterations << " sweeps ("
                      << s.sweeps << ")");
  CHECK(s.termination == "converged");
  CHECK(s.sweeps == "gauss_seidel");
  CHECK(err < 1.5 * dx / vmax);  // O(dx) plus 16 x 9 directions (measured 1.32 dx / vmax)
}

TEST_CASE("auv_kinematic in a current: bounded by Zermelo, equal to it at the best heading",
          "[hjb][sl]") {
  // The AUV's velocities (u along psi, u in [0, umax], plus w) are a subset of the integrator's
  // (|u| <= umax, plus w), so T_auv(x, y, psi) >= T_zermelo(x, y) for every heading, with
  // equality for the heading that Zermelo's straight path needs (no turn).
  const Grid g({{"x", -1, 1, 41, false, "m"},
                {"y", -1, 1, 41, false, "m"},
                {"psi", -kPi, kPi, 32, true, "rad"}});
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.1;
  SolverOptions o;
  o.scheme = Scheme::kValueIteration;
  o.control_samples = {2, 5};
  o.tolerance = 1e-9;
  SolveSummary s;
  const AuvKinematic m{.umin = 0.0, .umax = 1.0, .rmax = 1.0, .current = {0.3, 0.0}};
  const auto v = solve_semi_lagrangian(m, g, p, o, s);
  REQUIRE(s.termination == "converged");
  const double dx = g.axis(0).spacing();
  double below = 0.0, best_err = 0.0;
  std::array<double, 4> worst{};
  for (std::size_t ix = 4; ix < 41 - 4; ix += 4)  // away from the box, where feet are clamped
    for (std::size_t iy = 4; iy < 41 - 4; iy += 4) {
      const double x = -1 + dx * ix, y = -1 + dx * iy;
      if (std::hypot(x, y) < 0.3) continue;
      const double tz = zermelo_disk(x, y, 0.1, 0.3, 0.0);
      double tmin = INFINITY;
      for (std::size_t ip = 0; ip < 32; ++ip) {
        const double t = kruzkov_to_time(v[(ix * 41 + iy) * 32 + ip], 1e3);
        below = std::max(below, tz - t);
        tmin = std::min(tmin, t);
      }
      if (std::abs(tmin - tz) > best_err) worst = {x, y, tz, tmin};
      best_err = std::max(best_err, std::abs(tmin - tz));
    }
  INFO("largest T_zermelo - T_auv " << below << ", best-heading error " << best_err << " at ("
                                    << worst[0] << ", " << worst[1] << "): Zermelo " << worst[2]
                                    << ", AUV " << worst[3] << "; dx " << dx);
  CHECK(below < 1.5 * dx);
  CHECK(best_err < 4.0 * dx);  // first-order in 3-D, psi interpolated (measured 3.1 dx)
  // Upstream, facing the target, the current helps: T = (0.8 - 0.1) / (1 + 0.3).
  const std::array<double, 3> up{-0.8, 0.0, 0.0};
  CHECK(kruzkov_to_time(g.interpolate(v, up), 1e3) == Approx(0.7 / 1.3).margin(1.5 * dx));
  // Facing away it must turn first: slower than facing it, but no slower than drifting (u = 0)
  // with the current onto the target, 0.7 / 0.3.
  const std::array<double, 3> back{-0.8, 0.0, kPi};
  const double t_back = kruzkov_to_time(g.interpolate(v, back), 1e3);
  CHECK(t_back > 0.7 / 1.3 + 1.0);
  CHECK(t_back < 0.7 / 0.3 + 1.5 * dx);
}

TEST_CASE("Gauss-Seidel and Jacobi value iteration reach the same table, on any thread count",
          "[hjb][sl]") {
  const Grid g({{"x", -1, 1, 21, false, "m"},
                {"y", -1, 1, 21, false, "m"},
                {"psi", -kPi, kPi, 16, true, "rad"}});
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.2;
  p.circles = {{0.5, 0.0, 0.15}};
  SolverOptions o;
  o.scheme = Scheme::kValueIteration;
  o.control_samples = {3, 5};
  o.tolerance = 1e-12;
  const Unicycle m{.vmin = 0.0, .vmax = 1.0, .wmax = 1.0};
  SolveSummary sj, s1, s2;
  o.gauss_seidel = false;
  const auto vj = solve_semi_lagrangian(m, g, p, o, sj);
  o.gauss_seidel = true;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto v1 = solve_semi_lagrangian(m, g, p, o, s1);
  omp_set_num_threads(2);
  const auto v2 = solve_semi_lagrangian(m, g, p, o, s2);
  omp_set_num_threads(threads);
  double dj = 0.0, d12 = 0.0;
  for (std::size_t i = 0; i < vj.size(); ++i) {
    dj = std::max(dj, std::abs(vj[i] - v1[i]));
    d12 = std::max(d12, std::abs(v1[i] - v2[i]));
  }
  INFO("Jacobi " << sj.iterations << " sweeps, Gauss-Seidel " << s1.iterations << "; |GS - J| "
                 << dj << ", |1 thread - 2 threads| " << d12);
  CHECK(sj.sweeps == "jacobi");
  CHECK(s1.sweeps == "gauss_seidel");
  // Both stop at a change of 1e-12 of a contraction with factor beta = exp(-h).
  CHECK(dj < 2e-12 / (1 - std::exp(-sj.dt)));
  CHECK(d12 <= 1e-12);
  CHECK(3 * s1.iterations < sj.iterations);
}

TEST_CASE("built tables carry the out-of-domain slope", "[hjb][sl]") {
  // Time tables: 1 / K (no trajectory covers a distance d in less than d / K).
  const std::string time_spec = R"(
[model]
name = "unicycle"
vmax = 2.0
wmax = 1.5
[grid]
axes = [ {name = "x", lo = -1, hi = 1, n = 11}, {name = "y", lo = -1, hi = 1, n = 11},
         {name = "psi", lo = -3.141592653589793, hi = 3.141592653589793, n = 8, periodic = true} ]
[problem]
target = { center = [0.0, 0.0], radius = 0.3 }
[solver_options]
controls = [2, 3]
)";
  const BuildPlan tp = plan_build(time_spec, "time.toml");
  const Table tt = solve_situation(tp, 0);
  const auto tm = nlohmann::json::parse(tt.metadata_json);
  CHECK(tm["outside_slope"].get<double>() == Approx(1.0 / std::hypot(2.0, 1.5)));
  CHECK(tm["sweeps"] == "gauss_seidel");
  // `sweeps = "jacobi"` selects the textbook sweep; the table is the same fixed point.
  const BuildPlan jp = plan_build(time_spec, "time.toml", {"solver_options.sweeps=jacobi"});
  const Table jt = solve_situation(jp, 0);
  CHECK(nlohmann::json::parse(jt.metadata_json)["sweeps"] == "jacobi");
  double dj = 0.0;
  for (std::size_t i = 0; i < tt.values.size(); ++i)
    dj = std::max(dj, std::abs(tt.values[i] - jt.values[i]));
  CHECK(dj < 1e-4);  // times; both stop at a change of 1e-6 in v

  // Cost tables: the discrete Lipschitz constant, which bounds every pair of nodes.
  const std::string cost_spec = R"(
[model]
name = "double_integrator"
umax = 4.0
vbound = 1.5
[grid]
axes = [ {name = "p", lo = -1.5, hi = 1.5, n = 31}, {name = "v", lo = -1.5, hi = 1.5, n = 31} ]
[problem]
kind = "discounted"
q = [1.0, 1.0]
r = [1.0]
[solver_options]
controls = [41]
dt = 0.02
)";
  const BuildPlan cp = plan_build(cost_spec, "cost.toml");
  const Table ct = solve_situation(cp, 0);
  const double slope = nlohmann::json::parse(ct.metadata_json)["outside_slope"].get<double>();
  const Grid& g = ct.grid;
  double worst = 0.0, steepest = 0.0;
  std::array<double, 2> a, b;
  for (std::size_t i = 0; i < g.size(); i += 7)
    for (std::size_t j = 0; j < g.size(); j += 11) {
      g.node_coordinates(i, a);
      g.node_coordinates(j, b);
      const double d = std::hypot(a[0] - b[0], a[1] - b[1]);
      if (d == 0) continue;
      const double ratio = std::abs(ct.values[i] - ct.values[j]) / d;
      worst = std::max(worst, ratio - slope);
      steepest = std::max(steepest, ratio);
    }
  INFO("slope " << slope << ", steepest node pair " << steepest);
  CHECK(worst <= 1e-12);
  CHECK(slope < 1.5 * steepest);  // not a loose bound: within the sqrt(2) of the axis split
}
