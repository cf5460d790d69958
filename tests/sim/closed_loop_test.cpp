// The shipped scenarios flown end to end on their solved tables (Figs. 5 and 6 of the seed): goal,
// clearance to the true obstacles, the automaton's exact transitions, the formation error.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "hjtab/hjt_automaton.h"
#include "hjtab/sim/simulate.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::sim;

namespace {

// Tables are solved once per process: both Fig. 5 cases share one spec.
const hjtab::test::TempDir& tables() {
  static const hjtab::test::TempDir dir;
  return dir;
}

Result fly(const std::string& name, Scenario* out = nullptr, std::uint64_t seed = 0) {
  Scenario sc = load_scenario(std::string(HJTAB_SOURCE_DIR) + "/examples/" + name);
  if (seed) sc.seed = seed;  // another draw of the sensing and plant noise
  SimOptions o;
  o.table_dir = tables().path();
  Result r = simulate(sc, o);
  if (out) *out = sc;
  return r;
}

// Does segment p0-p1 cross segment a-b?
bool crosses(const double* p0, const double* p1, const TrueObstacle& a, const TrueObstacle& b) {
  auto side = [](double ax, double ay, double bx, double by, double cx, double cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  };
  const double d1 = side(a.x, a.y, b.x, b.y, p0[0], p0[1]),
               d2 = side(a.x, a.y, b.x, b.y, p1[0], p1[1]);
  const double d3 = side(p0[0], p0[1], p1[0], p1[1], a.x, a.y),
               d4 = side(p0[0], p0[1], p1[0], p1[1], b.x, b.y);
  return d1 * d2 < 0 && d3 * d4 < 0;
}

// How many times vehicle 0's path goes between true obstacles i and j.
int passages(const Result& r, const Scenario& sc, int i, int j) {
  int n = 0;
  for (std::size_t k = 1; k < r.samples.size(); ++k)
    n += crosses(r.samples[k - 1].pose.data(), r.samples[k].pose.data(), sc.obstacles[i],
                 sc.obstacles[j]);
  return n;
}

}  // namespace

TEST_CASE("sim: Fig. 5, both passages safe and taken, B reached", "[sim][closed_loop]") {
  Scenario sc;
  const Result r = fly("fig5_obstacles.toml", &sc);
  const auto& v = r.vehicles[0];
  INFO(r.transitions(0) << "\nreach " << v.reach_time << " s, min clearance " << v.min_clearance);
  CHECK(v.reached);
  CHECK(v.controller_errors == 0);
  CHECK(v.min_clearance >= sc.safety_distance);
  CHECK(r.transitions(0) ==
        "tracking -new_obstacle-> obstacle_detected -sweep_started-> characterising -sweep_done-> "
        "avoiding "
        "-new_obstacle-> second_obstacle_detected -sweep_started-> characterising_second "
        "-sweep_done-> "
        "deciding_passage -passage_safe-> passing -new_obstacle-> second_obstacle_detected "
        "-sweep_started-> "
        "characterising_second -sweep_done-> deciding_passage -passage_safe-> passing -clear-> "
        "tracking");
  // The passages decided are O1-O2 then O2-O3 (obstacle indices in detection order).
  int decided = 0;
  for (const auto& e : r.events)
    if (e.cause == HJT_CAUSE_PASSAGE_SAFE) {
      CHECK(e.gap > 0);
      CHECK(e.other == e.obstacle + 1);
      ++decided;
    }
  CHECK(decided == 2);
  CHECK(passages(r, sc, 0, 1) == 1);  // the path goes between O1 and O2 ...
  CHECK(passages(r, sc, 1, 2) == 1);  // ... and between O2 and O3
  CHECK(r.step_median_us > 0);
}

TEST_CASE("sim: Fig. 5 variant, the O2-O3 passage is unsafe and the vehicle goes around",
          "[sim][closed_loop]") {
  Scenario sc;
  const Result r = fly("fig5_unsafe.toml", &sc);
  const auto& v = r.vehicles[0];
  INFO(r.transitions(0) << "\nreach " << v.reach_time << " s, min clearance " << v.min_clearance);
  CHECK(v.reached);
  CHECK(v.min_clearance >= sc.safety_distance);
  int unsafe = 0;
  for (const auto& e : r.events)
    if (e.cause == HJT_CAUSE_PASSAGE_UNSAFE) {
      CHECK(e.gap < 0);
      ++unsafe;
    }
  CHECK(unsafe == 1);
  CHECK(r.transitions(0).find("-passage_unsafe-> going_around") != std::string::npos);
  CHECK(passages(r, sc, 1, 2) == 0);  // never between O2 and O3
}

// Noise seeds 1-12: before the formation frame was rate limited and blocked slots projected,
// seeds 4, 6 and 7 broke the 3 m bound (3.08-3.13 m, docs/simulation.md).
TEST_CASE("sim: Fig. 6, the triangle formation avoids the obstacle and reaches the end",
          "[sim][closed_loop]") {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Scenario sc;
    const Result r = fly("fig6_formation.toml", &sc, seed);
    INFO("seed " << seed << ": " << r.transitions(0) << "\nmin vehicle distance "
                 << r.min_vehicle_distance);
    for (const auto& v : r.vehicles) {
      INFO(v.name << ": reached " << v.reached << " at " << v.reach_time << " s, clearance "
                  << v.min_clearance << ", formation error max " << v.max_formation_error << " rms "
                  << v.rms_formation_error);
      CHECK(v.reached);
      CHECK(v.min_clearance >= sc.safety_distance);
      CHECK(v.controller_errors == 0);
      if (v.role == "follower") CHECK(v.max_formation_error <= sc.formation_bound);
    }
    CHECK(!r.any_collision(sc.vehicle_radius));
    CHECK(r.transitions(0).find("-sweep_done-> avoiding") != std::string::npos);
  }
}

// The decisions must not hang on one noise draw: the third obstacle pairs with its neighbour
// across the path (O2), not with whichever circle is nearest to the vehicle at detection.
TEST_CASE("sim: Fig. 5 and its variant decide the same passages for other noise seeds",
          "[sim][closed_loop]") {
  for (std::uint64_t seed = 2; seed <= 7; ++seed) {
    Scenario sc;
    const Result safe = fly("fig5_obstacles.toml", &sc, seed);
    INFO("seed " << seed << ": " << safe.transitions(0));
    CHECK(safe.vehicles[0].reached);
    CHECK(safe.vehicles[0].min_clearance >= sc.safety_distance);
    int decided = 0;
    for (const auto& e : safe.events)
      if (e.cause == HJT_CAUSE_PASSAGE_SAFE) decided += e.other == e.obstacle + 1;
    CHECK(decided == 2);
    CHECK(passages(safe, sc, 0, 1) == 1);
    CHECK(passages(safe, sc, 1, 2) == 1);
    const Result unsafe = fly("fig5_unsafe.toml", &sc, seed);
    INFO("unsafe variant: " << unsafe.transitions(0));
    CHECK(unsafe.vehicles[0].reached);
    CHECK(unsafe.vehicles[0].min_clearance >= sc.safety_distance);
    CHECK(unsafe.transitions(0).find("-passage_unsafe-> going_around") != std::string::npos);
    CHECK(passages(unsafe, sc, 1, 2) == 0);
  }
}

// The full 3-DOF REMUS dynamics under the AS-MPC command (surge speed, yaw rate) through the
// inner loop: Fig. 5 scaled x2.5 for a table at the vehicle's 0.2 rad/s.
TEST_CASE("sim: Fig. 5 on the auv3dof plant, both passages taken, B reached with clearance",
          "[sim][closed_loop][auv3dof]") {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Scenario sc;
    const Result r = fly("fig5_auv3dof.toml", &sc, seed);
    const auto& v = r.vehicles[0];
    INFO("seed " << seed << ": " << r.transitions(0) << "\nreach " << v.reach_time
                 << " s, min clearance " << v.min_clearance << ", inner loop rms |u - u_c| "
                 << v.surge_error_rms << " |r - r_c| " << v.yaw_rate_error_rms);
    CHECK(sc.plant == "auv3dof");
    CHECK(v.reached);
    CHECK(v.controller_errors == 0);
    CHECK(v.min_clearance >= sc.safety_distance);
    CHECK(passages(r, sc, 0, 1) == 1);
    CHECK(passages(r, sc, 1, 2) == 1);
    // Measured 0.107-0.114 m/s and 0.031-0.038 rad/s for seeds 1-8 (docs/simulation.md); the
    // command steps every 2.5 s and the thrust is limited, so the error is mostly transients.
    CHECK(v.plant_samples > 0);
    CHECK(v.surge_error_rms < 0.15);
    CHECK(v.yaw_rate_error_rms < 0.05);
  }
}
