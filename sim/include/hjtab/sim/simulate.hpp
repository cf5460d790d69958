// The closed loop of docs/simulation.md: each vehicle runs its own AS-MPC controller on a solved
// table and the obstacle automaton on its range finder (a follower's only adds to its penalties).
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "hjtab/hjt_geometry.h"
#include "hjtab/sim/plant.hpp"
#include "hjtab/sim/scenario.hpp"

namespace hjtab::sim {

struct Sample {
  double t;
  std::uint32_t vehicle;
  Pose pose;
  double u, r;  // the controls: (speed, turn rate), or on a 6-D table (thrust, moment)
  std::uint32_t mode;  // hjt_mode of the vehicle's own automaton
  double ref_x, ref_y;  // mission reference: goal, path point or formation slot
  double aim_x, aim_y;  // what the controller steers to: the reference after slot projection,
                        // detour and lookahead
  std::array<double, 3> nu;  // body velocities (u, v, r): the plant's (auv3dof) or the command
};

struct EventRecord {
  double t;
  std::uint32_t vehicle;
  std::uint32_t from, to, cause;
  int obstacle, other;
  double margin, gap;
};

// One AS-MPC plan's prediction against what the plant did: |z* - pose one horizon later| in x, y
// (the true pose), with the drift (current) the controller planned with.
struct PredictionMiss {
  double t;     // when the plan was made
  double miss;  // m
  std::array<double, 2> drift;
};

struct VehicleResult {
  std::string name, role;
  bool reached = false;
  double reach_time = -1;
  double min_clearance = 1e300;    // to the true obstacles' boundaries [m]
  double max_formation_error = 0;  // followers: |position - reference|
  double rms_formation_error = 0;
  std::size_t controller_errors = 0;
  // RAS-MPC (controller.ras_steps > 0): sub-steps taken, and those that changed the plan's control.
  std::size_t ras_substeps = 0, ras_corrections = 0;
  // auv3dof plant: the inner loop's error |actual - commanded| in surge [m/s] and yaw rate
  // [rad/s] over every plant step (the command changes stepwise each horizon).
  double surge_error_rms = 0, surge_error_max = 0, yaw_rate_error_rms = 0, yaw_rate_error_max = 0;
  std::size_t plant_samples = 0;
  // auv3dof plant: the forces applied (the inner loop's, or a 6-D table's controls as they are)
  // over every plant step until the goal: rms thrust [N] and moment [N m], and the work of both,
  // integral of |tau_u u| + |tau_r r| dt [J].
  double thrust_rms = 0, moment_rms = 0, work = 0;
  std::size_t force_samples = 0;
  std::vector<PredictionMiss> misses;  // every plan followed by another one
  std::vector<hjt_circle> estimated;  // automaton's circles at the end
  std::vector<hjt_circle> penalties;  // circles penalised at the end (bridges included)
  std::vector<std::array<double, 2>> detections;
};

struct Result {
  std::vector<Sample> samples;
  std::vector<EventRecord> events;
  std::vector<VehicleResult> vehicles;
  double min_vehicle_distance = 1e300;
  double step_median_us = 0, step_p99_us = 0, step_max_us = 0;
  std::size_t steps = 0;
  std::filesystem::path table_path;
  double table_seconds = 0;  // solve + cloud, 0 when reused
  bool all_reached() const;
  bool any_collision(double vehicle_radius) const;
  bool mission_failed(double vehicle_radius) const;  // a goal missed or a collision
  // "mode -cause-> mode ..." of vehicle k's automaton.
  std::string transitions(std::uint32_t vehicle) const;
};

struct SimOptions {
  std::filesystem::path table_dir;  // where the solved table (with its cloud) is written / reused
  std::filesystem::path table;      // use this .hjt (it must hold a CLOUD section) instead; it
                                    // is refused unless it fits the scenario (table_check.hpp)
  bool quiet = true;
};

// The CLOUD section for the scenario's [controller], from its model as hjb read it (current-free:
// the current acts on the plant only).
std::vector<unsigned char> scenario_cloud(const Scenario& sc);

// Solves the scenario's [table] spec and adds a cloud for its controller (reused when the same
// spec and cloud options were solved into table_dir before). Returns the .hjt path.
std::filesystem::path prepare_table(const Scenario& sc, const std::filesystem::path& table_dir,
                                    bool quiet, double* seconds);

Result simulate(const Scenario& sc, const SimOptions& options);

// The RAS-MPC dead band the controller uses [m]: controller.ras_dead_band, or when not given
// sqrt 2 position_noise + heading_noise vmax horizon, the noise's rms effect on a prediction.
double ras_dead_band(const Scenario& sc);
// The RAS metric's heading weight [m^2/rad^2]: (vmax horizon)^2 (position weights are 1).
double ras_heading_weight(const Scenario& sc);

// trajectory.csv, events.csv, obstacles.csv, detections.csv, summary.json in `dir`.
void write_outputs(const Scenario& sc, const Result& r, const std::filesystem::path& dir);
// Runs sim/plot.py with /usr/bin/python3 on `dir`: writes dir/plot.png. Returns false (and the
// reason in *why) when python or matplotlib is missing or the script failed.
bool plot_outputs(const std::filesystem::path& dir, std::string* why);

}  // namespace hjtab::sim
