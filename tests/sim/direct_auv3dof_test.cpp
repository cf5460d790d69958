// A 6-D auv3dof table flown with no surrogate: the controller senses (x, y, psi, u, v, r) and
// its thrust and moment drive the auv3dof plant as they are. Fig. 5's obstacles (scaled as in
// examples/fig5_auv3dof.toml), goal and clearance per seed; a table or plant that cannot fly the
// other is refused before anything is solved or flown.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/sim/dynamic_table.hpp"
#include "hjtab/sim/simulate.hpp"
#include "hjtab/sim/table_check.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::sim;

namespace {

const hjtab::test::TempDir& tables() {
  static const hjtab::test::TempDir dir;
  return dir;
}

// The small variant of examples/fig5_auv3dof_direct.toml: still water, one situation on
// 11 x 11 x 12 x 4 x 3 x 5 nodes (about 20 s to solve alone, 40 s on the loaded 2-core machine).
std::string small_scenario(const std::string& plant = "auv3dof",
                           const std::string& plant_tau_u = "[-10.0, 10.0]") {
  return R"(
[simulation]
plant = ")" + plant + R"("
frame = "relative"
lookahead = 6.0
detour_clearance = 2.25
duration = 200.0
dt = 0.05
goal_radius = 1.0
vehicle_radius = 0.4
)" + (plant == "auv3dof" ? "[plant]\ntau_u = " + plant_tau_u + "\n" : std::string()) + R"(
[table]
title = "auv3dof, small: minimum time to the reference"
[table.model]
name = "auv3dof"
tau_u = [-1.0, 1.0]
[table.grid]
axes = [
  { name = "x", lo = -8.0, hi = 8.0, n = 11, unit = "m" },
  { name = "y", lo = -8.0, hi = 8.0, n = 11, unit = "m" },
  { name = "psi", lo = -3.141592653589793, hi = 3.141592653589793, n = 12, periodic = true, unit = "rad" },
  { name = "u", lo = 0.0, hi = 0.8, n = 4, unit = "m/s" },
  { name = "v", lo = -0.1, hi = 0.1, n = 3, unit = "m/s" },
  { name = "r", lo = -0.3, hi = 0.3, n = 5, unit = "rad/s" },
]
[table.problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 1.0 }
[table.solver_options]
scheme = "value_iteration"
controls = [3, 5]
dt = 0.2
tolerance = 5e-2

[controller]
horizon = 2.5
levels = [3, 9]
penalty_weight = 60.0
penalty_distance = 1.5

[automaton]
delta_max_deg = 60.0
safety_distance = 0.75
association_gap = 1.25
clear_distance = 6.25

[range_finder]
max_range = 5.0
rate_deg = 48.0
noise = 0.025

[disturbance]
position_noise = 0.0125
heading_noise = 0.002
seed = 1

[[obstacles]]
name = "O1"
center = [7.125, 10.0]
radius = 1.25
[[obstacles]]
name = "O2"
center = [11.5, 14.0]
radius = 1.25
[[obstacles]]
name = "O3"
center = [5.5, 17.5]
radius = 1.25

[[vehicles]]
name = "auv"
role = "single"
start = [7.5, 2.0, 1.5707963267948966]
goal = [7.5, 27.5]
)";
}

// Flies `sc` for `seed` and checks the mission: B reached, clearance >= d_s, forces in the box.
void fly_and_check(Scenario sc, std::uint64_t seed) {
  sc.seed = seed;
  SimOptions o;
  o.table_dir = tables().path();
  const Result r = simulate(sc, o);
  const auto& v = r.vehicles[0];
  std::printf("6-D direct, %s, seed %llu: reached %d at %.2f s, min clearance %.3f m (d_s %.2f), "
              "thrust rms %.3f N, moment rms %.3f N m, work %.1f J, step median %.1f us\n",
              sc.source.filename().c_str(), static_cast<unsigned long long>(seed), v.reached,
              v.reach_time, v.min_clearance, sc.safety_distance, v.thrust_rms, v.moment_rms,
              v.work, r.step_median_us);
  INFO("seed " << seed << ": " << r.transitions(0));
  CHECK(v.reached);
  CHECK(v.controller_errors == 0);
  CHECK(v.min_clearance >= sc.safety_distance);
  CHECK(v.plant_samples == 0);  // no inner loop: its error statistics stay empty
  CHECK(v.force_samples > 0);
  CHECK(v.thrust_rms <= 1.0 + 1e-12);  // the table's box |tau_u| <= 1 N, applied as it is
  CHECK(v.moment_rms <= 5.0 + 1e-12);
  CHECK(v.thrust_rms > 0);
  // The recorded controls are the forces, inside the table's box, and they change the surge.
  double top_tau_u = 0, top_nu_u = 0;
  for (const auto& s : r.samples) {
    top_tau_u = std::max(top_tau_u, std::abs(s.u));
    top_nu_u = std::max(top_nu_u, s.nu[0]);
  }
  CHECK(top_tau_u <= 1.0 + 1e-12);
  CHECK(top_nu_u > 0.3);
  CHECK(top_nu_u < std::sqrt(1.0 / 1.62) + 1e-6);  // never above the 1 N drag-limited speed
}

std::string refusal(const Scenario& sc, const std::filesystem::path& dir) {
  try {
    SimOptions o;
    o.table_dir = dir;
    simulate(sc, o);
  } catch (const hjtab::Error& e) {
    CHECK(e.code() == hjtab::ErrorCode::kInvalidSpec);
    return e.what();
  }
  return "flew";
}

}  // namespace

TEST_CASE("sim: 6-D auv3dof table flown directly through Fig. 5, seeds 1-3",
          "[sim][closed_loop][auv3dof]") {
  const Scenario sc = parse_scenario(small_scenario(), "fig5_direct_small.toml");
  for (std::uint64_t seed : {1, 2, 3}) fly_and_check(sc, seed);
}

TEST_CASE("sim: a 6-D table on a plant that cannot fly it is refused before solving",
          "[sim][table_check][auv3dof]") {
  const hjtab::test::TempDir d;
  CHECK(refusal(parse_scenario(small_scenario("kinematic"), "k.toml"), d.path()) ==
        "k.toml: [table.model] 'auv3dof' (6-D: thrust and moment) flies on simulation.plant = "
        "\"auv3dof\" only; the plant is 'kinematic', which has no body velocities and would "
        "read the thrust as a speed");
  CHECK(refusal(parse_scenario(small_scenario("auv3dof", "[0.0, 10.0]"), "p.toml"), d.path()) ==
        "p.toml: [table.model] tau_u = [-1, 1] is not inside the plant's [plant] tau_u = [0, 10] "
        "(the controller's forces reach the plant as they are)");
  CHECK(std::filesystem::is_empty(d.path()));  // nothing was solved
}

TEST_CASE("sim: hjtab simulate exits 3 on a 6-D table with the kinematic plant",
          "[sim][cli][auv3dof]") {
  const hjtab::test::TempDir d;
  std::ofstream(d / "k.toml") << small_scenario("kinematic");
  const std::string cmd = std::string(HJTAB_CLI_PATH) + " simulate '" + (d / "k.toml").string() +
                          "' -o '" + (d / "out").string() + "' --no-plot > '" +
                          (d / "err.txt").string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(rc));
  CHECK(WEXITSTATUS(rc) == 3);
  std::ifstream in(d / "err.txt");
  const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(err.find("flies on simulation.plant = \"auv3dof\" only") != std::string::npos);
}

TEST_CASE("sim: a kinematic table is refused by a 6-D scenario", "[sim][table_check][auv3dof]") {
  // The reverse mismatch: a unicycle table (x, y, psi; speed and turn rate) given to the 6-D
  // scenario would have its speed applied as a thrust.
  const std::string kinematic = R"(
[table.model]
name = "unicycle"
[table.grid]
axes = [
  { name = "x", lo = -4.0, hi = 4.0, n = 9, unit = "m" },
  { name = "y", lo = -4.0, hi = 4.0, n = 9, unit = "m" },
  { name = "psi", lo = -3.141592653589793, hi = 3.141592653589793, n = 8, periodic = true, unit = "rad" },
]
[table.problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.5 }
[table.solver_options]
scheme = "value_iteration"
controls = [3, 5]
tolerance = 1e-3
[controller]
horizon = 2.5
levels = [3, 9]
[[vehicles]]
start = [0, 0, 0]
goal = [1, 1]
)";
  SimOptions o;
  o.table = prepare_table(parse_scenario(kinematic, "u.toml"), tables().path(), true, nullptr);
  CHECK_THROWS_WITH(simulate(parse_scenario(small_scenario(), "six.toml"), o),
                    o.table.string() +
                        ": does not fit the scenario six.toml: its model is 'unicycle', the "
                        "scenario's [table.model] is 'auv3dof' (the plant flies that model's "
                        "controls)");
}

TEST_CASE("sim: examples/fig5_auv3dof_direct.toml, seeds 1-8", "[sim][closed_loop][auv3dof][slow]") {
  // The shipped 6-D table (4 currents, 13 x 13 x 12 x 4 x 3 x 5): several minutes to solve.
  const Scenario sc =
      load_scenario(std::string(HJTAB_SOURCE_DIR) + "/examples/fig5_auv3dof_direct.toml");
  for (std::uint64_t seed = 1; seed <= 8; ++seed) fly_and_check(sc, seed);
}

TEST_CASE("sim: the shipped 6-D example and its scenario read as documented",
          "[sim][scenario][auv3dof]") {
  // examples/auv3dof_currents.toml: 4 currents on 13 x 13 x 12 x 4 x 3 x 5 nodes; the scenario
  // flies the same model, grid and sweeps (docs/simulation.md, "The 6-D table flown directly").
  const std::string dir = std::string(HJTAB_SOURCE_DIR) + "/examples/";
  std::ifstream in(dir + "auv3dof_currents.toml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const hjtab::hjb::BuildPlan plan = hjtab::hjb::plan_build(text, "auv3dof_currents.toml");
  CHECK(plan.situations.size() == 4);
  CHECK(plan.grid.size() == 121680);
  const Scenario sc = load_scenario(dir + "fig5_auv3dof_direct.toml");
  const hjtab::hjb::BuildPlan flown = hjtab::hjb::plan_build(sc.table_toml, "scenario [table]");
  CHECK(flown.grid == plan.grid);
  CHECK(flown.situations.size() == 4);
  CHECK(sc.plant == "auv3dof");
  CHECK(std::get<hjtab::hjb::Auv3dof>(sc.model).tau_u == std::array<double, 2>{-1.0, 1.0});
  CHECK(sc.controller_current == "measured");
  const auto family = cloud_family(sc);
  REQUIRE(family.size() == 3);
  CHECK(family[0].state_index == 3);
  CHECK(family[0].n == 13);  // 4 family nodes per grid spacing of u (4 nodes)
  CHECK(family[1].n == 9);
  CHECK(family[2].n == 17);
  check_plant(sc);  // flies
}
