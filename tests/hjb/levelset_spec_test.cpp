// [levelset] spec section: parsing into the same problem as the C++ API (same numbers), and
// errors that name the file and the field.
#include <catch2/catch.hpp>
#include <cmath>

#include "hjtab/error.hpp"
#include "hjtab/hjb/levelset/solver.hpp"
#include "hjtab/hjb/levelset/spec.hpp"

using namespace hjtab;
using namespace hjtab::hjb::levelset;

namespace {

const char* kDubins = R"(
[levelset]
model = "dubins"
scheme = "eno2"
integrator = "rk2"
dissipation = "local"
final_time = 0.8
output_times = [0.4, 0.8]
time_to_reach = true
threads = 1
[levelset.model_params]
v = 1.0
w_max = 1.0
mode = "min"
[[levelset.axes]]
name = "x"
lo = -3.0
hi = 3.0
n = 21
[[levelset.axes]]
name = "y"
lo = -3.0
hi = 3.0
n = 21
[[levelset.axes]]
name = "th"
lo = -3.141592653589793
hi = 3.141592653589793
n = 16
periodic = true
[levelset.target]
shape = "cylinder"
center = [0.0, 0.0, 0.0]
radius = 1.0
ignore = ["th"]
[[levelset.obstacles]]
shape = "box"
lo = [1.5, -0.5, -10.0]
hi = [2.0, 0.5, 10.0]
)";

}  // namespace

TEST_CASE("levelset spec solves the same problem as the API", "[hjb][levelset][spec]") {
  const LevelSetSpec spec = parse_levelset_spec_text(kDubins, "dubins.toml");
  REQUIRE(std::holds_alternative<Dubins>(spec.model));
  const LevelSetResult a = run_levelset_spec(spec);

  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -3, 3, 21, false, ""}, Axis{"y", -3, 3, 21, false, ""},
                    Axis{"th", -M_PI, M_PI, 16, true, ""}});
  std::vector<double> x(3);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 1.0);
    prob.obstacle.push_back(
        std::max({1.5 - x[0], x[0] - 2.0, -0.5 - x[1], x[1] - 0.5, -10.0 - x[2], x[2] - 10.0}));
  }
  LevelSetOptions opt;
  opt.scheme = Scheme::kEno2;
  opt.integrator = Integrator::kRk2;
  opt.dissipation = Dissipation::kLocal;
  opt.final_time = 0.8;
  opt.output_times = {0.4, 0.8};
  opt.time_to_reach = true;
  opt.threads = 1;
  const LevelSetResult b = solve_levelset(Dubins{}, prob, opt);
  REQUIRE(a.values.size() == 2);
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t i = 0; i < a.values[k].size(); ++i)
      REQUIRE(a.values[k][i] == Approx(b.values[k][i]).margin(1e-12));
  const TableSet set = a.to_table_set();
  CHECK(set.parameters(1) == std::vector<double>{0.8});
  CHECK(set.metadata_json.find("\"model\":\"dubins\"") != std::string::npos);
  // Inside the obstacle box the value is at least the obstacle's depth: max(V, -obstacle).
  const double in_obstacle[3] = {1.75, 0.0, 0.0};
  CHECK(set.table(1)(in_obstacle) >= 0.2);
}

TEST_CASE("levelset spec errors name the file and field", "[hjb][levelset][spec]") {
  auto fails = [](const std::string& text, const std::string& what) {
    try {
      parse_levelset_spec_text(text, "bad.toml");
    } catch (const Error& e) {
      CHECK(e.code() == ErrorCode::kInvalidSpec);
      CHECK_THAT(e.what(), Catch::Contains("bad.toml") && Catch::Contains(what));
      return;
    }
    FAIL("no error for " << what);
  };
  const std::string base = kDubins;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = base;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  fails(replace("scheme = \"eno2\"", "scheme = \"eno9\""), "levelset.scheme");
  fails(replace("model = \"dubins\"", "model = \"plane\""), "levelset.model");
  fails(replace("final_time = 0.8", "final_time = -1.0"), "levelset.final_time");
  fails(replace("output_times = [0.4, 0.8]", "output_times = [0.4, 0.9]"), "output_times[1]");
  fails(replace("radius = 1.0", "radius = 0.0"), "levelset.target.radius");
  fails(replace("ignore = [\"th\"]", "ignore = [\"psi\"]"), "levelset.target.ignore");
  fails(replace("w_max = 1.0", "w_max = 1.0\nspeed = 2"), "levelset.model_params.speed");
  fails(replace("periodic = true", "periodic = true\nboundary = \"extrapolate\""), "boundary");
  fails("[other]\nx = 1\n", "missing the [levelset] section");
}
