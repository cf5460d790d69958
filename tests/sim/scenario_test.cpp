// Scenario files: the shipped examples parse to the stated numbers, models come through hjb's
// own reader, and every refusal names the file, the field, the value and what is allowed.
#include "hjtab/sim/scenario.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/model_params.hpp"
#include "hjtab/sim/simulate.hpp"

using namespace hjtab::sim;
namespace hjb = hjtab::hjb;

namespace {

std::string msg(const std::string& text) {
  try {
    parse_scenario(text, "s.toml");
  } catch (const hjtab::Error& e) {
    CHECK(e.code() == hjtab::ErrorCode::kInvalidSpec);
    return std::string(e.what());
  }
  return std::string("no error");
}

// The smallest scenario that parses: a model and one vehicle.
const std::string kTable = "[table.model]\nname = 'unicycle'\n";
const std::string kVehicle = "[[vehicles]]\nstart = [0, 0, 0]\ngoal = [1, 1]\n";

}  // namespace

TEST_CASE("sim: shipped scenarios parse", "[sim][scenario]") {
  const Scenario a = load_scenario(std::string(HJTAB_SOURCE_DIR) + "/examples/fig5_obstacles.toml");
  CHECK(a.obstacles.size() == 3);
  CHECK(a.vehicles.size() == 1);
  CHECK(a.safety_distance == Approx(0.3));
  REQUIRE(std::holds_alternative<hjb::Unicycle>(a.model));
  CHECK(std::get<hjb::Unicycle>(a.model).vmax == Approx(1.0));
  CHECK(a.table_toml.find("minimum_time") != std::string::npos);
  const Scenario f = load_scenario(std::string(HJTAB_SOURCE_DIR) + "/examples/fig6_formation.toml");
  CHECK(f.vehicles.size() == 3);
  CHECK(f.frame == "relative");
  CHECK(f.path.enabled);
  CHECK(f.path.length == Approx(20.0));
  CHECK(f.formation_turn_rate == Approx(0.2));
  CHECK(f.plant == "kinematic");
  const Scenario d = load_scenario(std::string(HJTAB_SOURCE_DIR) + "/examples/fig5_auv3dof.toml");
  CHECK(d.plant == "auv3dof");
  CHECK(std::get<hjb::Unicycle>(d.model).wmax == Approx(0.2));
  CHECK(d.auv.tau_u[0] == Approx(-10.0));  // overridden in [plant]
  CHECK(d.auv.n_rr == Approx(-94.0));      // REMUS default kept
  CHECK(d.inner.yaw_gain == Approx(4.0));
}

// Parameters the scenario leaves out are hjb's defaults, so changing one there changes the cloud
// and the plant here; given ones equal what hjb's reader makes of the same [model].
TEST_CASE("sim: the table's model and the plant's are hjb's parsed models", "[sim][scenario]") {
  const Scenario bare = parse_scenario(kTable + kVehicle, "s.toml");
  const hjb::Unicycle def;
  const auto& u = std::get<hjb::Unicycle>(bare.model);
  CHECK(u.vmin == def.vmin);
  CHECK(u.vmax == def.vmax);
  CHECK(u.wmax == def.wmax);
  CHECK(model_name(bare) == "unicycle");

  const Scenario k = parse_scenario(
      "[table.model]\nname = 'auv_kinematic'\numax = 0.8\ncurrent_speed = 0.2\n"
      "current_direction = 90\n" +
          kVehicle,
      "s.toml");
  const auto want =
      std::get<hjb::AuvKinematic>(hjb::model_from_json(nlohmann::json{{"name", "auv_kinematic"},
                                                                      {"umax", 0.8},
                                                                      {"current_speed", 0.2},
                                                                      {"current_direction", 90}},
                                                       "m"));
  const auto& got = std::get<hjb::AuvKinematic>(k.model);
  CHECK(got.umin == want.umin);
  CHECK(got.umax == 0.8);
  CHECK(got.rmax == want.rmax);
  CHECK(got.rmax == hjb::AuvKinematic{}.rmax);
  CHECK(got.current == want.current);

  // The cloud is the one hjb makes for that model: still water, the table's current its drift.
  hjb::CloudOptions co;
  co.horizon = k.horizon;
  co.levels = k.levels;
  CHECK(scenario_cloud(k) == hjb::make_cloud_section(want, co));
  const hjb::AuvKinematic still = hjb::still_water(want);
  CHECK(scenario_cloud(k) != hjb::make_cloud_section(still, co));  // that one has no drift
  hjb::AuvKinematic faster = want;
  faster.umax = 1.0;
  CHECK(scenario_cloud(k) != hjb::make_cloud_section(faster, co));
  CHECK(scenario_cloud(bare) == hjb::make_cloud_section(def, co));

  // auv3dof plant without [plant]: every coefficient is hjb's default; the current from
  // [disturbance].
  const Scenario d = parse_scenario(kTable +
                                        "[simulation]\nplant = 'auv3dof'\n[disturbance]\n"
                                        "current = [0.1, -0.2]\n" +
                                        kVehicle,
                                    "s.toml");
  const hjb::Auv3dof remus;
  CHECK(d.auv.m == remus.m);
  CHECK(d.auv.n_rr == remus.n_rr);
  CHECK(d.auv.tau_u == remus.tau_u);
  CHECK(d.auv.tau_r == remus.tau_r);
  CHECK(d.auv.current == std::array<double, 2>{0.1, -0.2});
}

TEST_CASE("sim: a misspelt table is refused with the allowed ones", "[sim][scenario]") {
  CHECK(msg(kTable + "[controler]\nhorizon = 0.5\n" + kVehicle) ==
        "s.toml: field 'controler': unknown key; allowed here: automaton, controller, disturbance, "
        "obstacles, path, plant, range_finder, simulation, table, title, vehicles");
}

TEST_CASE("sim: a misspelt key is refused with the allowed ones", "[sim][scenario]") {
  CHECK(msg(kTable + "[simulation]\nlookahed = 3.0\n" + kVehicle) ==
        "s.toml: field 'simulation.lookahed': unknown key; allowed here: detour_clearance, dt, "
        "duration, formation_bound, formation_min_speed, formation_turn_rate, frame, goal_radius, "
        "lookahead, plant, vehicle_radius");
  CHECK(msg(kTable + "[[vehicles]]\nstart = [0, 0, 0]\ngoal = [1, 1]\nspeed = 2\n") ==
        "s.toml: field 'vehicles[0].speed': unknown key; allowed here: goal, name, offset, role, "
        "start");
}

TEST_CASE("sim: a wrong type is refused", "[sim][scenario]") {
  CHECK(msg(kTable + "[simulation]\ndt = 'fast'\n" + kVehicle) ==
        "s.toml: field 'simulation.dt': found \"fast\", expected a number");
  CHECK(msg(kTable + "[controller]\nlevels = [3, 7.5]\n" + kVehicle) ==
        "s.toml: field 'controller.levels': found [ 3, 7.5 ], expected two integers >= 2 (levels "
        "of speed, turn rate)");
  CHECK(msg("simulation = 3\n" + kTable + kVehicle) ==
        "s.toml: field 'simulation': found 3, expected a table");
}

TEST_CASE("sim: a negative seed is refused", "[sim][scenario]") {
  CHECK(msg(kTable + "[disturbance]\nseed = -1\n" + kVehicle) ==
        "s.toml: field 'disturbance.seed': found -1, expected an integer >= 0");
}

TEST_CASE("sim: non-finite numbers are refused", "[sim][scenario]") {
  CHECK(msg(kTable + "[simulation]\nduration = inf\n" + kVehicle) ==
        "s.toml: field 'simulation.duration': found inf, expected a finite number > 0.000000");
  CHECK(msg(kTable + "[disturbance]\ncurrent = [nan, 0.0]\n" + kVehicle) ==
        "s.toml: field 'disturbance.current[0]': found nan, expected a finite number");
}

TEST_CASE("sim: out-of-range numbers are refused", "[sim][scenario]") {
  CHECK(msg(kTable + "[automaton]\ndelta_max_deg = 200\n" + kVehicle) ==
        "s.toml: field 'automaton.delta_max_deg': found 200, expected a finite number > 0.000000 "
        "<= 180.000000");
  CHECK(msg(kTable + "[simulation]\ndt = -1\n" + kVehicle) ==
        "s.toml: field 'simulation.dt': found -1, expected a finite number > 0.000000");
  CHECK(msg(kTable + "[simulation]\nduration = 2\ndt = 3\n" + kVehicle) ==
        "s.toml: field 'simulation.dt': found 3, expected 0 < dt < duration (2)");
  CHECK(msg(kTable + "[simulation]\nduration = 1e5\ndt = 0.01\n" + kVehicle) ==
        "s.toml: field 'simulation.duration': found 100000, expected at most 1e6 steps of dt "
        "(0.01 s): every step is stored");
  CHECK(msg(kTable + "[controller]\nhorizon = 0.01\n" + kVehicle) ==
        "s.toml: field 'controller.horizon': found 0.01, expected a horizon >= simulation.dt "
        "(0.02)");
  CHECK(msg(kTable + "[[obstacles]]\ncenter = [1, 1]\nradius = 0\n" + kVehicle) ==
        "s.toml: field 'obstacles[0].radius': found 0, expected a finite number > 0.000000");
}

TEST_CASE("sim: a bad choice is refused with the allowed ones", "[sim][scenario]") {
  CHECK(msg(kTable + "[simulation]\nplant = 'boat'\n" + kVehicle) ==
        "s.toml: field 'simulation.plant': found \"boat\", expected one of \"kinematic\", "
        "\"auv3dof\"");
  CHECK(msg(kTable + "[[vehicles]]\nrole = 'boss'\n") ==
        "s.toml: field 'vehicles[0].role': found \"boss\", expected one of \"single\", "
        "\"leader\", \"follower\"");
}

TEST_CASE("sim: missing tables and fields are named", "[sim][scenario]") {
  CHECK(msg(kVehicle) ==
        "s.toml: field 'table': found nothing, expected a [table] build spec (docs/spec.md) for "
        "the vehicles' table");
  CHECK(msg("[table]\ntitle = 'x'\n" + kVehicle) ==
        "s.toml: field 'table.model': found nothing, expected a [table.model] table: unicycle, "
        "auv_kinematic or auv3dof");
  CHECK(msg(kTable) ==
        "s.toml: field 'vehicles': found nothing, expected at least one [[vehicles]] table");
  CHECK(msg(kTable + "[[vehicles]]\ngoal = [1, 1]\n") ==
        "s.toml: field 'vehicles[0].start': found nothing, expected [x, y, psi] (this field is "
        "required)");
  CHECK(msg(kTable + "[[vehicles]]\nstart = [1, 2]\ngoal = [1, 1]\n") ==
        "s.toml: field 'vehicles[0].start': found [ 1, 2 ], expected an array of 3 numbers");
  CHECK(msg(kTable + "[[vehicles]]\nstart = [0, 0, 0]\n") ==
        "s.toml: field 'vehicles[0].goal': found nothing, expected [x, y]: a single vehicle's "
        "goal (this field is required)");
  CHECK(msg(kTable + "[[obstacles]]\nradius = 1\n" + kVehicle) ==
        "s.toml: field 'obstacles[0].center': found nothing, expected [x, y] (this field is "
        "required)");
}

TEST_CASE("sim: fields of another role are refused", "[sim][scenario]") {
  const std::string path = "[simulation]\nframe = 'relative'\n[path]\nspeed = 0.5\n";
  CHECK(msg(kTable + path + "[[vehicles]]\nrole = 'leader'\nstart = [0, 0, 0]\ngoal = [1, 1]\n") ==
        "s.toml: field 'vehicles[0].goal': found [ 1, 1 ], expected none for a leader (only role = "
        "\"single\" has a goal)");
  CHECK(msg(kTable + kVehicle + "offset = [1, 0]\n") ==
        "s.toml: field 'vehicles[0].offset': found [ 1, 0 ], expected none for a single (only "
        "role = \"follower\" has an offset)");
  CHECK(msg(kTable + "[[vehicles]]\nrole = 'follower'\nstart = [0, 0, 0]\noffset = [1, 0]\n") ==
        "s.toml: field 'vehicles': found 0 leaders, expected exactly one leader for the followers");
  CHECK(msg(kTable + "[[vehicles]]\nrole = 'leader'\nstart = [0, 0, 0]\n") ==
        "s.toml: field 'vehicles[0].role': found \"leader\", expected a leader with a [path] to "
        "follow (none given)");
  CHECK(msg(kTable + "[path]\nspeed = 0.5\n[[vehicles]]\nrole = 'leader'\nstart = [0, 0, 0]\n") ==
        "s.toml: field 'simulation.frame': found \"absolute\", expected \"relative\": a leader "
        "tracks a moving reference");
}

TEST_CASE("sim: the table's model is read and refused by hjb's reader", "[sim][scenario]") {
  CHECK(msg("[table.model]\nname = 'air3d'\n" + kVehicle) ==
        "s.toml: field 'table.model.name': found \"air3d\", expected one of \"unicycle\", "
        "\"auv_kinematic\", \"auv3dof\"");
  CHECK(msg("[table.model]\nname = 'unicycle'\nvmaxx = 2\n" + kVehicle) ==
        "s.toml: field 'table.model.vmaxx': unknown key; allowed here: name, vmax, vmin, wmax");
  CHECK(msg("[table.model]\nname = 'unicycle'\nwmax = -1\n" + kVehicle) ==
        "s.toml: field 'table.model.wmax': found -1, expected a finite number >= 0.000000");
}

TEST_CASE("sim: [plant] is read and refused by hjb's auv3dof reader", "[sim][scenario]") {
  const std::string dyn = kTable + "[simulation]\nplant = 'auv3dof'\n";
  CHECK(msg(kTable + "[plant]\nyaw_gain = 1\n" + kVehicle) ==
        "s.toml: field 'plant': found a [plant] table, expected none: its coefficients are for "
        "simulation.plant = \"auv3dof\" only");
  CHECK(msg(dyn + "[plant]\nx_uu = 1.0\n" + kVehicle) ==
        "s.toml: field 'plant.x_uu': found 1.0, expected a finite number <= 0.000000");
  CHECK(msg(dyn + "[plant]\nfins = 2\n" + kVehicle)
            .find("s.toml: field 'plant.fins': unknown key; allowed here: ") == 0);
  CHECK(msg(dyn + "[plant]\nyaw_gain = 0\n" + kVehicle) ==
        "s.toml: field 'plant.yaw_gain': found 0, expected a finite number > 0.000000");
  CHECK(msg(dyn + "[plant]\ncurrent = [0.5, 0]\n" + kVehicle) ==
        "s.toml: field 'plant.current': found [ 0.5, 0 ], expected nothing here: the current is "
        "set in [disturbance]");
}
