// RAS-MPC in the closed loop: sub-steps re-steer toward z* from the sensed pose. In a current the
// controller was not told of, they cut the miss between z* and the pose one horizon later; in
// still water with sensing noise the dead band keeps them from steering at the noise.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/sim/simulate.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::sim;

namespace {

const hjtab::test::TempDir& tables() {
  static const hjtab::test::TempDir dir;
  return dir;
}

// The reduced AUV crossing 4.5 m north on a still-water table; the plant's current and the
// sensing noise are the test's.
std::string scenario_text(const std::string& controller, const std::string& disturbance) {
  return "[simulation]\nduration = 20.0\ndt = 0.02\ngoal_radius = 0.3\n"
         "[table]\n[table.model]\nname = 'auv_kinematic'\numin = 0.0\numax = 0.6\nrmax = 1.0\n"
         "[table.grid]\naxes = [\n"
         "  { name = 'x', lo = -1.0, hi = 5.0, n = 25, unit = 'm' },\n"
         "  { name = 'y', lo = -0.5, hi = 6.0, n = 27, unit = 'm' },\n"
         "  { name = 'psi', lo = -3.141592653589793, hi = 3.141592653589793, n = 16, "
         "periodic = true, unit = 'rad' },\n]\n"
         "[table.problem]\nkind = 'minimum_time'\ntarget = { center = [2.0, 5.0], radius = 0.3 }\n"
         "[table.solver_options]\nscheme = 'value_iteration'\ncontrols = [3, 7]\n"
         "tolerance = 1e-4\n"
         "[controller]\nhorizon = 0.5\nlevels = [3, 7]\n" +
         controller + "[disturbance]\n" + disturbance +
         "[[vehicles]]\nname = 'auv'\nstart = [2.0, 0.5, 1.5707963267948966]\ngoal = [2.0, 5.0]\n";
}

struct Flight {
  Result r;
  double mean_miss = 0;
};

Flight fly(const std::string& controller, const std::string& disturbance) {
  const Scenario sc = parse_scenario(scenario_text(controller, disturbance), "ras.toml");
  SimOptions o;
  o.table_dir = tables().path();
  Flight f{simulate(sc, o)};
  const auto& m = f.r.vehicles[0].misses;
  REQUIRE(m.size() >= 5);
  for (const auto& x : m) f.mean_miss += x.miss;
  f.mean_miss /= static_cast<double>(m.size());
  return f;
}

std::string refusal(const std::string& controller) {
  try {
    parse_scenario(scenario_text(controller, "current = [0.0, 0.0]\n"), "s.toml");
  } catch (const hjtab::Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("sim: RAS-MPC sub-steps cut the prediction miss in an unknown current",
          "[sim][ras]") {
  const std::string still = "current = [0.25, 0.0]\n";
  const std::string noisy = still + "position_noise = 0.01\nheading_noise = 0.002\n";
  const Flight plain = fly("", still), ras = fly("ras_steps = 5\n", still);
  const Flight plain_n = fly("", noisy), ras_n = fly("ras_steps = 5\nras_dead_band = 0.0\n", noisy);
  std::printf("unknown 0.25 m/s current: mean z* miss %.4f m without RAS, %.4f m with (%zu of %zu "
              "sub-steps corrected), goal at %.2f / %.2f s; with 0.01 m noise and no dead band "
              "%.4f / %.4f m, goal at %.2f / %.2f s\n",
              plain.mean_miss, ras.mean_miss, ras.r.vehicles[0].ras_corrections,
              ras.r.vehicles[0].ras_substeps, plain.r.vehicles[0].reach_time,
              ras.r.vehicles[0].reach_time, plain_n.mean_miss, ras_n.mean_miss,
              plain_n.r.vehicles[0].reach_time, ras_n.r.vehicles[0].reach_time);
  CHECK(plain.r.vehicles[0].ras_substeps == 0);
  for (const Flight* f : {&plain, &ras, &plain_n, &ras_n}) CHECK(f->r.vehicles[0].reached);
  CHECK(ras.mean_miss < 0.9 * plain.mean_miss);
  CHECK(ras.r.vehicles[0].reach_time < plain.r.vehicles[0].reach_time);
  CHECK(ras_n.mean_miss < 0.9 * plain_n.mean_miss);
  CHECK(ras_n.r.vehicles[0].reach_time < plain_n.r.vehicles[0].reach_time);
}

TEST_CASE("sim: the RAS dead band keeps the plan under sensing noise in still water",
          "[sim][ras]") {
  const std::string noisy = "current = [0.0, 0.0]\nposition_noise = 0.01\nheading_noise = 0.002\n";
  const Flight plain = fly("", noisy);
  const Flight banded = fly("ras_steps = 5\n", noisy);
  const Flight chasing = fly("ras_steps = 5\nras_dead_band = 0.0\n", noisy);
  const Flight held = fly("ras_steps = 5\nras_dead_band = 1e9\n", noisy);
  const auto& p = plain.r.vehicles[0];
  const auto& b = banded.r.vehicles[0];
  const auto& c = chasing.r.vehicles[0];
  std::printf("still water, noise 0.01 m: corrections %zu / %zu with the automatic dead band, "
              "%zu / %zu without; goal at %.2f s (no RAS %.2f s, no band %.2f s); mean z* miss "
              "%.4f m (no RAS %.4f m, no band %.4f m)\n",
              b.ras_corrections, b.ras_substeps, c.ras_corrections, c.ras_substeps, b.reach_time,
              p.reach_time, c.reach_time, banded.mean_miss, plain.mean_miss, chasing.mean_miss);
  REQUIRE(p.reached);
  CHECK(b.reached);
  CHECK(b.reach_time <= p.reach_time + 0.2);
  CHECK(c.reach_time > b.reach_time);  // steering at the noise costs time
  CHECK(b.ras_corrections * 5 < c.ras_corrections);
  CHECK(banded.mean_miss < chasing.mean_miss);
  // A band nothing exceeds keeps every plan: the flight is the one without RAS, noise and all.
  REQUIRE(held.r.vehicles[0].ras_corrections == 0);
  REQUIRE(held.r.vehicles[0].misses.size() == p.misses.size());
  for (std::size_t i = 0; i < p.misses.size(); ++i)
    CHECK(held.r.vehicles[0].misses[i].miss == p.misses[i].miss);
}

TEST_CASE("sim: RAS keys are refused when wrong", "[sim][ras]") {
  CHECK_THAT(refusal("ras_steps = 4\n"),
             Catch::Contains("field 'controller.ras_steps': found 4, expected a divisor of "
                             "horizon / simulation.dt (25 plant steps per horizon)"));
  CHECK_THAT(refusal("ras_steps = 65\n"), Catch::Contains("expected an integer 0..64"));
  CHECK_THAT(refusal("ras_dead_band = 0.1\n"),
             Catch::Contains("field 'controller.ras_dead_band'") &&
                 Catch::Contains("expected none: the dead band is for controller.ras_steps > 0"));
  CHECK_THAT(refusal("ras_steps = 5\nras_dead_band = -0.1\n"),
             Catch::Contains("field 'controller.ras_dead_band'"));
}
