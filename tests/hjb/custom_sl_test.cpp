// Built-in models written as custom models give the built-in's semi-Lagrangian table (same grid,
// problem and options) through the C++ API and through a spec; their derived K_f and K lie
// within [1, 1.5] x the built-ins' analytic values.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "hjtab/hjb/custom/sl_instances.hpp"
#include "hjtab/hjb/custom/spec_reader.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/spec.hpp"

using namespace hjtab;
using namespace hjtab::hjb;

namespace {

constexpr double kPi = std::numbers::pi;

struct Comparison {
  double max_difference = 0.0;
  double lipschitz_ratio = 0.0, speed_ratio = 0.0;
  std::size_t iterations = 0;
  double speed = 0.0;  // custom / built-in node-control updates per second (timing, not checked)
};

template <class Builtin>
Comparison compare(const Builtin& builtin, const std::string& model_text, const Grid& grid,
                   const Problem& p, const SolverOptions& o) {
  std::vector<Axis> axes;
  for (std::size_t k = 0; k < grid.ndim(); ++k) axes.push_back(grid.axis(k));
  const CompiledModel cm = read_custom_model(toml::parse(model_text), axes, "t.toml");
  SolveSummary a, b;
  const std::vector<double> v = solve_semi_lagrangian(builtin, grid, p, o, a);
  std::vector<double> w;
  with_custom_model(cm, [&](const auto& m) {
    using M = std::decay_t<decltype(m)>;
    if constexpr (M::kStateDim == Builtin::kStateDim && M::kControlDim == Builtin::kControlDim) {
      CHECK(m.translation_axes() == translation_axes<Builtin>());
      w = solve_semi_lagrangian(m, grid, p, o, b);
    }
  });
  REQUIRE(v.size() == w.size());
  CHECK(a.iterations == b.iterations);
  CHECK(a.sweeps == b.sweeps);
  Comparison c;
  for (std::size_t i = 0; i < v.size(); ++i)
    c.max_difference = std::max(c.max_difference, std::abs(v[i] - w[i]));
  c.iterations = a.iterations;
  c.speed = (b.node_control_updates / b.wall_seconds) / (a.node_control_updates / a.wall_seconds);
  if (builtin.lipschitz_bound() > 0)
    c.lipschitz_ratio = cm.info.lipschitz_bound / builtin.lipschitz_bound();
  c.speed_ratio = cm.info.speed_bound / builtin.speed_bound();
  return c;
}

void check(const Comparison& c, const char* what, bool zero_lipschitz = false) {
  WARN(what << ": max |V_custom - V_builtin| = " << c.max_difference << " over "
            << c.iterations << " sweeps; K_f ratio " << c.lipschitz_ratio << ", K ratio "
            << c.speed_ratio << "; updates/s custom / built-in " << c.speed);
  CHECK(c.max_difference <= 1e-12);
  if (!zero_lipschitz) {
    CHECK(c.lipschitz_ratio >= 1.0);
    CHECK(c.lipschitz_ratio <= 1.5);
  }
  CHECK(c.speed_ratio >= 1.0);
  CHECK(c.speed_ratio <= 1.5);
}

Grid pose_grid(std::size_t n) {
  return Grid({{"x", -1, 1, n, false, ""}, {"y", -1, 1, n, false, ""},
               {"psi", -kPi, kPi, 16, true, ""}});
}

Problem to_disk(double r, std::size_t dims = 2) {
  Problem p;
  p.kind = ProblemKind::kMinimumTime;
  p.target_center.assign(dims, 0.0);
  p.target_radius = r;
  return p;
}

SolverOptions options(std::vector<std::size_t> controls, double dt) {
  SolverOptions o;
  o.scheme = Scheme::kValueIteration;
  o.control_samples = std::move(controls);
  o.dt = dt;
  o.tolerance = 1e-9;
  return o;
}

}  // namespace

TEST_CASE("custom unicycle gives the built-in's SL table", "[hjb][custom]") {
  const char* text = R"~(
name = "custom"
states = ["x", "y", "psi"]
controls = [ {name = "v", lo = 0, hi = 1}, {name = "omega", lo = -1, hi = 1} ]
dynamics = { x = "v*cos(psi)", y = "v*sin(psi)", psi = "omega" }
)~";
  Unicycle u;
  check(compare(u, text, pose_grid(21), to_disk(0.3), options({3, 5}, 0.05)),
        "unicycle, Gauss-Seidel");
  SolverOptions o2 = options({3, 5}, 0.05);
  o2.order = 2;
  o2.foot = FootScheme::kHeun;
  check(compare(u, text, pose_grid(15), to_disk(0.3), o2), "unicycle, order 2");
}

TEST_CASE("custom dubins gives the built-in's SL table (policy iteration)", "[hjb][custom]") {
  const char* text = R"~(
name = "custom"
states = ["x", "y", "psi"]
controls = [ {name = "omega", lo = -1.5, hi = 1.5} ]
parameters = { V = 0.8 }
dynamics = { x = "V*cos(psi)", y = "V*sin(psi)", psi = "omega" }
)~";
  Dubins d;
  d.v = 0.8;
  d.wmax = 1.5;
  SolverOptions o = options({7}, 0.04);
  o.scheme = Scheme::kPolicyIteration;
  check(compare(d, text, pose_grid(21), to_disk(0.25), o), "dubins, policy iteration");
}

TEST_CASE("custom integrator2d with a current gives the built-in's SL table", "[hjb][custom]") {
  const char* text = R"~(
name = "custom"
states = ["x", "y"]
controls = [ {name = "speed", lo = 0, hi = 1}, {name = "heading", lo = -3.141592653589793, hi = 3.141592653589793} ]
parameters = { wx = 0.3, wy = -0.2 }
dynamics = { x = "speed*cos(heading) + wx", y = "speed*sin(heading) + wy" }
)~";
  Integrator2 m;
  m.current = {0.3, -0.2};
  const Grid grid({{"x", -1, 1, 31, false, ""}, {"y", -1, 1, 31, false, ""}});
  check(compare(m, text, grid, to_disk(0.2), options({2, 16}, 0.05)), "integrator2d + current",
        true);
  // Discounted, Jacobi sweeps, Heun feet: another path through the solver.
  Problem p;
  p.kind = ProblemKind::kDiscounted;
  p.q = {1.0, 1.0};
  p.r = {0.1, 0.0};
  SolverOptions o = options({3, 8}, 0.05);
  o.gauss_seidel = false;
  o.foot = FootScheme::kHeun;
  check(compare(m, text, grid, p, o), "integrator2d, discounted, Jacobi, Heun", true);
}

TEST_CASE("custom double integrator gives the built-in's SL table", "[hjb][custom]") {
  const char* text = R"~(
name = "custom"
states = ["p", "v"]
controls = [ {name = "a", lo = -1, hi = 1} ]
dynamics = { p = "v", v = "a" }
)~";
  DoubleIntegrator m;
  m.vbound = 1.0;
  const Grid grid({{"p", -1, 1, 41, false, ""}, {"v", -1, 1, 41, false, ""}});
  check(compare(m, text, grid, to_disk(0.15), options({3}, 0.02)), "double integrator");
}

TEST_CASE("custom model through a spec: the same table, metadata to rebuild it", "[hjb][custom]") {
  auto spec = [](const std::string& model) {
    return model + R"~(
[grid]
axes = [ { name = "x", lo = -1.0, hi = 1.0, n = 15 }, { name = "y", lo = -1.0, hi = 1.0, n = 15 },
         { name = "psi", lo = -3.141592653589793, hi = 3.141592653589793, n = 12, periodic = true } ]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.3 }
store = "time"
constraints = [ { state = "psi", lo = -3.0, hi = 3.0 } ]
[solver_options]
controls = [5]
dt = 0.05
tolerance = 1e-9
)~";
  };
  const std::string builtin = "[model]\nname = \"dubins\"\nv = 1.0\nwmax = 1.0\n";
  const std::string custom = R"~([model]
name = "custom"
states = ["x", "y", "psi"]
controls = [ {name = "omega", lo = -1, hi = 1} ]
dynamics = { x = "cos(psi)", y = "sin(psi)", psi = "omega" }
)~";
  const BuildPlan a = plan_build(spec(builtin), "a.toml"), b = plan_build(spec(custom), "b.toml");
  const Table ta = solve_situation(a, 0), tb = solve_situation(b, 0);
  double diff = 0.0;
  for (std::size_t i = 0; i < ta.values.size(); ++i)
    diff = std::max(diff, std::abs(ta.values[i] - tb.values[i]));
  WARN("spec path, dubins: max |T_custom - T_builtin| = " << diff);
  CHECK(diff <= 1e-12);
  const auto meta = nlohmann::json::parse(tb.metadata_json);
  CHECK(meta["model"] == "custom");
  CHECK(meta["custom_model"]["spec"]["dynamics"]["x"] == "cos(psi)");
  CHECK(meta["custom_model"]["derived"]["translation_axes"] == nlohmann::json::array({"x", "y"}));
  CHECK(meta["custom_model"]["derived"]["affine_in_controls"] == true);
  CHECK(meta["lipschitz_bound"].get<double>() >= 1.0);
  CHECK(meta["lipschitz_bound"].get<double>() <= 1.5);
  const auto set_meta = nlohmann::json::parse(b.metadata_json);
  CHECK(set_meta["model"]["dynamics"]["psi"] == "omega");  // the table as written
  // A constraint names a custom state by its spec name.
  CHECK_THROWS_WITH(plan_build(spec(custom), "b.toml", {"problem.constraints[0].state=\"theta\""}),
                    Catch::Contains("field 'problem.constraints[0].state': found \"theta\", "
                                    "expected a state of custom: \"x\", \"y\", \"psi\""));
}

TEST_CASE("custom model with a disturbance: the game's side of the Model contract",
          "[hjb][custom]") {
  const Grid grid = pose_grid(5);
  std::vector<Axis> axes;
  for (std::size_t k = 0; k < 3; ++k) axes.push_back(grid.axis(k));
  const CompiledModel cm = read_custom_model(toml::parse(R"~(
name = "custom"
states = ["x", "y", "psi"]
controls = [ {name = "omega", lo = -1, hi = 1} ]
disturbances = [ {name = "w", lo = -0.1, hi = 0.3} ]
dynamics = { x = "cos(psi) + w", y = "sin(psi)", psi = "omega" }
)~"),
                                             axes, "t.toml");
  bool called = false;
  with_custom_model(cm, [&](const auto& m) {
    using M = std::decay_t<decltype(m)>;
    if constexpr (requires { M::kDisturbanceDim; }) {
      if constexpr (M::kDisturbanceDim == 1 && M::kStateDim == 3 && M::kControlDim == 1) {
      called = true;
      static_assert(Model<M>);
      CHECK(m.disturbance_lower()[0] == -0.1);
      CHECK(m.disturbance_upper()[0] == 0.3);
      const double x[3] = {0, 0, 0}, u[1] = {0}, d[1] = {-0.1};
      double dx[3];
      m.dynamics(x, u, d, dx);
      CHECK(dx[0] == 1.0 - 0.1);
      m.dynamics(x, u, dx);  // the box center
      CHECK(dx[0] == Approx(1.1).epsilon(1e-15));
      }
    }
  });
  CHECK(called);
}
