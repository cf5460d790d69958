// A current that switches mid-mission, and how the controller learns it: with the table's
// situation 0 (still water) z* misses the next pose by about |w| Delta after the switch; told the
// plant's current, or estimating it from its own misses, it does not. Plus the new keys' refusals.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "hjtab/error.hpp"
#include "hjtab/sim/current.hpp"
#include "hjtab/sim/simulate.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::sim;

namespace {

const hjtab::test::TempDir& tables() {
  static const hjtab::test::TempDir dir;
  return dir;
}

// A reduced AUV crossing 4.5 m north; the table sweeps 0 and 0.3 m/s currents east and west
// (4 small situations), the plant's current turns from still water to 0.3 m/s east at t = 2 s.
std::string scenario_text(const std::string& controller) {
  return "[simulation]\nduration = 20.0\ndt = 0.02\ngoal_radius = 0.3\n"
         "[table]\n[table.model]\nname = 'auv_kinematic'\numin = 0.0\numax = 0.6\nrmax = 1.0\n"
         "current_speed = 0.0\ncurrent_direction = 0.0\n"
         "[table.grid]\naxes = [\n"
         "  { name = 'x', lo = -1.0, hi = 5.0, n = 25, unit = 'm' },\n"
         "  { name = 'y', lo = -0.5, hi = 6.0, n = 27, unit = 'm' },\n"
         "  { name = 'psi', lo = -3.141592653589793, hi = 3.141592653589793, n = 16, "
         "periodic = true, unit = 'rad' },\n]\n"
         "[table.problem]\nkind = 'minimum_time'\ntarget = { center = [2.0, 5.0], radius = 0.3 }\n"
         "[table.solver_options]\nscheme = 'value_iteration'\ncontrols = [3, 7]\n"
         "tolerance = 1e-4\n"
         "[[table.sweep]]\nkey = 'model.current_speed'\nname = 'current_speed'\n"
         "values = [0.0, 0.3]\n"
         "[[table.sweep]]\nkey = 'model.current_direction'\nname = 'current_direction'\n"
         "values = [0.0, 180.0]\n"
         "[controller]\nhorizon = 0.5\nlevels = [3, 7]\n" +
         controller +
         "[disturbance]\ncurrent_schedule = [ {t = 0, current = [0.0, 0.0]}, "
         "{t = 2, current = [0.3, 0.0]} ]\n"
         "[[vehicles]]\nname = 'auv'\nstart = [2.0, 0.5, 1.5707963267948966]\ngoal = [2.0, 5.0]\n";
}

struct Flight {
  Result r;
  double before = 0, after = 0;  // mean miss of the plans made before / from the switch
};

Flight fly(const std::string& controller) {
  const Scenario sc = parse_scenario(scenario_text(controller), "switch.toml");
  SimOptions o;
  o.table_dir = tables().path();
  Flight f{simulate(sc, o)};
  std::size_t nb = 0, na = 0;
  for (const auto& m : f.r.vehicles[0].misses)
    (m.t < 2.0 ? (++nb, f.before) : (++na, f.after)) += m.miss;
  REQUIRE(nb > 0);
  REQUIRE(na >= 8);
  f.before /= static_cast<double>(nb);
  f.after /= static_cast<double>(na);
  return f;
}

std::string msg(const std::string& extra_controller, const std::string& disturbance) {
  const std::string text = "[table.model]\nname = 'unicycle'\n[controller]\n" + extra_controller +
                           "[disturbance]\n" + disturbance +
                           "[[vehicles]]\nstart = [0, 0, 0]\ngoal = [1, 1]\n";
  try {
    parse_scenario(text, "s.toml");
  } catch (const hjtab::Error& e) {
    CHECK(e.code() == hjtab::ErrorCode::kInvalidSpec);
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("sim: a current switching mid-mission is learnt when measured or estimated",
          "[sim][current]") {
  const Flight table = fly("");
  const Flight measured = fly("current = 'measured'\n");
  const Flight estimated = fly("current = 'estimated'\nestimator_gain = 0.5\n");
  const Flight interpolated = fly("current = 'measured'\nsituation = 'interpolated'\n");
  const std::pair<const char*, const Flight*> runs[] = {{"table", &table},
                                                        {"measured", &measured},
                                                        {"estimated (gain 0.5)", &estimated},
                                                        {"measured, interpolated", &interpolated}};
  for (const auto& [name, f] : runs) {
    const auto& v = f->r.vehicles[0];
    std::printf("%-22s mean |z* - next pose| before / after the switch: %.6f / %.6f m (%zu "
                "plans), last drift (%.4f, %.4f), reached %d at %.2f s\n",
                name, f->before, f->after, v.misses.size(), v.misses.back().drift[0],
                v.misses.back().drift[1], v.reached, v.reach_time);
    CHECK(v.reached);
    CHECK(v.controller_errors == 0);
  }
  // Still water before the switch: every mode predicts the plant (RK4 both) alike.
  CHECK(table.before < 1e-3);
  CHECK(measured.before < 1e-3);
  // After it the table's still-water drift misses by about w Delta = 0.15 m each plan.
  CHECK(table.after == Approx(0.15).margin(0.01));
  CHECK(measured.after < 1e-3);
  CHECK(interpolated.after < 1e-3);
  CHECK(estimated.after < 0.5 * table.after);
  CHECK(estimated.after > measured.after);  // the estimate lags the switch by a few plans
  // The estimate converges to the plant's current; the heading never drifts.
  CHECK(estimated.r.vehicles[0].misses.back().drift[0] == Approx(0.3).margin(0.01));
  CHECK(std::abs(estimated.r.vehicles[0].misses.back().drift[1]) < 0.01);
  CHECK(table.r.vehicles[0].misses.back().drift[0] == 0.0);
}

TEST_CASE("sim: the current schedule holds each entry from its time on", "[sim][current]") {
  const Scenario sc = parse_scenario(scenario_text(""), "switch.toml");
  REQUIRE(sc.current_schedule.size() == 2);
  CHECK(current_at(sc, 0.0) == std::array<double, 2>{0.0, 0.0});
  CHECK(current_at(sc, 1.99) == std::array<double, 2>{0.0, 0.0});
  CHECK(current_at(sc, 2.0) == std::array<double, 2>{0.3, 0.0});
  CHECK(current_at(sc, 1e9) == std::array<double, 2>{0.3, 0.0});
  CHECK(sc.current == std::array<double, 2>{0.0, 0.0});  // the first entry, also the auv3dof's
  CHECK(sc.controller_current == "table");
  CHECK(sc.situation == "nearest");
}

TEST_CASE("sim: the shipped current_switch scenario parses", "[sim][current]") {
  const Scenario sc =
      load_scenario(std::string(HJTAB_SOURCE_DIR) + "/examples/current_switch.toml");
  REQUIRE(sc.current_schedule.size() == 3);
  CHECK(sc.current_schedule[2].t == 3.0);
  CHECK(current_at(sc, 3.5) == std::array<double, 2>{0.0, -0.3});
  CHECK(sc.controller_current == "estimated");
  CHECK(sc.estimator_gain == 0.5);
}

TEST_CASE("sim: a current in the table's situation parameters", "[sim][current]") {
  const Scenario sc = parse_scenario(scenario_text(""), "switch.toml");
  const auto path = prepare_table(sc, tables().path(), true, nullptr);
  hjt_status st;
  std::unique_ptr<hjt_table, void (*)(hjt_table*)> t(hjt_open(path.c_str(), &st), hjt_close);
  REQUIRE(t);
  const SituationParams p(sc, t.get(), "t.hjt");
  CHECK(p.any());
  auto near = [](std::vector<double> a, double s, double d) {
    REQUIRE(a.size() == 2);
    CHECK(a[0] == Approx(s).margin(1e-12));
    CHECK(a[1] == Approx(d).margin(1e-9));
  };
  near(p({0.3, 0.0}), 0.3, 0.0);
  near(p({-0.3, 0.0}), 0.3, 180.0);
  // Just south of west: -178.1 deg is written 181.9, next to the swept 180.
  near(p({-0.3, -0.01}), std::hypot(0.3, 0.01), 360.0 + std::atan2(-0.01, -0.3) * 180 / M_PI);
  near(p({0.3, -0.01}), std::hypot(0.3, 0.01), std::atan2(-0.01, 0.3) * 180 / M_PI);
  // A table parameter the scenario does not sweep: the current cannot be written in it.
  std::string other = scenario_text("");
  other.replace(other.find("name = 'current_speed'"), 22, "name = 'w'");
  try {
    SituationParams(parse_scenario(other, "other.toml"), t.get(), "t.hjt");
    FAIL("no refusal");
  } catch (const hjtab::Error& e) {
    CHECK(e.code() == hjtab::ErrorCode::kInvalidArgument);
    CHECK(std::string(e.what()) ==
          "t.hjt: its situation parameter 'current_speed' is no [[table.sweep]] of other.toml: the "
          "controller cannot express a current in it");
  }
}

TEST_CASE("sim: the current keys are refused when wrong", "[sim][current]") {
  const std::string both = msg("", "current = [0, 0]\ncurrent_schedule = [ {t = 0, current = [0, 0]} ]\n");
  CHECK(both ==
        "s.toml: field 'disturbance.current_schedule': found both current and current_schedule, "
        "expected one of them (the schedule's first entry is the current at t = 0)");
  CHECK(msg("", "current_schedule = []\n") ==
        "s.toml: field 'disturbance.current_schedule': found [], expected at least one {t, "
        "current} entry");
  CHECK(msg("", "current_schedule = [3]\n") ==
        "s.toml: field 'disturbance.current_schedule[0]': found 3, expected a table {t = seconds, "
        "current = [wx, wy]}");
  CHECK(msg("", "current_schedule = [ {t = 1, current = [0, 0]} ]\n") ==
        "s.toml: field 'disturbance.current_schedule[0].t': found 1, expected 0: the schedule's "
        "first entry is the current from the start");
  CHECK(msg("", "current_schedule = [ {t = 0, current = [0, 0]}, {t = 0, current = [1, 0]} ]\n") ==
        "s.toml: field 'disturbance.current_schedule[1].t': found 0, expected a time after the "
        "previous entry's (0 s)");
  CHECK(msg("", "current_schedule = [ {t = 0} ]\n") ==
        "s.toml: field 'disturbance.current_schedule[0].current': found nothing, expected [wx, "
        "wy] in m/s (this field is required)");
  CHECK(msg("", "current_schedule = [ {t = 0, current = [0, 0], speed = 1} ]\n") ==
        "s.toml: field 'disturbance.current_schedule[0].speed': unknown key; allowed here: "
        "current, t");
  CHECK(msg("", "current_schedule = [ {t = 0, current = [0]} ]\n") ==
        "s.toml: field 'disturbance.current_schedule[0].current': found [ 0 ], expected an array "
        "of 2 numbers");
  CHECK(msg("current = 'guess'\n", "") ==
        "s.toml: field 'controller.current': found \"guess\", expected one of \"table\", "
        "\"measured\", \"estimated\"");
  CHECK(msg("current = 'measured'\nestimator_gain = 0.5\n", "") ==
        "s.toml: field 'controller.estimator_gain': found 0.5, expected none: the gain is for "
        "controller.current = \"estimated\" only");
  CHECK(msg("current = 'estimated'\nestimator_gain = 1.5\n", "") ==
        "s.toml: field 'controller.estimator_gain': found 1.5, expected a finite number > "
        "0.000000 <= 1.000000");
  CHECK(msg("situation = 'closest'\n", "") ==
        "s.toml: field 'controller.situation': found \"closest\", expected one of \"nearest\", "
        "\"interpolated\"");
  CHECK(msg("curent = 'measured'\n", "").find("field 'controller.curent': unknown key") !=
        std::string::npos);
}
