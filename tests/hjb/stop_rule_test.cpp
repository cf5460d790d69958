// Stop rules in the table's units (stop_rule.hpp): a tolerance in seconds of T (minimum time) or
// in cost units holds against a tight solve for Jacobi, Gauss-Seidel and policy iteration; the
// schemes agree to it; the old rule (a Kruzkov change) claimed more than it held; progress carries
// the bound and a contraction-rate ETA; the metadata records both.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>

#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/hjb/stop_rule.hpp"

using namespace hjtab;
using namespace hjtab::hjb;
using Catch::Detail::Approx;

namespace {

// Minimum time of the 2-D integrator (speed 1, 16 headings) to a disk in a 8 m box: T up to 5.4 s.
struct Integrator {
  Grid grid{{{"x", -4, 4, 41, false, "m"}, {"y", -4, 4, 41, false, "m"}}};
  Problem problem;
  Integrator() {
    problem.target_center = {0.0, 0.0};
    problem.target_radius = 0.3;
  }
};

struct Solved {
  std::vector<double> t;  // seconds
  SolveSummary s;
};

template <Model M>
Solved solve_time(const M& m, const Grid& g, const Problem& p, SolverOptions o) {
  Solved r;
  const auto v = solve_semi_lagrangian(m, g, p, o, r.s);
  for (double x : v) r.t.push_back(kruzkov_to_time(x, 1e3));
  return r;
}

SolverOptions options(Scheme scheme, bool gauss_seidel, double tolerance,
                      std::vector<std::size_t> controls) {
  SolverOptions o;
  o.scheme = scheme;
  o.gauss_seidel = gauss_seidel;
  o.tolerance = tolerance;
  o.control_samples = std::move(controls);
  return o;
}

// max |a - b| over the nodes the bound of `a` covers (its T at most its horizon).
double covered_diff(const Solved& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.t.size(); ++i)
    if (a.t[i] <= a.s.bound_horizon) d = std::max(d, std::abs(a.t[i] - b[i]));
  return d;
}

const char* name(Scheme scheme, bool gs) {
  return scheme == Scheme::kPolicyIteration ? "policy iteration"
         : gs                               ? "Gauss-Seidel VI"
                                            : "Jacobi VI";
}

}  // namespace

TEST_CASE("stop rule: the bound's algebra", "[hjb][sl][stop_rule]") {
  const double beta = std::exp(-0.05), tol = 1e-4;
  const StopRule rule(ProblemKind::kMinimumTime, beta, tol, 1e3);
  // The horizon is where the tolerance meets the rounding floor: e^-H (1 - e^-tol) = factor x floor.
  const double factor = beta / (1 - beta), floor = StopRule::kFloorUlps * 2.220446049250313e-16;
  CHECK(rule.horizon() == Approx(std::log(-std::expm1(-tol) / (factor * floor))));
  CHECK(StopRule(ProblemKind::kMinimumTime, beta, tol, 5.0).horizon() == 5.0);
  // Values at T = 0, 3 s and one beyond the horizon: the bound is the worst covered node's.
  const std::vector<double> v{0.0, -std::expm1(-3.0), 1.0 - 1e-15, 1.0};
  const ValueScan scan = rule.scan(v.data(), v.size());
  CHECK(scan.beyond == 2);
  CHECK(scan.covered_max == Approx(-std::expm1(-3.0)));
  const StopAssessment a = rule.assess(1e-7, scan);
  const double e = factor * 1e-7, w = std::exp(-3.0);
  CHECK(a.bound == Approx(-std::log1p(-e / w)));
  CHECK(a.bound > e / w);  // the interval bound is above the first-order dT = dv / (1 - v)
  // The needed change is the one whose bound is exactly the tolerance.
  CHECK(rule.assess(a.needed_change, scan).bound == Approx(tol).epsilon(1e-9));
  CHECK(rule.assess(a.needed_change * 0.999, scan).met);
  CHECK_FALSE(rule.assess(a.needed_change * 1.001, scan).met);
  // A Kruzkov error as large as 1 - v leaves T unbounded above.
  CHECK(std::isinf(rule.assess(w / factor * (1 + 1e-9), scan).bound));
  // Cost tables: beta / (1 - beta) x change, every finite node covered.
  const StopRule cost(ProblemKind::kDiscounted, beta, 1e-3, 1e3);
  const ValueScan cs = cost.scan(v.data(), v.size());
  CHECK(cs.beyond == 0);
  CHECK(cost.assess(1e-5, cs).bound == Approx(factor * 1e-5));
  CHECK_THROWS(StopRule(ProblemKind::kMinimumTime, beta, 0.0, 1e3));
  // Contraction rate and sweeps to go.
  CHECK(std::isnan(observed_contraction({1.0, 0.5})));
  CHECK(observed_contraction({1.0, 0.5, 0.25, 0.125}) == Approx(0.5));
  CHECK(std::isnan(observed_contraction({1.0, 1.0, 1.0})));
  CHECK(sweeps_to_go(1e-3, 1e-6, 0.5) == 10.0);
  CHECK(sweeps_to_go(1e-7, 1e-6, 0.5) == 0.0);
}

TEST_CASE("stop rule: tolerances of 1e-2 and 1e-4 s hold against a 1e-10 s solve",
          "[hjb][sl][stop_rule]") {
  const Integrator ig;
  const Integrator2 m{.vmax = 1.0};
  const Solved ref =
      solve_time(m, ig.grid, ig.problem, options(Scheme::kValueIteration, true, 1e-10, {2, 16}));
  REQUIRE(ref.s.converged);
  REQUIRE(ref.s.error_bound <= 1e-10);
  double tmax = 0.0;
  for (double t : ref.t) tmax = std::max(tmax, t);
  REQUIRE(ref.s.bound_horizon > tmax);  // the reference covers every node
  REQUIRE(ref.s.nodes_beyond_horizon == 0);
  for (double tol : {1e-2, 1e-4})
    for (auto [scheme, gs] : {std::pair{Scheme::kValueIteration, false},
                              std::pair{Scheme::kValueIteration, true},
                              std::pair{Scheme::kPolicyIteration, true}}) {
      const Solved r = solve_time(m, ig.grid, ig.problem, options(scheme, gs, tol, {2, 16}));
      const double d = covered_diff(r, ref.t);
      std::printf("stop rule: %s, tolerance %.0e s: %zu sweeps (%zu solves), bound %.3e s, "
                  "measured max %.3e s over T <= %.1f s (%zu nodes beyond)\n",
                  name(scheme, gs), tol, r.s.iterations, r.s.linear_solves, r.s.error_bound, d,
                  r.s.bound_horizon, r.s.nodes_beyond_horizon);
      INFO(name(scheme, gs) << " tolerance " << tol << ": bound " << r.s.error_bound
                            << " measured " << d);
      CHECK(r.s.converged);
      CHECK(r.s.termination != "max_iterations");
      CHECK(r.s.tolerance_unit == "s");
      CHECK(r.s.error_bound <= tol);
      CHECK(r.s.bound_horizon > tmax);
      CHECK(d <= r.s.error_bound + ref.s.error_bound);
      CHECK(d <= tol);
    }
}

TEST_CASE("stop rule: value iteration, Gauss-Seidel and policy iteration agree to the stated "
          "tolerance in seconds",
          "[hjb][sl][stop_rule]") {
  // The unicycle (turn-rate limited) to a disk: T up to about 4 s on 25 x 25 x 16.
  const Grid g({{"x", -2, 2, 25, false, "m"}, {"y", -2, 2, 25, false, "m"},
                {"psi", -std::numbers::pi, std::numbers::pi, 16, true, "rad"}});
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.3;
  const Unicycle m{.vmin = 0.0, .vmax = 1.0, .wmax = 1.0};
  const double tol = 1e-3;
  const Solved vi = solve_time(m, g, p, options(Scheme::kValueIteration, false, tol, {2, 5}));
  const Solved gs = solve_time(m, g, p, options(Scheme::kValueIteration, true, tol, {2, 5}));
  const Solved pi = solve_time(m, g, p, options(Scheme::kPolicyIteration, true, tol, {2, 5}));
  for (const Solved* r : {&vi, &gs, &pi}) {
    CHECK(r->s.converged);
    CHECK(r->s.error_bound <= tol);
  }
  const double d_vi_pi = covered_diff(vi, pi.t), d_gs_pi = covered_diff(gs, pi.t),
               d_vi_gs = covered_diff(vi, gs.t);
  std::printf("stop rule: unicycle, tolerance %.0e s: Jacobi %zu sweeps (bound %.2e), "
              "Gauss-Seidel %zu (%.2e), PI %zu sweeps %zu solves (%.2e); max differences "
              "VI-PI %.3e, GS-PI %.3e, VI-GS %.3e s\n",
              tol, vi.s.iterations, vi.s.error_bound, gs.s.iterations, gs.s.error_bound,
              pi.s.iterations, pi.s.linear_solves, pi.s.error_bound, d_vi_pi, d_gs_pi, d_vi_gs);
  // Each is within its bound of the one fixed point, so two differ by at most the sum ...
  CHECK(d_vi_pi <= vi.s.error_bound + pi.s.error_bound);
  CHECK(d_gs_pi <= gs.s.error_bound + pi.s.error_bound);
  CHECK(d_vi_gs <= vi.s.error_bound + gs.s.error_bound);
  // ... and here by less than the tolerance itself.
  CHECK(d_vi_pi <= tol);
  CHECK(d_gs_pi <= tol);
  CHECK(d_vi_gs <= tol);
}

TEST_CASE("stop rule: the old Kruzkov-change stop claimed more than it held", "[hjb][sl][stop_rule]") {
  // Issue 19: `tolerance = 1e-4` on the Kruzkov change stopped auv3dof with 0.886 s errors. Here:
  // Jacobi sweeps, stopped at the first change below 1e-4 as the old rule did.
  const Integrator ig;
  const Integrator2 m{.vmax = 1.0};
  const Solved ref =
      solve_time(m, ig.grid, ig.problem, options(Scheme::kValueIteration, false, 1e-10, {2, 16}));
  REQUIRE(ref.s.converged);
  std::size_t old_stop = 0;
  while (old_stop < ref.s.residuals.size() && !(ref.s.residuals[old_stop] < 1e-4)) ++old_stop;
  REQUIRE(old_stop + 1 < ref.s.residuals.size());
  SolverOptions o = options(Scheme::kValueIteration, false, 1e-4, {2, 16});
  o.max_iterations = old_stop + 1;  // the same sweeps, stopped where the old rule stopped
  const Solved old = solve_time(m, ig.grid, ig.problem, o);
  o.max_iterations = 100000;
  const Solved now = solve_time(m, ig.grid, ig.problem, o);
  const double d_old = covered_diff(old, ref.t), d_now = covered_diff(now, ref.t);
  std::printf("stop rule: old rule (Kruzkov change < 1e-4) stopped after %zu sweeps with a max "
              "error of %.3e s (its bound %.3e s); the seconds rule after %zu sweeps: %.3e s "
              "(bound %.3e s)\n",
              old.s.iterations, d_old, old.s.error_bound, now.s.iterations, d_now,
              now.s.error_bound);
  CHECK(old.s.residuals.back() < 1e-4);  // the old rule would have said "converged"
  CHECK(d_old > 1e-4);                   // but its table was off by more than "1e-4"
  CHECK_FALSE(old.s.converged);          // the new rule does not stop there
  CHECK(old.s.termination == "max_iterations");
  CHECK(old.s.error_bound > 1e-4);
  CHECK(old.s.error_bound >= d_old);  // and its bound there says so
  CHECK(now.s.converged);
  CHECK(now.s.iterations > old.s.iterations);
  CHECK(d_now <= 1e-4);
}

TEST_CASE("stop rule: a discounted cost table's tolerance in cost units", "[hjb][sl][stop_rule]") {
  const Grid g({{"p", -1.5, 1.5, 21, false, "m"}, {"v", -1.5, 1.5, 21, false, "m/s"}});
  Problem p;
  p.kind = ProblemKind::kDiscounted;
  p.discount_rate = 1.0;
  p.q = {1.0, 1.0};
  p.r = {1.0};
  const DoubleIntegrator m{.umax = 4.0, .vbound = 1.5};
  SolveSummary sr, s;
  const auto ref =
      solve_semi_lagrangian(m, g, p, options(Scheme::kValueIteration, false, 1e-10, {21}), sr);
  const auto v = solve_semi_lagrangian(m, g, p, options(Scheme::kValueIteration, false, 1e-3, {21}), s);
  double d = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) d = std::max(d, std::abs(v[i] - ref[i]));
  std::printf("stop rule: discounted LQ, tolerance 1e-3: %zu sweeps, bound %.3e, measured %.3e, "
              "last change %.3e (contraction %.4f)\n",
              s.iterations, s.error_bound, d, s.residuals.back(), s.contraction);
  CHECK(s.tolerance_unit == "cost");
  CHECK(s.converged);
  CHECK(s.contraction == Approx(std::exp(-s.dt)));
  CHECK(s.error_bound == Approx(s.contraction / (1 - s.contraction) * s.residuals.back()));
  CHECK(s.error_bound <= 1e-3);
  CHECK(d <= s.error_bound + sr.error_bound);
  // Finite horizon: not iterative, no tolerance.
  p.kind = ProblemKind::kFiniteHorizon;
  p.q_terminal = {1.0, 1.0};
  SolveSummary sf;
  solve_semi_lagrangian(m, g, p, options(Scheme::kValueIteration, false, 1e-3, {21}), sf);
  CHECK(sf.termination == "horizon");
  CHECK(sf.tolerance_unit.empty());
  CHECK(sf.converged);
}

namespace {
struct Recorder {
  std::vector<SweepProgress> seen;
  static void on(void* self, const SweepProgress& p) { static_cast<Recorder*>(self)->seen.push_back(p); }
};
}  // namespace

TEST_CASE("stop rule: progress carries the bound in seconds and a contraction-rate ETA",
          "[hjb][sl][stop_rule]") {
  const Integrator ig;
  Recorder rec;
  SolveSummary s;
  solve_semi_lagrangian(Integrator2{.vmax = 1.0}, ig.grid, ig.problem,
                        options(Scheme::kValueIteration, false, 1e-6, {2, 16}), s,
                        {&rec, nullptr, &Recorder::on});
  REQUIRE(rec.seen.size() == s.iterations);
  const SweepProgress& last = rec.seen.back();
  CHECK(std::string(last.unit) == "s");
  CHECK(last.bound == s.error_bound);
  CHECK(last.sweeps_left == 0.0);
  CHECK(last.tolerance == 1e-6);
  // Halfway, the rate's prediction of the total is within a factor 1.5 of what it took.
  const SweepProgress& mid = rec.seen[s.iterations / 2];
  REQUIRE(std::isfinite(mid.sweeps_left));
  const double predicted = static_cast<double>(mid.sweep) + mid.sweeps_left;
  INFO("at sweep " << mid.sweep << " rate " << mid.rate << " predicted " << predicted << " of "
                   << s.iterations);
  CHECK(predicted >= s.iterations / 1.5);
  CHECK(predicted <= s.iterations * 1.5);
}

TEST_CASE("stop rule: the spec's tolerance_horizon and the metadata's record", "[hjb][sl][stop_rule]") {
  const std::string spec = R"(
[model]
name = "integrator2d"
[grid]
axes = [{name = "x", lo = -2, hi = 2, n = 21}, {name = "y", lo = -2, hi = 2, n = 21}]
[problem]
target = {center = [0, 0], radius = 0.3}
[solver_options]
scheme = "value_iteration"
controls = [2, 16]
tolerance = 1e-3
tolerance_horizon = 2.0
)";
  const BuildPlan plan = plan_build(spec, "stop.toml");
  const Table t = solve_situation(plan, 0);
  const auto meta = nlohmann::json::parse(t.metadata_json);
  INFO(meta.dump());
  REQUIRE(meta.contains("stop_rule"));
  const auto& r = meta["stop_rule"];
  CHECK(r["unit"] == "s");
  CHECK(r["tolerance"] == 1e-3);
  CHECK(r["horizon"] == 2.0);
  CHECK(r["error_bound"].get<double>() <= 1e-3);
  CHECK(r["nodes_beyond_horizon"].get<std::size_t>() > 0);  // the corners are over 2 s away
  CHECK(r["error_bounds"].size() == meta["iterations"].get<std::size_t>());
  CHECK(meta["converged"] == true);
}
