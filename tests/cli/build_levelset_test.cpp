// `hjtab build` with solver = "levelset": the shipped air3D spec, switched to first order/Euler by
// --set, reproduces ToolboxLS's reference numbers (min -4.648793, 24732 of 102000 nodes negative)
// with its defaults, every output time from one solve; time to reach per time; .mat with g.xs.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "hjtab/formats/hjt.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

TEST_CASE("build: the level-set air3D spec matches the reference", "[cli][build][levelset]") {
  test::TempDir dir;
  const auto out = (dir / "air3d.hjt").string();
  // Not quiet and not a TTY: plain progress lines and the summary line go to the output.
  const auto r = test::run_command(test::cli() + " build " + HJTAB_SOURCE_DIR +
                                   "/examples/air3d_levelset.toml -o " + out +
                                   " --set levelset.scheme=upwind1 --set levelset.integrator=euler");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("situation 1/1: 392 steps to t = 2.8 (9 times kept)"));
  CHECK_THAT(r.out, Catch::Contains("negative nodes"));
  CHECK_THAT(r.out, !Catch::Contains("iterations"));
  const TableSet set = formats::read_hjt(out);
  // One solve, the example's 9 output times (0, 0.35, ..., 2.8) as the situation parameter t.
  REQUIRE(set.size() == 9);
  REQUIRE(set.parameter_names() == std::vector<std::string>{"t"});
  CHECK(set.parameters(0)[0] == 0.0);
  CHECK(set.parameters(8)[0] == Approx(2.8));
  // t = 0 is the target: the capture cylinder's signed distance.
  std::vector<double> x(3);
  double worst = 0;
  for (std::size_t f = 0; f < set.grid().size(); ++f) {
    set.grid().node_coordinates(f, x);
    worst = std::max(worst, std::abs(set.table(0).values[f] - (std::hypot(x[0], x[1]) - 5.0)));
  }
  CHECK(worst <= 1e-12);  // the spec evaluates sqrt(x^2 + y^2), hypot rounds otherwise
  const auto& v = set.table(8).values;
  REQUIRE(v.size() == 102000);
  CHECK(*std::min_element(v.begin(), v.end()) == Approx(-4.648793).margin(1e-4));
  const auto negative = std::count_if(v.begin(), v.end(), [](double x) { return x < 0; });
  CHECK(std::abs(negative - 24732) <= 5);  // round-off at nodes next to zero, as in the solver test
  CHECK_THAT(set.table(8).metadata_json, Catch::Contains("\"solver\":\"levelset\""));
  CHECK_THAT(set.table(8).metadata_json, Catch::Contains("\"dissipation\":\"global\""));
}

TEST_CASE("build: level-set time to reach per output time, and a .mat with g.xs", "[cli][build][levelset]") {
  test::TempDir dir;
  const auto spec = (dir / "d.toml").string();
  std::ofstream(spec) << R"(solver = "levelset"
[grid]
axes = [
  { name = "x", lo = -3.0, hi = 3.0, n = 13 },
  { name = "y", lo = -3.0, hi = 3.0, n = 11 },
  { name = "th", lo = -3.141592653589793, hi = 3.141592653589793, n = 8, periodic = true },
]
[levelset]
model = "dubins"
scheme = "upwind1"
integrator = "euler"
final_time = 1.0
output_times = [0.5, 1.0]
time_to_reach = true
target = { shape = "cylinder", center = [0.0, 0.0, 0.0], radius = 1.0, ignore = ["th"] }
)";
  const auto out = (dir / "d.hjt").string();
  auto r = test::run_command(test::cli() + " build -q " + spec + " -o " + out);
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const TableSet set = formats::read_hjt(out);
  REQUIRE(set.size() == 2);
  const auto& far = set.table(1).values;  // the default unreached value, -1: never a real time
  CHECK(std::count(far.begin(), far.end(), -1.0) > 0);
  CHECK(*std::max_element(far.begin(), far.end()) <= 1.0);
  const auto mat = (dir / "d.mat").string();
  r = test::run_command(test::cli() + " convert " + out + " " + mat + " --mat-xs");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  // helperOC reads g.xs{k}: ndgrid's arrays; data(:,:,:,k) with tau.
  r = test::run_command(
      "/usr/bin/python3 -c \"import scipy.io as s, numpy as n; m = s.loadmat('" + mat +
      "'); g = m['g'][0, 0]; xs = g['xs'];"
      " a = [xs[k, 0] for k in range(3)];"
      " X, Y, T = n.meshgrid(g['vs'][0, 0].ravel(), g['vs'][1, 0].ravel(), g['vs'][2, 0].ravel(),"
      " indexing='ij');"
      " assert all(x.shape == (13, 11, 8) for x in a);"
      " assert n.array_equal(a[0], X) and n.array_equal(a[1], Y) and n.array_equal(a[2], T);"
      " assert m['data'].shape == (13, 11, 8, 2) and m['tau'].ravel().tolist() == [0.5, 1.0];"
      " print('xs ok')\"");
  INFO(r.out);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("xs ok"));
}

TEST_CASE("build: level-set output times combine with sweeps, and --resume keeps them", "[cli][build][levelset]") {
  test::TempDir dir;
  const auto spec = (dir / "s.toml").string();
  std::ofstream(spec) << R"(solver = "levelset"
[grid]
axes = [
  { name = "x", lo = -3.0, hi = 3.0, n = 13 },
  { name = "y", lo = -3.0, hi = 3.0, n = 11 },
  { name = "th", lo = -3.141592653589793, hi = 3.141592653589793, n = 8, periodic = true },
]
[levelset]
model = "dubins"
scheme = "upwind1"
integrator = "euler"
final_time = 1.0
output_times = [0.0, 0.5]
target = { shape = "cylinder", center = [0.0, 0.0, 0.0], radius = 1.0, ignore = ["th"] }
[[sweep]]
key = "levelset.model_params.v"
name = "v"
values = [0.5, 1.0]
)";
  const auto out = (dir / "s.hjt").string();
  auto r = test::run_command(test::cli() + " build -q " + spec + " -o " + out);
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const TableSet set = formats::read_hjt(out);
  REQUIRE(set.parameter_names() == std::vector<std::string>{"v", "t"});
  REQUIRE(set.size() == 6);  // the sweep slowest, the kept times 0, 0.5, 1 fastest
  CHECK(set.parameters(0) == std::vector<double>{0.5, 0.0});
  CHECK(set.parameters(2) == std::vector<double>{0.5, 1.0});
  CHECK(set.parameters(4) == std::vector<double>{1.0, 0.5});
  CHECK(set.table(0).values == set.table(3).values);  // t = 0: the target whatever the speed
  CHECK(set.table(2).values != set.table(5).values);  // each speed solved with its own v
  // A resumed build with every (situation, t) part present solves nothing, writes the same set.
  std::filesystem::create_directories(out + ".parts");
  for (std::size_t k = 0; k < set.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "situation-%05zu.hjt", k);
    Table t = set.table(k);
    formats::write_hjt(out + ".parts/" + name, t, {formats::ValueType::kFloat64, "test"});
  }
  // --decompose stores the final time only: several output times are refused by name.
  r = test::run_command(test::cli() + " build -q --decompose " + spec + " -o " +
                        (dir / "dec.hjt").string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("levelset.output_times': --decompose stores the final time only"));
  r = test::run_command(test::cli() + " build -q --resume " + spec + " -o " + out);
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("6 situations (6 resumed)"));
  const TableSet again = formats::read_hjt(out);
  for (std::size_t k = 0; k < set.size(); ++k) CHECK(again.table(k).values == set.table(k).values);
}

TEST_CASE("build: a level-set spec without a [levelset] table is refused by name", "[cli][build][levelset]") {
  test::TempDir dir;
  const auto spec = (dir / "s.toml").string();
  std::ofstream(spec) << "solver = \"levelset\"\n[grid]\naxes = [{ name = \"x\", lo = 0.0, hi = 1.0, n = 11 }]\n";
  const auto r = test::run_command(test::cli() + " build " + spec + " -o " + (dir / "o.hjt").string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("levelset"));
}
