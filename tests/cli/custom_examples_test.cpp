// The shipped custom-model examples, built with `hjtab build` as a user would: air3D written as a
// custom model gives the built-in's tube, the Dubins car's guaranteed time against a wind, and the
// 4-D car by both solvers (reduced grids where the example's would take long).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "hjtab/formats/hjt.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;

namespace {

std::string example(const std::string& name) {
  return std::string(HJTAB_SOURCE_DIR) + "/examples/" + name;
}

TableSet build(const TempDir& dir, const std::string& spec, const std::string& args,
               const std::string& out) {
  const auto r = run_command("HJTAB_MODEL_CACHE=" + (dir / "cache").string() + " " + cli() +
                             " build -q " + spec + " " + args + " -o " + (dir / out).string());
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  return formats::read_hjt(dir / out);
}

double value_at(const TableSet& s, std::size_t situation, const std::vector<double>& x) {
  return s.table(situation)(x);
}

}  // namespace

TEST_CASE("examples: air3D written as a custom model gives the built-in's tube",
          "[cli][custom][examples]") {
  TempDir dir;
  const TableSet c = build(dir, example("air3d_custom.toml"), "", "c.hjt");
  const TableSet b = build(dir, example("air3d_levelset.toml"), "", "b.hjt");
  REQUIRE(c.size() == b.size());
  REQUIRE(c.size() == 9);  // the output times
  double diff = 0.0;
  for (std::size_t s = 0; s < c.size(); ++s)
    for (std::size_t i = 0; i < c.grid().size(); ++i)
      diff = std::max(diff, std::abs(c.table(s).values[i] - b.table(s).values[i]));
  const auto& last = c.table(c.size() - 1).values;
  const double vmin = *std::min_element(last.begin(), last.end());
  const auto negative = std::count_if(last.begin(), last.end(), [](double v) { return v < 0; });
  WARN("air3d custom vs built-in, 9 slices: max |dV| " << diff << "; at t = 2.8 min " << vmin
                                                       << ", " << negative << " negative nodes");
  // WENO5's nonlinear weights amplify one-ulp differences of H (the generated C groups
  // -va + vb cos(psi) + a y as written; levelset_custom_test.cpp: regrouping one product of the
  // built-in moves it by 1.4e-10): measured 1.4e-8 here, values of magnitude up to ~15.
  CHECK(diff <= 1e-7);
  CHECK(vmin == Approx(-4.817860).margin(1e-4));
  CHECK(std::abs(static_cast<double>(negative) - 26460.0) <= 5.0);
  CHECK(nlohmann::json::parse(c.table(0).metadata_json)["model"] == "custom");
}

TEST_CASE("examples: the Dubins car against a wind takes longer, and the calm game is the car's",
          "[cli][custom][examples]") {
  TempDir dir;
  const std::string grid =
      " --set solver_options.dt=0.05 --set grid.axes[0].n=25 --set grid.axes[1].n=25"
      " --set grid.axes[2].n=16";
  const TableSet windy = build(dir, example("dubins_wind.toml"), grid, "w.hjt");
  const TableSet calm = build(dir, example("dubins_wind.toml"),
                              grid + " --set model.disturbances[0].lo=0.0 --set "
                                     "model.disturbances[0].hi=0.0 --set "
                                     "model.disturbances[1].lo=0.0 --set "
                                     "model.disturbances[1].hi=0.0",
                              "c.hjt");
  const TableSet car = build(dir, example("dubins_custom.toml"),
                             " --set solver_options.dt=0.05 --set grid.axes[0].lo=-3.0 --set "
                             "grid.axes[0].hi=3.0 --set grid.axes[1].lo=-3.0 --set "
                             "grid.axes[1].hi=3.0 --set problem.target.radius=0.5 --set "
                             "solver_options.tolerance=1e-3" +
                                 grid.substr(std::string(" --set solver_options.dt=0.05").size()),
                             "d.hjt");
  REQUIRE(windy.grid().size() == calm.grid().size());
  REQUIRE(car.grid().size() == calm.grid().size());
  double below = 0, above = 0, calm_vs_car = 0;
  const double cap = nlohmann::json::parse(windy.table(0).metadata_json)["time_cap"];
  for (std::size_t i = 0; i < windy.grid().size(); ++i) {
    const double w = windy.table(0).values[i], c = calm.table(0).values[i];
    below = std::max(below, c - w);
    if (w < cap) above = std::max(above, w - c);
    calm_vs_car = std::max(calm_vs_car, std::abs(c - car.table(0).values[i]));
  }
  WARN("dubins in a 0.3 m/s wind box: up to " << above << " s longer than calm; calm game vs the "
                                              << "car without disturbance: " << calm_vs_car);
  CHECK(below <= 1e-3);  // the game's value is never below the calm one (both to 1e-3 s)
  CHECK(above > 0.3);
  CHECK(calm_vs_car <= 2e-3);  // each within its 1e-3 s stop rule of the same fixed point
  const auto meta = nlohmann::json::parse(windy.table(0).metadata_json);
  CHECK(meta["disturbances"] == 9);
}

TEST_CASE("examples: the 4-D car, minimum time by SL and its tube by level set",
          "[cli][custom][examples]") {
  TempDir dir;
  const std::string grid =
      " --set grid.axes[0].n=21 --set grid.axes[1].n=21 --set grid.axes[2].n=16"
      " --set grid.axes[3].n=5";
  const TableSet t = build(dir, example("car4d.toml"), grid, "t.hjt");
  // 1.5 m straight ahead of the disk at full speed, heading for it: about 1.5 s.
  const double ahead = value_at(t, 0, {2.0, 0.0, M_PI, 1.0});
  const double away = value_at(t, 0, {2.0, 0.0, 0.0, 0.0});
  WARN("car4d T(2, 0, facing the disk, 1 m/s) = " << ahead << " s; facing away at rest " << away);
  CHECK(value_at(t, 0, {0.0, 0.0, 1.0, 0.5}) == 0.0);
  CHECK(ahead == Approx(1.5).margin(0.35));
  CHECK(away > ahead + 1.0);
  const TableSet brt = build(dir, example("car4d_levelset.toml"), grid, "b.hjt");
  REQUIRE(brt.size() == 3);  // t = 0, 1, 2
  CHECK(value_at(brt, 2, {1.5, 0.0, M_PI, 1.0}) < 0.0);   // 1 m at 1 m/s: reached within 2 s
  CHECK(value_at(brt, 1, {2.8, 0.0, M_PI, 0.0}) > 0.0);   // from rest: not within 1 s
  CHECK(value_at(brt, 0, {0.2, 0.0, 0.0, 0.0}) < 0.0);    // the target itself at t = 0
  CHECK(nlohmann::json::parse(brt.table(0).metadata_json)["model"] == "custom");
}
