// Spec refusals before any solve (issue 23: F4, F6, F9, F11): non-finite numbers, degenerate
// spacing, sweep products past the format's limit, repeated or ineffective sweeps, and builds
// whose estimated memory exceeds the limit. Each names the file, the field and the value.
#include <catch2/catch.hpp>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/hjb/levelset/spec.hpp"
#include "hjtab/hjb/spec.hpp"

using namespace hjtab;
using namespace hjtab::hjb;
using Catch::Matchers::Contains;

namespace {

std::string spec(const std::string& grid, const std::string& extra = "",
                 const std::string& target = "[0.0, 0.0]") {
  return R"(
[model]
name = "integrator2d"
[grid]
axes = [ )" +
         grid + R"( ]
[problem]
kind = "minimum_time"
target = { center = )" +
         target + R"(, radius = 0.25 }
[solver_options]
controls = [2, 8]
)" + extra;
}

const std::string kAxes =
    R"({ name = "x", lo = -1.0, hi = 1.0, n = 11 }, { name = "y", lo = -1.0, hi = 1.0, n = 11 })";

std::string sweep(const std::string& key, const std::string& values) {
  return "[[sweep]]\nkey = \"" + key + "\"\nvalues = " + values + "\n";
}

}  // namespace

TEST_CASE("non-finite numbers in array fields are refused with the field", "[hjb][spec_refusal]") {
  CHECK_THROWS_WITH(plan_build(spec(kAxes, "", "[nan, 0.0]"), "s.toml"),
                    "s.toml: field 'problem.target.center[0]': found nan, expected a finite "
                    "number");
  CHECK_THROWS_WITH(plan_build(spec(kAxes, "", "[0.0, -inf]"), "s.toml"),
                    "s.toml: field 'problem.target.center[1]': found -inf, expected a finite "
                    "number");
  CHECK_THROWS_WITH(plan_build(spec(kAxes, sweep("model.vmax", "[1.0, nan]")), "s.toml"),
                    "s.toml: field 'sweep[0].values[1]': found nan, expected a finite number");
  // Scalars were already checked; an override reaches the same check.
  CHECK_THROWS_WITH(plan_build(spec(kAxes), "s.toml", {"model.vmax=inf"}),
                    Contains("field 'model.vmax': found inf, expected a finite number"));
}

TEST_CASE("level-set spec numbers must be finite", "[hjb][spec_refusal]") {
  const std::string head = R"(
[levelset]
model = "dubins"
final_time = 0.5
[[levelset.axes]]
name = "x"
lo = -3.0
hi = 3.0
n = 11
[[levelset.axes]]
name = "y"
lo = -3.0
hi = 3.0
n = 11
[[levelset.axes]]
name = "th"
lo = -3.141592653589793
hi = 3.141592653589793
n = 8
periodic = true
)";
  CHECK_THROWS_WITH(hjb::levelset::parse_levelset_spec_text(
                        head + "[levelset.target]\nshape = \"cylinder\"\ncenter = [0.0, nan, "
                               "0.0]\nradius = 1.0\nignore = [\"th\"]\n",
                        "l.toml"),
                    "l.toml: field 'levelset.target.center[1]': found nan, expected a finite number");
  CHECK_THROWS_WITH(hjb::levelset::parse_levelset_spec_text(
                        head + "[levelset.target]\nshape = \"cylinder\"\ncenter = [0.0, 0.0, "
                               "0.0]\nradius = inf\nignore = [\"th\"]\n",
                        "l.toml"),
                    "l.toml: field 'levelset.target.radius': found inf, expected a finite number > 0.000000");
}

TEST_CASE("grid spacing that is zero, denormal or infinite is refused", "[hjb][spec_refusal]") {
  const std::string y = R"(, { name = "y", lo = -1.0, hi = 1.0, n = 11 })";
  CHECK_THROWS_WITH(
      plan_build(spec(R"({ name = "x", lo = -1e308, hi = 1e308, n = 11 })" + y), "s.toml"),
      Contains("s.toml: field 'grid.axes[0]': axis 'x': spacing (hi - lo) / (n - 1) = (1e+308 "
               "- -1e+308) / 10 = inf is infinite"));
  CHECK_THROWS_WITH(
      plan_build(spec(R"({ name = "x", lo = 0.0, hi = 1e-310, n = 11 })" + y), "s.toml"),
      Contains("s.toml: field 'grid.axes[0]': axis 'x': spacing") && Contains("is denormal"));
  CHECK_THROWS_WITH(
      plan_build(spec(R"({ name = "x", lo = 1.0, hi = 1.0000000000000002, n = 11 })" + y),
                 "s.toml"),
      Contains("s.toml: field 'grid.axes[0]': axis 'x': spacing") &&
          Contains("below the resolution of doubles"));
  CHECK_THROWS_WITH(
      plan_build(spec(R"({ name = "x", lo = 0.0, hi = 5e-324, n = 2 })" + y), "s.toml"),
      Contains("field 'grid.axes[0]'") && Contains("is denormal"));
  CHECK_THROWS_WITH(
      plan_build(spec(R"({ name = "x", lo = 0.0, hi = 5e-324, n = 3 })" + y), "s.toml"),
      Contains("field 'grid.axes[0]'") && Contains("= 0 is zero"));
}

TEST_CASE("sweep products beyond the situation limit are refused without wrapping",
          "[hjb][spec_refusal]") {
  // 20 x 5581 x 8681 x 49477 x 384773 = 2^64 + 4: the product used to wrap to 4 situations.
  auto values = [](std::size_t n) {
    std::string s = "[";
    for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + std::to_string(i + 1) + ".0";
    return s + "]";
  };
  const std::string sweeps =
      sweep("model.vmax", values(20)) + sweep("problem.target.radius", values(5581)) +
      sweep("problem.exit_cost", values(8681)) + sweep("problem.time_cap", values(49477)) +
      sweep("solver_options.tolerance", values(384773));
  CHECK_THROWS_WITH(plan_build(spec(kAxes, sweeps), "s.toml"),
                    "s.toml: field 'sweep[2].values': found 8681 values after 111620 situations "
                    "of the sweeps before it, expected at most 16777216 situations in all (the "
                    "most a .hjt set holds)");
}

TEST_CASE("the same sweep key twice is refused, naming the key", "[hjb][spec_refusal]") {
  CHECK_THROWS_WITH(
      plan_build(spec(kAxes, sweep("model.vmax", "[1.0, 2.0]") + sweep("model.vmax", "[3.0]")),
                 "s.toml"),
      "s.toml: field 'sweep[1].key': found \"model.vmax\", expected a key no other sweep has "
      "(sweep[0] sweeps it already: the situations would repeat)");
}

TEST_CASE("a sweep over the grid is refused with the reason", "[hjb][spec_refusal]") {
  CHECK_THROWS_WITH(plan_build(spec(kAxes, sweep("grid.axes[0].n", "[11, 2.5]")), "s.toml"),
                    Contains("s.toml: field 'sweep[0].key': found \"grid.axes[0].n\", expected "
                             "a key outside [grid]: all situations of a set share one grid"));
}

TEST_CASE("integer sweep values stay integers; non-integers for integer fields are refused",
          "[hjb][spec_refusal]") {
  const std::string opts = "max_iterations = 50\n";
  const BuildPlan ok =
      plan_build(spec(kAxes, opts + sweep("solver_options.max_iterations", "[11, 12]")), "s.toml");
  REQUIRE(ok.situations.size() == 2);
  CHECK(ok.situations[1].toml.find("max_iterations = 12") != std::string::npos);
  CHECK(ok.situations[1].parameters[0] == 12.0);
  CHECK_THROWS_WITH(
      plan_build(spec(kAxes, opts + sweep("solver_options.max_iterations", "[11, 2.5]")), "s.toml"),
      "s.toml: field 'solver_options.max_iterations': found 2.5, expected an integer >= 1");
}

TEST_CASE("a build whose memory estimate exceeds the limit is refused before validation",
          "[hjb][spec_refusal]") {
  // 1e6 x 1e6 = 1e12 nodes: about 91 TiB for the solve and its table.
  const std::string big = R"({ name = "x", lo = -1.0, hi = 1.0, n = 1000000 }, )"
                          R"({ name = "y", lo = -1.0, hi = 1.0, n = 1000000 })";
  CHECK_THROWS_WITH(plan_build(spec(big), "s.toml", {}, 16.0 * (1ull << 30)),
                    Contains("s.toml: situation 1 of 1: the solve needs about ") &&
                        Contains(" TiB (grid 1e+12 nodes x ") &&
                        Contains("more than --max-memory 16.0 GiB"));
  // 1e9 x 1e9 control samples on a small grid: the controls alone exceed any machine.
  CHECK_THROWS_WITH(
      plan_build(spec(kAxes), "s.toml", {"solver_options.controls=[1000000000, 1000000000]"},
                 16.0 * (1ull << 30)),
      Contains("1e+18 controls x ") && Contains("more than --max-memory 16.0 GiB"));
  // Within the limit the plan is made as before.
  CHECK(plan_build(spec(kAxes), "s.toml", {}, 16.0 * (1ull << 30)).situations.size() == 1);
  CHECK(format_bytes(8.0 * (1ull << 40)) == "8.0 TiB");
  CHECK(format_bytes(512) == "512 B");
}
