// Closed-loop scenario files (docs/simulation.md): the table to solve, controller, automaton,
// range finder, disturbances, unmapped obstacles and the vehicles (single, leader, followers).
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "hjtab/hjb/model_params.hpp"
#include "hjtab/hjb/models/auv3dof.hpp"
#include "hjtab/sim/auv3dof_plant.hpp"

namespace hjtab::sim {

struct TrueObstacle {
  std::string name;
  double x = 0, y = 0, r = 0;
};

// The leader's reference: a point moving along a sinusoid about a straight line.
// The current from time t on (world frame, m/s): one entry of [disturbance] current_schedule.
struct CurrentChange {
  double t = 0;
  std::array<double, 2> current{0, 0};
};

struct SinusoidPath {
  std::array<double, 2> origin{0, 0};
  double direction = 90.0;   // degrees from +x of the line
  double speed = 0.5;        // m/s along the line
  double amplitude = 0.0;    // m, across the line
  double wavelength = 10.0;  // m
  double length = 10.0;      // m, where the path ends
  bool enabled = false;
};

struct VehicleSpec {
  std::string name;
  std::string role = "single";  // "single" (goal), "leader" (path), "follower"
  std::array<double, 3> start{0, 0, 0};
  std::array<double, 2> goal{0, 0};    // single vehicles
  std::array<double, 2> offset{0, 0};  // followers: reference in the leader's frame (ahead, left)
};

struct Scenario {
  std::string title;
  std::filesystem::path source;
  std::string table_toml;          // [table]: a complete build spec (docs/spec.md), as TOML text
  // [table.model] read by hjb's own model reader (its defaults and ranges): a Unicycle or an
  // AuvKinematic, the models whose controls (speed, turn rate) the plants fly.
  hjb::AnyModel model = hjb::Unicycle{};
  // Plant: "kinematic" (the table's model, x' = u cos psi + c_x, ..., psi' = r) or "auv3dof" (the
  // full 3-DOF dynamics; the controller's (u, r) is a command the inner loop tracks by thrust).
  std::string plant = "kinematic";
  hjb::Auv3dof auv;  // [plant]: coefficients (REMUS-100 defaults); current from [disturbance]
  InnerLoop inner;   // [plant]: surge_gain, yaw_gain
  std::string frame = "absolute";  // "relative": the table's target is the vehicle's reference
  // Controller: AS-MPC every `horizon` seconds over a cloud of `levels` per control.
  double horizon = 0.5;
  std::vector<std::size_t> levels{3, 7};
  double penalty_weight = 50, penalty_distance = 0.5;
  // How the controller learns the current: "table" (the table's situation 0 and its drift),
  // "measured" (the plant's current each step: situation parameters and drift) or "estimated"
  // (hjt_controller_estimate_drift from z* misses, gain `estimator_gain`, used likewise).
  std::string controller_current = "table";
  double estimator_gain = 0.5;
  std::string situation = "nearest";  // or "interpolated": how set_params picks situations
  // RAS-MPC sub-steps per horizon (0 = off): from sub-step 2 on, re-steer toward z* from the
  // sensed pose, keeping the plan's control inside `ras_dead_band` [m] (negative = automatic:
  // the sensing noise's rms effect on a prediction).
  std::size_t ras_steps = 0;
  double ras_dead_band = -1;
  // Automaton.
  double delta_max_deg = 60, safety_distance = 0.3, association_gap = 0.5, clear_distance = 2.5;
  // Range finder: beam sweeping +-delta_max at `rate_deg` deg/s, one sample each dt.
  double max_range = 2.0, rate_deg = 240, range_noise = 0.0;
  // Disturbances: current (world frame) in the plant only, Gaussian noise on the sensed pose.
  std::array<double, 2> current{0, 0};
  std::vector<CurrentChange> current_schedule;  // non-empty: replaces `current` (sim/current.hpp)
  double position_noise = 0, heading_noise = 0;
  std::uint64_t seed = 1;
  double duration = 60, dt = 0.02, goal_radius = 0.4;
  double vehicle_radius = 0.15;   // vehicles closer than twice this collide
  double formation_bound = 1.5;   // stated bound on follower reference error [m]
  // The formation frame: the leader's course, held below this mean speed over 1 s [m/s] and
  // turned at most at this rate [rad/s] (sim/include/hjtab/sim/formation.hpp).
  double formation_min_speed = 0.2, formation_turn_rate = 0.2;
  double lookahead = 3.0;         // relative frame: references at most this far ahead [m]
  double detour_clearance = 0.9;  // half-width of the corridor the automaton keeps free [m]
  SinusoidPath path;
  std::vector<TrueObstacle> obstacles;
  std::vector<VehicleSpec> vehicles;
};

// "unicycle" or "auv_kinematic": the spec name of sc.model.
std::string model_name(const Scenario& sc);

// Reads and validates a scenario with hjb's strict field reader (hjtab/hjb/spec_fields.hpp):
// unknown keys, wrong types and out-of-range values throw hjtab::Error (kInvalidSpec) naming the
// file, the field, the value found and what is allowed, as build specs do.
Scenario load_scenario(const std::filesystem::path& path);
Scenario parse_scenario(const std::string& text, const std::filesystem::path& source);

}  // namespace hjtab::sim
