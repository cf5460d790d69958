// Issue 21: every output time from one solve (t = 0 included), helperOC's minVOverTime tube,
// the costate-dependent dissipations (GLF / LLF / LLLF), progress, and the build entry's tables
// per time with the time to reach of unreached nodes set to the chosen value.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "hjtab/hjb/levelset/build.hpp"
#include "hjtab/hjb/levelset/models.hpp"
#include "hjtab/hjb/levelset/solver.hpp"
#include "hjtab/hjb/levelset/spec.hpp"

using namespace hjtab;
using namespace hjtab::hjb::levelset;

namespace {

// air3D on a coarse version of ToolboxLS's grid (first order: fast).
LevelSetProblem air3d_problem() {
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -6, 20, 26, false, ""}, Axis{"y", -10, 10, 20, false, ""},
                    Axis{"psi", 0, 2 * M_PI, 25, true, "rad"}});
  std::vector<double> x(3);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 5.0);
  }
  return prob;
}

LevelSetOptions first_order(double final_time, std::vector<double> outputs) {
  LevelSetOptions opt;
  opt.scheme = Scheme::kUpwind1;
  opt.integrator = Integrator::kEuler;
  opt.final_time = final_time;
  opt.output_times = std::move(outputs);
  opt.threads = 1;
  return opt;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

}  // namespace

TEST_CASE("levelset: the output times of one solve equal separate solves", "[hjb][levelset][outputs]") {
  const LevelSetProblem prob = air3d_problem();
  const LevelSetResult all =
      solve_levelset(Air3D{}, prob, first_order(1.4, {0.0, 0.35, 0.7, 1.05, 1.4}));
  REQUIRE(all.times == std::vector<double>{0.0, 0.35, 0.7, 1.05, 1.4});
  CHECK(all.values[0] == prob.target);  // t = 0 is the target function itself
  // The same step sequence (its steps also end on 0.35): equal to round-off.
  const LevelSetResult same = solve_levelset(Air3D{}, prob, first_order(0.7, {0.35, 0.7}));
  CHECK(max_diff(same.values.back(), all.values[2]) <= 1e-12);
  CHECK(same.summary.steps * 2 == all.summary.steps);
  // Without the stop at 0.35 the steps differ near it: within the first-order time error O(dt)
  // (dt = 0.015 here; measured 2.6e-4).
  const LevelSetResult other = solve_levelset(Air3D{}, prob, first_order(0.7, {}));
  const double d = max_diff(other.values.back(), all.values[2]);
  std::printf("outputs: one solve vs a solve without the stop at 0.35: %.3g\n", d);
  CHECK(d > 0.0);
  CHECK(d <= 0.005);
  // A time axis of the TableSet.
  const TableSet set = all.to_table_set();
  REQUIRE(set.parameter_names() == std::vector<std::string>{"t"});
  CHECK(set.parameters(0)[0] == 0.0);
  CHECK(set.parameters(4)[0] == 1.4);
}

TEST_CASE("levelset: minVOverTime tube", "[hjb][levelset][outputs]") {
  const LevelSetProblem prob = air3d_problem();
  LevelSetOptions clip = first_order(1.4, {0.7, 1.4});
  LevelSetOptions minv = clip;
  minv.tube = TubeMethod::kMinOverTime;
  // Euler: min(V + h r, V) = V + h min(r, 0), the clipped rate, to the bit.
  CHECK(solve_levelset(Air3D{}, prob, minv).values == solve_levelset(Air3D{}, prob, clip).values);
  // RK3: the stages differ (clipped rates vs a minimum after the step), the tube stays a tube;
  // the two differ by the scheme's error on this coarse grid (measured 0.030).
  clip.scheme = minv.scheme = Scheme::kWeno5;
  clip.integrator = minv.integrator = Integrator::kRk3;
  const LevelSetResult a = solve_levelset(Air3D{}, prob, clip);
  const LevelSetResult b = solve_levelset(Air3D{}, prob, minv);
  CHECK(a.summary.steps == b.summary.steps);
  const double d = max_diff(a.values.back(), b.values.back());
  std::printf("tube: |minVOverTime - termRestrictUpdate| with WENO5/RK3: %.3g\n", d);
  CHECK(d > 0.0);
  CHECK(d <= 0.05);
  for (std::size_t i = 0; i < prob.target.size(); ++i) {
    REQUIRE(b.values[0][i] <= prob.target[i]);
    REQUIRE(b.values[1][i] <= b.values[0][i]);
  }
}

TEST_CASE("levelset: unicycle alpha over a costate box", "[hjb][levelset][dissipation]") {
  Grid g({Axis{"x", -1, 1, 5, false, ""}, Axis{"y", -1, 1, 5, false, ""},
          Axis{"th", 0, 2 * M_PI, 8, true, ""}});
  Unicycle m;
  m.v_min = 0.25;
  m.v_max = 1.0;
  m.w_max = 2.0;
  const auto k = m.kernel<double>(g);
  const std::size_t idx[3] = {0, 0, 1};  // th = pi/4: heading (c, c)
  const double c = std::cos(M_PI / 4), x[3] = {0, 0, M_PI / 4};
  double a[3];
  const double lo1[3] = {0.5, 0.1, -1}, hi1[3] = {2, 1, 1};  // q > 0: the minimiser's v_min
  k.alpha_range(x, idx, lo1, hi1, a);
  CHECK(a[0] == Approx(0.25 * c));
  CHECK(a[1] == Approx(0.25 * c));
  CHECK(a[2] == 2.0);
  const double lo2[3] = {-2, -1, -1}, hi2[3] = {-0.5, -0.1, 1};  // q < 0: v_max
  k.alpha_range(x, idx, lo2, hi2, a);
  CHECK(a[0] == Approx(c));
  const double lo3[3] = {-1, -1, -1}, hi3[3] = {1, 1, 1};  // q spans 0: the larger speed
  k.alpha_range(x, idx, lo3, hi3, a);
  CHECK(a[0] == Approx(c));
  double bound[3];
  k.alpha(x, idx, bound);
  CHECK(bound[0] == Approx(c));
}

TEST_CASE("levelset: GLF, LLF and LLLF", "[hjb][levelset][dissipation]") {
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -3, 3, 25, false, ""}, Axis{"y", -3, 3, 25, false, ""},
                    Axis{"th", -M_PI, M_PI, 24, true, "rad"}});
  std::vector<double> x(3);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 1.0);
  }
  LevelSetOptions opt;
  opt.scheme = Scheme::kEno2;
  opt.integrator = Integrator::kRk2;
  opt.final_time = 1.0;
  opt.threads = 1;
  auto run = [&](const auto& model, Dissipation d) {
    LevelSetOptions o = opt;
    o.dissipation = d;
    return solve_levelset(model, prob, o);
  };
  // Dubins' bound does not depend on the costate: the three are the same scheme.
  const LevelSetResult dg = run(Dubins{}, Dissipation::kGlobal);
  CHECK(run(Dubins{}, Dissipation::kLocal).values == dg.values);
  CHECK(run(Dubins{}, Dissipation::kLocalLocal).values == dg.values);
  // The unicycle's does: LLLF narrows the speed where q keeps its sign near a node.
  Unicycle u;
  u.v_min = 0.25;
  const LevelSetResult g = run(u, Dissipation::kGlobal), l = run(u, Dissipation::kLocal),
                       ll = run(u, Dissipation::kLocalLocal), gm = run(u, Dissipation::kGlobalMax);
  CHECK(g.summary.steps == l.summary.steps);
  CHECK(g.summary.steps == ll.summary.steps);
  CHECK(g.summary.steps == gm.summary.steps);
  const double d_ll = max_diff(ll.values.back(), g.values.back()),
               d_l = max_diff(l.values.back(), g.values.back()),
               d_gm = max_diff(gm.values.back(), g.values.back());
  std::printf("unicycle: |LLLF - GLF| %.4g, |LLF - GLF| %.4g, |global_max - GLF| %.4g\n", d_ll, d_l,
              d_gm);
  CHECK(d_ll > 1e-6);
  // Consistent schemes: the dissipations change V by the scheme's error only, O(dx) = 0.25 for
  // the added first-order dissipation of global_max.
  CHECK(d_ll < 0.05);
  CHECK(d_l < 0.05);
  CHECK(d_gm < 0.5 * 0.25);
}

TEST_CASE("levelset: progress after every step", "[hjb][levelset][outputs]") {
  struct Seen {
    std::vector<double> tau;
    std::size_t last_steps = 0;
    double final_time = 0;
  } seen;
  LevelSetOptions opt = first_order(0.7, {0.35});
  opt.progress_context = &seen;
  opt.progress = [](void* c, double tau, double final_time, std::size_t steps) {
    auto* s = static_cast<Seen*>(c);
    s->tau.push_back(tau);
    s->last_steps = steps;
    s->final_time = final_time;
  };
  const LevelSetResult r = solve_levelset(Air3D{}, air3d_problem(), opt);
  CHECK(seen.tau.size() == r.summary.steps);
  CHECK(seen.last_steps == r.summary.steps);
  CHECK(seen.tau.back() == 0.7);
  CHECK(seen.final_time == 0.7);
  CHECK(std::is_sorted(seen.tau.begin(), seen.tau.end()));
}

TEST_CASE("levelset build entry: a table per output time, unreached chosen", "[hjb][levelset][outputs]") {
  const std::string toml = R"(
[levelset]
model = "dubins"
scheme = "upwind1"
integrator = "euler"
final_time = 1.0
output_times = [0.0, 0.5]
time_to_reach = true
unreached = 7.5
axes = [
  { name = "x", lo = -3.0, hi = 3.0, n = 25 },
  { name = "y", lo = -3.0, hi = 3.0, n = 25 },
  { name = "th", lo = -3.141592653589793, hi = 3.141592653589793, n = 16, periodic = true },
]
target = { shape = "cylinder", center = [0.0, 0.0, 0.0], radius = 1.0, ignore = ["th"] }
)";
  CHECK(situation_output_times(toml, "t.toml") == std::vector<double>{0.0, 0.5, 1.0});
  const Grid grid({Axis{"x", -3, 3, 25, false, ""}, Axis{"y", -3, 3, 25, false, ""},
                   Axis{"th", -M_PI, M_PI, 16, true, ""}});
  const SituationTables s = solve_situation_tables(toml, "t.toml", grid);
  REQUIRE(s.tables.size() == 3);
  std::vector<double> x(3);
  std::size_t unreached = 0;
  for (std::size_t f = 0; f < grid.size(); ++f) {
    grid.node_coordinates(f, x);
    const double t0 = s.tables[0].values[f], t1 = s.tables[1].values[f], t2 = s.tables[2].values[f];
    // t = 0: reached (0) exactly inside the target.
    REQUIRE(t0 == (std::hypot(x[0], x[1]) - 1.0 <= 0 ? 0.0 : 7.5));
    // Within 0.5: the time to reach of the whole horizon where it is <= 0.5, else unreached.
    REQUIRE(t1 == (t2 <= 0.5 ? t2 : 7.5));
    REQUIRE((t2 == 7.5 || (t2 >= 0 && t2 <= 1.0)));
    unreached += t2 == 7.5;
  }
  CHECK(unreached > 0);
  CHECK(unreached < grid.size());
  CHECK(s.summary.steps > 0);
}

TEST_CASE("levelset spec: dissipation, brt_method and unreached", "[hjb][levelset][outputs]") {
  const std::string base = R"(
[levelset]
model = "dubins"
final_time = 1.0
axes = [
  { name = "x", lo = -3.0, hi = 3.0, n = 5 },
  { name = "y", lo = -3.0, hi = 3.0, n = 5 },
  { name = "th", lo = -3.141592653589793, hi = 3.141592653589793, n = 4, periodic = true },
]
target = { shape = "cylinder", center = [0.0, 0.0, 0.0], radius = 1.0, ignore = ["th"] }
)";
  const LevelSetSpec d = parse_levelset_spec_text(base, "s.toml");
  CHECK(d.options.dissipation == Dissipation::kGlobal);  // ToolboxLS's GLF
  CHECK(d.options.tube == TubeMethod::kRestrictUpdate);
  CHECK(d.unreached == -1.0);
  const LevelSetSpec s = parse_levelset_spec_text(
      base + "dissipation = \"local_local\"\nbrt_method = \"min_over_time\"\nunreached = 9.0\n",
      "s.toml");
  CHECK(s.options.dissipation == Dissipation::kLocalLocal);
  CHECK(s.options.tube == TubeMethod::kMinOverTime);
  CHECK(s.unreached == 9.0);
  CHECK(parse_levelset_spec_text(base + "dissipation = \"global_max\"\n", "s.toml").options.dissipation ==
        Dissipation::kGlobalMax);
  CHECK_THROWS_WITH(parse_levelset_spec_text(base + "dissipation = \"glf\"\n", "s.toml"),
                    Catch::Contains("s.toml: field 'levelset.dissipation': found \"glf\", expected one "
                                    "of \"global\", \"local\", \"local_local\", \"global_max\""));
  CHECK_THROWS_WITH(parse_levelset_spec_text(base + "brt_method = \"min\"\n", "s.toml"),
                    Catch::Contains("s.toml: field 'levelset.brt_method': found \"min\", expected one "
                                    "of \"restrict_update\", \"min_over_time\""));
  CHECK_THROWS_WITH(parse_levelset_spec_text(base + "unreached = \"inf\"\n", "s.toml"),
                    Catch::Contains("unreached"));
}
