// `hjtab build` end to end: closed-form values, --set, thread independence, --resume after a
// kill reproduces an uninterrupted build, and bad specs fail with the documented messages.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hjtab/formats/hjt.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;

namespace {

// Minimum time to a disk for x' = u, |u| <= vmax: T = max(|x| - r, 0) / vmax.
const char* kSpec = R"(
title = "disk"
[model]
name = "integrator2d"
vmax = 1.0
[grid]
axes = [ { name = "x", lo = -1.0, hi = 1.0, n = 31 }, { name = "y", lo = -1.0, hi = 1.0, n = 31 } ]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.25 }
[solver_options]
controls = [2, 48]
tolerance = 1e-10
[[sweep]]
key = "model.vmax"
name = "speed"
values = [0.5, 1.0, 2.0]
)";

std::string write_spec(const TempDir& dir, const std::string& text, const std::string& name = "s.toml") {
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

double max_difference(const TableSet& a, const TableSet& b) {
  REQUIRE(a.size() == b.size());
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (std::size_t i = 0; i < a.table(k).values.size(); ++i)
      d = std::max(d, std::abs(a.table(k).values[i] - b.table(k).values[i]));
  return d;
}

}  // namespace

TEST_CASE("build: one table per swept speed, against the closed form", "[cli][build]") {
  TempDir dir;
  const auto spec = write_spec(dir, kSpec);
  const auto out = (dir / "a.hjt").string();
  auto r = run_command(cli() + " build " + spec + " -o " + out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("3 situations"));
  const TableSet set = formats::read_hjt(out);
  REQUIRE(set.size() == 3);
  CHECK(set.parameter_names() == std::vector<std::string>{"speed"});
  const double dx = 2.0 / 30;
  for (std::size_t k = 0; k < 3; ++k) {
    const double vmax = set.parameters(k)[0];
    double err = 0.0;
    std::array<double, 2> x;
    for (std::size_t i = 0; i < set.grid().size(); ++i) {
      set.grid().node_coordinates(i, x);
      const double exact = std::max(std::hypot(x[0], x[1]) - 0.25, 0.0) / vmax;
      err = std::max(err, std::abs(set.table(k).values[i] - exact));
    }
    INFO("speed " << vmax << " error " << err);
    CHECK(err < 1.2 * dx / vmax);  // O(dx) error of Euler feet with h = dx / vmax
    const auto meta = nlohmann::json::parse(set.table(k).metadata_json);
    CHECK(meta["store"] == "time");
    CHECK(meta["termination"] != "max_iterations");
    CHECK(meta["iterations"].get<int>() > 0);
    CHECK(meta["residuals"].size() == meta["iterations"].get<std::size_t>());
    // Out-of-domain slope of a time table: 1 / K, K = vmax for the integrator.
    CHECK(meta["outside_slope"].get<double>() == Approx(1.0 / vmax));
    CHECK(meta["parameters"]["speed"] == vmax);
  }
  // The set's slope is its steepest situation's: 1 / 0.5 for the slowest vehicle, and a query
  // 0.5 m beyond the box adds slope x distance to the value at the nearest boundary point.
  CHECK(set.outside_slope == Approx(2.0));
  std::ofstream(dir / "p.csv") << "1.5,0\n";
  r = run_command(cli() + " query " + out + " --points " + (dir / "p.csv").string() +
                  " --situation 0", false);
  REQUIRE(r.exit_code == 0);
  const std::array<double, 2> edge{1.0, 0.0};
  CHECK(std::stod(r.out) == Approx(set.table(0)(edge) + 2.0 * 0.5).epsilon(1e-9));
  const auto meta = nlohmann::json::parse(set.metadata_json);
  CHECK(meta["model"]["name"] == "integrator2d");
  CHECK(meta["sweep"][0]["key"] == "model.vmax");
}

TEST_CASE("build: --set overrides, 1 and 2 threads give the same table", "[cli][build]") {
  TempDir dir;
  const auto spec = write_spec(dir, kSpec);
  const auto a = (dir / "a.hjt").string(), b = (dir / "b.hjt").string();
  const std::string set = " --set 'sweep[0].values=[1.0]' --set problem.target.radius=0.5";
  REQUIRE(run_command(cli() + " build -q " + spec + " -o " + a + " --threads 1" + set).exit_code == 0);
  REQUIRE(run_command(cli() + " build -q " + spec + " -o " + b + " --threads 2" + set).exit_code == 0);
  const TableSet ta = formats::read_hjt(a), tb = formats::read_hjt(b);
  REQUIRE(ta.size() == 1);
  CHECK(max_difference(ta, tb) <= 1e-12);
  const std::array<double, 2> corner{1.0, 1.0};
  CHECK(ta.table(0)(corner) == Approx(std::sqrt(2.0) - 0.5).margin(0.07));
}

TEST_CASE("build: --resume after a kill gives the same table as an uninterrupted build",
          "[cli][build]") {
  TempDir dir;
  std::string text = kSpec;
  text.replace(text.find("n = 31 }, {"), 6, "n = 41");
  text.replace(text.find("n = 31 }"), 6, "n = 41");
  text.replace(text.find("values = [0.5, 1.0, 2.0]"), 24, "values = [0.5, 1.0, 1.5, 2.0]");
  const auto spec = write_spec(dir, text);
  const auto full = (dir / "full.hjt").string(), cut = (dir / "cut.hjt").string();
  REQUIRE(run_command(cli() + " build -q " + spec + " -o " + full).exit_code == 0);
  // Kill -9 as soon as the first situation is on disk.
  const std::string part = cut + ".parts/situation-00000.hjt";
  const auto k = run_command("(" + cli() + " build -q " + spec + " -o " + cut +
                             " & p=$!; for i in $(seq 2000); do [ -e " + part +
                             " ] && break; sleep 0.01; done; kill -9 $p; wait $p; echo rc=$?)");
  CHECK_THAT(k.out, Catch::Contains("rc=137"));
  REQUIRE(!std::filesystem::exists(cut));
  const auto r = run_command(cli() + " build " + spec + " -o " + cut + " --resume");
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, !Catch::Contains("(0 resumed)"));
  CHECK(!std::filesystem::exists(cut + ".parts"));
  CHECK(max_difference(formats::read_hjt(full), formats::read_hjt(cut)) == 0.0);
}

TEST_CASE("build: bad specs name the field, the value and what is allowed", "[cli][build]") {
  TempDir dir;
  const auto out = (dir / "x.hjt").string();
  auto fails_with = [&](const std::string& text, const std::string& extra, const std::string& msg) {
    const auto spec = write_spec(dir, text);
    const auto r = run_command(cli() + " build " + spec + " -o " + out + extra);
    INFO(r.out);
    CHECK(r.exit_code == 3);
    CHECK_THAT(r.out, Catch::Contains(msg));
    CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 1);
  };
  const std::string s = kSpec;
  fails_with(s, " --set problem.kind=min_time",
             "field 'problem.kind': found \"min_time\", expected one of \"minimum_time\"");
  fails_with(s, " --set model.name=car", "field 'model.name': found \"car\", expected one of");
  fails_with(s, " --set model.vmaxx=2", "field 'model.vmaxx': unknown key");
  fails_with(s, " --set 'sweep[0].values=[-1.0]'", "field 'model.vmax': found -1");
  fails_with(s, " --set solver_options.controls=[2]",
             "field 'solver_options.controls': found [ 2 ], expected an array of 2 sample counts");
  fails_with(s, " --set solver=fast", "field 'solver': found \"fast\", expected one of \"semi_lagrangian\"");
  fails_with(s, " --set model.name=unicycle", "field 'grid.axes': found 2 axes, expected 3");
  fails_with(s, " --set 'grid.axes[0].n=1'", "field 'grid.axes[0].n': found 1, expected an integer >= 2");
  fails_with(s, " --set nokey", "--set 'nokey': expected key.path=value");
  fails_with("[model\nname = 1", "", "s.toml:");
}
