// The [model] name = "custom" reader: what it derives (translation axes, affinity, bounds, user
// overrides, metadata), the compile cache (hit, timing, no compiler), and bad input, each
// refused with its one message naming the file and the field.
#include <stdlib.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "hjtab/error.hpp"
#include "hjtab/hjb/custom/compile.hpp"
#include "hjtab/hjb/custom/spec_reader.hpp"
#include "hjtab/hjb/spec.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::hjb;
using Catch::Matchers::Contains;

namespace {

constexpr double kPi = std::numbers::pi;

std::vector<Axis> unicycle_axes() {
  return {{"x", -1, 1, 11, false, "m"}, {"y", -1, 1, 11, false, "m"},
          {"psi", -kPi, kPi, 16, true, "rad"}};
}

const char* kUnicycle = R"~(
name = "custom"
states = ["x", "y", "psi"]
controls = [ {name = "v", lo = 0, hi = 1, unit = "m/s"}, {name = "omega", lo = -1, hi = 1} ]
dynamics = { x = "v*cos(psi)", y = "v*sin(psi)", psi = "omega" }
)~";

CompiledModel read(const std::string& model_text, const std::vector<Axis>& axes = unicycle_axes()) {
  const toml::table t = toml::parse(model_text);
  return read_custom_model(t, axes, "spec.toml");
}

// An environment variable set for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* v = std::getenv(name)) old_ = v, had_ = true;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() { had_ ? ::setenv(name_, old_.c_str(), 1) : ::unsetenv(name_); }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

}  // namespace

TEST_CASE("custom model: the unicycle's derived quantities", "[hjb][custom]") {
  const CompiledModel m = read(kUnicycle);
  CHECK(m.state_dim() == 3);
  CHECK(m.control_dim() == 2);
  CHECK(m.disturbance_dim() == 0);
  CHECK(m.info.translation == std::vector<bool>{true, true, false});
  CHECK(m.info.affine_in_u);
  CHECK(m.info.affine_in_d);  // no disturbance: trivially
  CHECK(m.info.lipschitz_bound >= 1.0);
  CHECK(m.info.lipschitz_bound <= 1.5);
  CHECK(m.info.speed_bound >= std::hypot(1.0, 1.0));
  CHECK(m.info.speed_bound <= 1.5 * std::hypot(1.0, 1.0));
  CHECK_FALSE(m.info.bounds_from_user);
  CHECK(m.info.controls[0].unit == "m/s");
  CHECK(m.info.states[2].hi == kPi);
  CHECK(m.info.source_hash.size() == 16);
  // The compiled f is the unicycle's.
  const double x[3] = {0.1, 0.2, 0.7}, u[2] = {0.8, -0.3};
  double dx[3];
  m.dynamics(x, u, nullptr, dx);
  CHECK(dx[0] == 0.8 * std::cos(0.7));
  CHECK(dx[1] == 0.8 * std::sin(0.7));
  CHECK(dx[2] == -0.3);
}

TEST_CASE("custom model: parameters, disturbances, user bounds, se2 and metadata",
          "[hjb][custom]") {
  const CompiledModel m = read(R"~(
name = "custom"
states = ["x", "y", "psi"]
controls = [ {name = "omega", lo = -1, hi = 1} ]
disturbances = [ {name = "wx", lo = -0.2, hi = 0.2}, {name = "wy", lo = 0, hi = 0} ]
parameters = { V = 1.5 }
dynamics = { x = "V*cos(psi) + wx", y = "V*sin(psi) + wy", psi = "omega" }
speed_bound = 3.0
se2 = ["x", "y", "psi"]
)~");
  CHECK(m.disturbance_dim() == 2);  // lo == hi is allowed: a fixed input
  CHECK(m.info.parameter_names == std::vector<std::string>{"V"});
  CHECK(m.info.parameter_values == std::vector<double>{1.5});
  CHECK(m.info.affine_in_u);
  CHECK(m.info.affine_in_d);
  CHECK(m.info.speed_bound == 3.0);  // the user's
  CHECK(m.info.bounds_from_user);
  CHECK(m.info.lipschitz_bound >= 1.5);  // derived
  CHECK(m.info.lipschitz_bound <= 1.5 * 1.5);
  CHECK(m.info.se2_axes == std::array<int, 3>{0, 1, 2});
  const double x[3] = {0, 0, 0.5}, u[1] = {0.25}, d[2] = {0.1, 0.0};
  double dx[3];
  m.dynamics(x, u, d, dx);
  CHECK(dx[0] == 1.5 * std::cos(0.5) + 0.1);
  const auto j = nlohmann::json::parse(custom_model_json(m.info));
  CHECK(j["spec"]["dynamics"]["x"] == "V*cos(psi) + wx");
  CHECK(j["spec"]["parameters"]["V"] == 1.5);
  CHECK(j["spec"]["disturbances"][0]["name"] == "wx");
  CHECK(j["spec"]["se2"][2] == "psi");
  CHECK(j["derived"]["translation_axes"] == nlohmann::json::array({"x", "y"}));
  CHECK(j["derived"]["affine_in_controls"] == true);
  CHECK(j["derived"]["speed_bound"] == 3.0);

  const CompiledModel n = read(R"~(
name = "custom"
states = ["x", "y", "psi"]
controls = [ {name = "speed", lo = 0, hi = 1}, {name = "heading", lo = -3.14, hi = 3.14} ]
dynamics = { x = "speed*cos(heading)", y = "speed*sin(heading)", psi = "x^2" }
)~");
  CHECK_FALSE(n.info.affine_in_u);
  CHECK(n.info.translation == std::vector<bool>{false, true, true});
}

TEST_CASE("custom model: the compile cache is hit the second time, both timed", "[hjb][custom]") {
  test::TempDir dir;
  ScopedEnv cache("HJTAB_MODEL_CACHE", (dir / "models").string());
  // A source no other test compiles (the comment makes the hash this test's own).
  const std::string c = "/* cache test */\nvoid hjtab_f(const double* x, const double* u, const "
                        "double* d, const double* p, double* dx) { (void)u; (void)d; (void)p; "
                        "dx[0] = 2.0 * x[0]; }\n";
  const custom::LoadedModel a = custom::compile_and_load(c, "t.toml");
  const custom::LoadedModel b = custom::compile_and_load(c, "t.toml");
  WARN("compile " << a.seconds << " s (cache miss), " << b.seconds << " s (cache hit)");
  CHECK_FALSE(a.cache_hit);
  CHECK(b.cache_hit);
  CHECK(a.hash == b.hash);
  CHECK(a.seconds < 2.0);
  CHECK(b.seconds < 0.5);  // a dlopen (measured a few ms; generous for loaded machines)
  CHECK(std::filesystem::exists(dir / "models" / ("hjtab_model_" + a.hash + ".so")));
  CHECK(std::filesystem::exists(dir / "models" / ("hjtab_model_" + a.hash + ".c")));
  std::size_t files = 0;  // no temporaries left behind
  for (const auto& e : std::filesystem::directory_iterator(dir / "models")) {
    (void)e;
    ++files;
  }
  CHECK(files == 2);
  const double x = 3.0;
  double dx = 0;
  b.f(&x, nullptr, nullptr, nullptr, &dx);
  CHECK(dx == 6.0);
  // A different source is a different entry.
  const custom::LoadedModel other = custom::compile_and_load(c + "/* other */\n", "t.toml");
  CHECK(other.hash != a.hash);
  CHECK_FALSE(other.cache_hit);
  // The cache location's fallbacks.
  {
    ScopedEnv none("HJTAB_MODEL_CACHE", "");
    ScopedEnv xdg("XDG_CACHE_HOME", "/xdg");
    CHECK(custom::model_cache_dir() == "/xdg/hjtab/models");
  }
}

TEST_CASE("custom model: no working compiler says what to install", "[hjb][custom]") {
  test::TempDir dir;
  ScopedEnv cache("HJTAB_MODEL_CACHE", (dir / "models").string());
  ScopedEnv cc("HJTAB_CC", "/nonexistent/cc");
  CHECK_THROWS_WITH(read(kUnicycle),
                    "spec.toml: field 'model': no working C compiler to compile the custom model "
                    "(tried /nonexistent/cc from $HJTAB_CC); install one with `apt-get install "
                    "-y gcc`, or set HJTAB_CC");
}

TEST_CASE("custom model: bad input is refused with the file, the field and the position",
          "[hjb][custom]") {
  auto with = [](const std::string& dynamics, const std::string& extra = "") {
    return std::string(R"~(
name = "custom"
states = ["x", "y", "psi"]
controls = [ {name = "v", lo = 0, hi = 1}, {name = "omega", lo = -1, hi = 1} ]
dynamics = )~") + dynamics + "\n" + extra;
  };
  const std::string good = R"~({ x = "v*cos(psi)", y = "v*sin(psi)", psi = "omega" })~";
  // 1. syntax error: column and caret
  CHECK_THROWS_WITH(read(with(R"~({ x = "v*cos(psi +", y = "v*sin(psi)", psi = "omega" })~")),
                    "spec.toml: field 'model.dynamics.x': syntax error at column 12: expected a "
                    "number, a name or '(', found the end of the text\n  v*cos(psi +\n"
                    "             ^");
  // 2. unknown name, with the allowed ones
  CHECK_THROWS_WITH(read(with(R"~({ x = "v*cos(psi)", y = "v*sin(theta)", psi = "omega" })~")),
                    Contains("spec.toml: field 'model.dynamics.y': unknown name 'theta' at column "
                             "7; allowed: states x, y, psi; controls v, omega; constant pi"));
  // 3. a state missing from the grid
  CHECK_THROWS_WITH(read(R"~(
name = "custom"
states = ["x", "y", "theta"]
controls = [ {name = "omega", lo = -1, hi = 1} ]
dynamics = { x = "1", y = "1", theta = "omega" })~"),
                    "spec.toml: field 'model.states': found [\"x\", \"y\", \"theta\"], expected "
                    "the grid axes' names in order, [\"x\", \"y\", \"psi\"]: state \"theta\" is "
                    "missing from the grid (no grid.axes entry named \"theta\")");
  // 4. a grid axis with no state
  CHECK_THROWS_WITH(read(R"~(
name = "custom"
states = ["x", "y"]
controls = [ {name = "omega", lo = -1, hi = 1} ]
dynamics = { x = "1", y = "omega" })~"),
                    "spec.toml: field 'model.states': found [\"x\", \"y\"], expected the grid "
                    "axes' names in order, [\"x\", \"y\", \"psi\"]: grid axis \"psi\" "
                    "(grid.axes[2]) has no state");
  // 5. the states in another order than the grid's
  CHECK_THROWS_WITH(read(R"~(
name = "custom"
states = ["y", "x", "psi"]
controls = [ {name = "omega", lo = -1, hi = 1} ]
dynamics = { x = "1", y = "1", psi = "omega" })~"),
                    Contains("(the same names, in another order)"));
  // 6. a dynamics entry missing
  CHECK_THROWS_WITH(read(with(R"~({ x = "v*cos(psi)", y = "v*sin(psi)" })~")),
                    "spec.toml: field 'model.dynamics.psi': found nothing, expected the "
                    "expression of dpsi/dt (every state needs one)");
  // 7. an extra dynamics entry
  CHECK_THROWS_WITH(
      read(with(R"~({ x = "v*cos(psi)", y = "v*sin(psi)", psi = "omega", z = "1" })~")),
      "spec.toml: field 'model.dynamics.z': found \"1\", expected one entry per state [\"x\", "
      "\"y\", \"psi\"]: \"z\" is not a state");
  // 8. an empty control box
  CHECK_THROWS_WITH(read(R"~(
name = "custom"
states = ["x", "y", "psi"]
controls = [ {name = "v", lo = 1, hi = 0}, {name = "omega", lo = -1, hi = 1} ]
dynamics = { x = "v*cos(psi)", y = "v*sin(psi)", psi = "omega" })~"),
                    "spec.toml: field 'model.controls[0].hi': found 0, expected a number >= lo = "
                    "1 (the box [lo, hi] is empty)");
  // 9. NaN at a grid node, named with its coordinates and the controls
  CHECK_THROWS_WITH(read(with(R"~({ x = "v*cos(psi)", y = "sqrt(y)", psi = "omega" })~")),
                    "spec.toml: field 'model.dynamics.y': gives NaN at grid node 0 (x = -1, y = "
                    "-1, psi = -3.14159) with v = 0.5, omega = 0, expected finite dynamics on "
                    "every grid node");
  // 10. Inf at a grid node (x = 0 at node 880: index 5 of 11 on [-1, 1])
  CHECK_THROWS_WITH(read(with(R"~({ x = "v/x", y = "v*sin(psi)", psi = "omega" })~")),
                    Contains("field 'model.dynamics.x': gives Inf at grid node 880 (x = 0, y = -1, "
                             "psi = -3.14159) with v = 0.5, omega = 0"));
  // 11. no controls
  CHECK_THROWS_WITH(read(R"~(
name = "custom"
states = ["x", "y", "psi"]
dynamics = { x = "1", y = "1", psi = "1" })~"),
                    "spec.toml: field 'model.controls': found nothing, expected an array of "
                    "{name = \"...\", lo = ..., hi = ...} tables");
  // 12. a name used twice, a reserved name
  CHECK_THROWS_WITH(read(R"~(
name = "custom"
states = ["x", "y", "psi"]
controls = [ {name = "x", lo = 0, hi = 1} ]
dynamics = { x = "1", y = "1", psi = "1" })~"),
                    "spec.toml: field 'model.controls[0].name': found \"x\", expected a name used "
                    "once among states, controls, disturbances and parameters");
  CHECK_THROWS_WITH(read(with(good, "parameters = { sin = 1.0 }")),
                    "spec.toml: field 'model.parameters.sin': found \"sin\", expected a name that "
                    "is no function, if or pi");
  // 13. an unknown key of [model], a non-number parameter, a bad se2
  CHECK_THROWS_WITH(read(with(good, "vmax = 1.0")),
                    Contains("spec.toml: field 'model.vmax': unknown key; allowed here:"));
  CHECK_THROWS_WITH(read(with(good, "parameters = { L = \"long\" }")),
                    "spec.toml: field 'model.parameters.L': found \"long\", expected a number");
  CHECK_THROWS_WITH(read(with(good, "se2 = [\"x\", \"y\", \"v\"]")),
                    Contains("field 'model.se2': found [ 'x', 'y', 'v' ], expected three state "
                             "names of [\"x\", \"y\", \"psi\"]"));
  // 14. a wrong argument count and a dynamics entry that is no string
  CHECK_THROWS_WITH(read(with(R"~({ x = "atan2(x)", y = "1", psi = "omega" })~")),
                    Contains("field 'model.dynamics.x': syntax error at column 1: atan2(...) "
                             "takes 2 arguments, found 1"));
  CHECK_THROWS_WITH(read(with(R"~({ x = 1.0, y = "1", psi = "omega" })~")),
                    "spec.toml: field 'model.dynamics.x': found 1.0, expected a string, e.g. "
                    "\"v*cos(psi)\"");
  // 15. unbounded dynamics without a user bound
  CHECK_THROWS_WITH(read(R"~(
name = "custom"
states = ["x", "y", "psi"]
controls = [ {name = "v", lo = 0, hi = 1} ]
dynamics = { x = "v/(x - 0.05)", y = "1", psi = "1" })~"),
                    Contains("field 'model.speed_bound': found nothing (|f| has no finite bound"));
}

TEST_CASE("custom model: errors reach a spec's build plan with its file name", "[hjb][custom]") {
  const std::string spec = R"~(
[model]
name = "custom"
states = ["x", "y"]
controls = [ {name = "a", lo = -1, hi = 1} ]
dynamics = { x = "a", y = "a*" }
[grid]
axes = [ { name = "x", lo = -1.0, hi = 1.0, n = 5 }, { name = "y", lo = -1.0, hi = 1.0, n = 5 } ]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.25 }
)~";
  CHECK_THROWS_WITH(plan_build(spec, "s.toml"),
                    "s.toml: field 'model.dynamics.y': syntax error at column 3: expected a "
                    "number, a name or '(', found the end of the text\n  a*\n    ^");
  // A shape the solvers are not built for: named, with the list.
  std::string seven = "[model]\nname = \"custom\"\nstates = [\"a\", \"b\", \"c\", \"d\", \"e\", "
                      "\"f\", \"g\"]\ncontrols = [ {name = \"u\", lo = -1, hi = 1} ]\ndynamics = "
                      "{ a = \"u\", b = \"u\", c = \"u\", d = \"u\", e = \"u\", f = \"u\", g = "
                      "\"u\" }\n[grid]\naxes = [";
  for (char c = 'a'; c <= 'g'; ++c)
    seven += std::string(c == 'a' ? "" : ", ") + "{ name = \"" + c + "\", lo = 0.0, hi = 1.0, n = 2 }";
  seven += "]\n[problem]\nkind = \"minimum_time\"\ntarget = { center = [0.5], radius = 0.25 }\n";
  CHECK_THROWS_WITH(plan_build(seven, "s.toml"),
                    Contains("s.toml: field 'model': a custom model with 7 states, 1 controls and "
                             "0 disturbances: the solvers are built for (states, controls, "
                             "disturbances) in (2, 1, 0), (2, 2, 0)"));
}
