// The closed loop: per vehicle a controller and an automaton fed by its range finder, the leader's
// reference on its path, followers' slots from the leader's poses (formation.hpp); kinematic or
// auv3dof plant steps with the current, noisy sensing, clearances and latencies.
#include "hjtab/sim/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <type_traits>
#include <variant>

#include "hjtab/error.hpp"
#include "hjtab/hjt_automaton.h"
#include "hjtab/hjt_controller.h"
#include "hjtab/sim/current.hpp"
#include "hjtab/sim/dynamic_table.hpp"
#include "hjtab/sim/formation.hpp"
#include "hjtab/sim/table_check.hpp"
#include "hjtab/nan_aware.hpp"

namespace hjtab::sim {
namespace {

constexpr uint32_t kMaxCircles = 32;  // per source: the leader's penalties, the follower's own

struct Vehicle {
  VehicleSpec spec;
  Pose pose;
  hjt_controller* ctrl = nullptr;
  hjt_automaton* automaton = nullptr;
  std::unique_ptr<RangeFinder> finder;
  double u = 0, r = 0;
  std::array<double, 2> ref{0, 0};   // what the controller steers to now
  std::array<double, 2> slot{0, 0};  // followers: the formation reference from the leader's pose
  std::array<double, 2> aim{0, 0};   // followers: the slot, moved out of the known circles
  std::vector<hjt_circle> known;     // followers: the leader's penalties and their own
  bool done = false;
  double err_sum2 = 0;
  std::size_t err_n = 0;
  std::array<double, 3> nu{0, 0, 0};  // auv3dof plant: body velocities u, v, r (starts at rest)
  double du2 = 0, dr2 = 0;            // auv3dof: sums of squared inner-loop errors
  double tu2 = 0, tr2 = 0;            // auv3dof: sums of squared forces applied
  hjt_asmpc_out plan{};               // the last step's output, in the frame of `plan_origin`
  bool planned = false;
  std::array<double, 2> plan_origin{0, 0};
  std::array<double, 2> plan_drift{0, 0};
  double plan_t = 0;
  ~Vehicle() {
    hjt_automaton_destroy(automaton);
    hjt_controller_destroy(ctrl);
  }
};

[[noreturn]] void runtime_fail(const std::string& what, hjt_status st) {
  throw Error(ErrorCode::kInvalidArgument, what + ": " + hjt_status_message(st));
}

}  // namespace

namespace {
// The table model's largest speed: its first control, or for auv3dof (whose first control is
// the thrust) the surge speed where the largest thrust meets the drag, sqrt(tau / |X_uu|).
double top_speed(const Scenario& sc) {
  return std::visit(
      [](const auto& m) {
        const auto hi = m.control_upper();
        const auto lo = m.control_lower();
        const double top = std::max(std::abs(hi[0]), std::abs(lo[0]));
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, hjb::Auv3dof>)
          return std::sqrt(top / std::abs(m.x_uu));
        else
          return top;
      },
      sc.model);
}

// The controller's state: the sensed pose relative to `origin`, and on a 6-D table the plant's
// body velocities (sensed without noise: the scenario has no velocity noise).
std::array<double, HJT_MAX_DIMS> controller_state(const Pose& sensed, const std::array<double, 3>& nu,
                                                  const double* origin, bool six) {
  std::array<double, HJT_MAX_DIMS> x{};
  x[0] = sensed[0] - origin[0], x[1] = sensed[1] - origin[1], x[2] = sensed[2];
  if (six) x[3] = nu[0], x[4] = nu[1], x[5] = nu[2];
  return x;
}
}  // namespace

double ras_dead_band(const Scenario& sc) {
  if (sc.ras_dead_band >= 0) return sc.ras_dead_band;
  // Position noise shifts a predicted endpoint by |n| (rms sigma sqrt 2); heading noise turns a
  // path of length <= vmax horizon about the vehicle: the rms effect of both on one prediction.
  return std::sqrt(2.0) * sc.position_noise + sc.heading_noise * top_speed(sc) * sc.horizon;
}

double ras_heading_weight(const Scenario& sc) {
  // A heading error e moves a horizon's endpoint by about vmax horizon e. Without the heading in
  // the metric, sub-steps undo a plan that turns in place against a current (the vehicle stalls).
  const double lever = top_speed(sc) * sc.horizon;
  return lever * lever;
}

bool Result::all_reached() const {
  return std::all_of(vehicles.begin(), vehicles.end(),
                     [](const VehicleResult& v) { return v.reached; });
}

bool Result::mission_failed(double vehicle_radius) const {
  return !all_reached() || any_collision(vehicle_radius);
}

bool Result::any_collision(double vehicle_radius) const {
  for (const auto& v : vehicles)
    if (v.min_clearance <= 0) return true;
  return vehicles.size() > 1 && min_vehicle_distance < 2 * vehicle_radius;
}

std::string Result::transitions(std::uint32_t k) const {
  std::string s = hjt_mode_name(HJT_MODE_TRACKING);
  for (const auto& e : events)
    if (e.vehicle == k)
      s += std::string(" -") + hjt_cause_name(e.cause) + "-> " + hjt_mode_name(e.to);
  return s;
}

Result simulate(const Scenario& sc, const SimOptions& opt) {
  Result res;
  check_plant(sc);  // before a table is solved for a plant that cannot fly it
  res.table_path = opt.table.empty()
                       ? prepare_table(sc, opt.table_dir, opt.quiet, &res.table_seconds)
                       : opt.table;
  hjt_status st;
  std::unique_ptr<hjt_table, void (*)(hjt_table*)> table(hjt_open(res.table_path.c_str(), &st),
                                                         hjt_close);
  if (!table) runtime_fail(res.table_path.string(), st);
  check_table(sc, table.get(), res.table_path.string());  // before anything flies
  // A measured or estimated current reaches the controller as situation parameters and drift.
  const bool told = sc.controller_current != "table";
  const bool estimated = sc.controller_current == "estimated";
  std::unique_ptr<SituationParams> params;
  if (told) params = std::make_unique<SituationParams>(sc, table.get(), res.table_path.string());

  const bool relative = sc.frame == "relative";
  const bool six = dynamic_table(sc);  // the controller flies thrust and moment on the full state
  const double delta_max = sc.delta_max_deg * M_PI / 180;
  std::mt19937_64 rng(sc.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  // RAS sub-steps sense from their own stream, so a flight whose sub-steps change nothing sees
  // the same noise as one without them (a distribution of its own: one caches a spare draw).
  std::mt19937_64 ras_rng(sc.seed * 104729 + 17);
  std::normal_distribution<double> ras_gauss(0.0, 1.0);
  std::vector<std::unique_ptr<Vehicle>> vs;
  int leader = -1;
  for (std::size_t k = 0; k < sc.vehicles.size(); ++k) {
    auto v = std::make_unique<Vehicle>();
    v->spec = sc.vehicles[k];
    v->pose = {v->spec.start[0], v->spec.start[1], v->spec.start[2]};
    hjt_controller_options co;
    hjt_controller_default_options(&co);
    co.max_obstacles = 64;
    co.obstacle_weight = sc.penalty_weight;
    co.safety_distance = sc.penalty_distance;
    co.situation_mode =
        sc.situation == "interpolated" ? HJT_SITUATION_INTERPOLATED : HJT_SITUATION_NEAREST;
    if (sc.ras_steps > 0) {  // position metric, heading by its lever over a horizon
      co.ras_weights[2] = ras_heading_weight(sc);
      for (int i = 3; six && i < 6; ++i) co.ras_weights[i] = 0.0;  // re-steer the pose only
      co.ras_dead_band = ras_dead_band(sc);
    }
    v->ctrl = hjt_controller_create(table.get(), &co, &st);
    if (!v->ctrl) runtime_fail(res.table_path.string() + ": controller", st);
    {  // every vehicle senses; a follower's automaton only feeds its own penalties (merged below)
      hjt_automaton_options ao;
      hjt_automaton_default_options(&ao);
      ao.delta_max = delta_max;
      ao.safety_distance = sc.safety_distance;
      ao.association_gap = sc.association_gap;
      ao.clear_distance = sc.clear_distance;
      ao.max_obstacles = 32;
      ao.event_capacity = 256;
      v->automaton = hjt_automaton_create(&ao, v->spec.role == "follower" ? nullptr : v->ctrl, &st);
      if (!v->automaton) runtime_fail("automaton", st);
      v->finder = std::make_unique<RangeFinder>(delta_max, sc.rate_deg * M_PI / 180, sc.max_range,
                                                sc.range_noise, sc.seed * 7919 + k);
    }
    if (v->spec.role == "leader") leader = static_cast<int>(k);
    VehicleResult vr;
    vr.name = v->spec.name;
    vr.role = v->spec.role;
    res.vehicles.push_back(vr);
    vs.push_back(std::move(v));
  }
  // The formation frame followers receive, from the leader's positions.
  FormationFrame frame(leader >= 0 ? vs[leader]->pose[2] : 0, sc.dt, 1.0, sc.formation_min_speed,
                       sc.formation_turn_rate);
  double leader_course = frame.heading();

  const std::size_t per_control =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(sc.horizon / sc.dt)));
  const std::size_t total = static_cast<std::size_t>(std::ceil(sc.duration / sc.dt));
  std::vector<double> latencies;
  std::vector<hjt_obstacle> shifted;
  const double end_x = leader >= 0 ? path_reference(sc.path, 1e300)[0] : 0;
  const double end_y = leader >= 0 ? path_reference(sc.path, 1e300)[1] : 0;
  bool leader_at_end = false;
  std::array<double, 2> path_xy{0, 0};  // the leader's path point now

  for (std::size_t step = 0; step <= total; ++step) {
    const double t = static_cast<double>(step) * sc.dt;
    // References.
    if (leader >= 0) {
      Vehicle& l = *vs[leader];
      const auto pr = path_reference(sc.path, t);
      l.ref = path_xy = {pr[0], pr[1]};
      leader_course = frame.update({l.pose[0], l.pose[1]});
    }
    for (auto& v : vs)
      if (v->spec.role == "follower") {
        v->slot = follower_reference({vs[leader]->pose[0], vs[leader]->pose[1]}, leader_course,
                                     v->spec.offset);
        // The leader tells each follower what it has found; the follower adds its own circles.
        v->known.resize(2 * kMaxCircles);
        uint32_t n =
            std::min(hjt_automaton_penalties(vs[leader]->automaton, v->known.data(), kMaxCircles),
                     kMaxCircles);
        n += std::min(hjt_automaton_penalties(v->automaton, v->known.data() + n, kMaxCircles),
                      kMaxCircles);
        v->known.resize(n);
        v->ref = v->aim = slot_reference(v->slot, {v->pose[0], v->pose[1]}, leader_course,
                                         v->known.data(), n, sc.penalty_distance);
      }
    // Sensing and the automata (every dt).
    for (std::size_t k = 0; k < vs.size(); ++k) {
      Vehicle& v = *vs[k];
      if (!v.automaton || v.done) continue;
      Pose sensed = v.pose;
      sensed[0] += sc.position_noise * gauss(rng);
      sensed[1] += sc.position_noise * gauss(rng);
      sensed[2] += sc.heading_noise * gauss(rng);
      // The leader heads for its path `lookahead` ahead of its reference.
      const auto ahead = path_reference(sc.path, t + sc.lookahead / sc.path.speed);
      double goal[2] = {v.spec.role == "leader" ? ahead[0] : v.spec.goal[0],
                        v.spec.role == "leader" ? ahead[1] : v.spec.goal[1]};
      if (v.spec.role == "follower") goal[0] = v.aim[0], goal[1] = v.aim[1];
      hjt_automaton_set_goal(v.automaton, goal);
      const double range = v.finder->measure(v.pose, sc.obstacles);
      const int hit = std::isfinite(range);
      if (hit) {
        const double th = sensed[2] + v.finder->angle();
        res.vehicles[k].detections.push_back(
            {sensed[0] + range * std::cos(th), sensed[1] + range * std::sin(th)});
      }
      hjt_automaton_measure(v.automaton, t, sensed.data(), v.finder->angle(), hit ? range : 0.0,
                            hit);
      v.finder->advance(sc.dt);
      hjt_event e;
      while (hjt_automaton_poll(v.automaton, &e))
        res.events.push_back({e.time, static_cast<std::uint32_t>(k), e.from, e.to, e.cause,
                              e.obstacle, e.other, e.margin, e.gap});
    }
    // Control (every horizon).
    if (step % per_control == 0) {
      for (std::size_t k = 0; k < vs.size(); ++k) {
        Vehicle& v = *vs[k];
        if (v.done) {
          v.u = v.r = 0;
          continue;
        }
        {
          // Goal, path point or formation slot, or the automaton's detour point; then at most
          // `lookahead` away.
          std::array<double, 2> target = v.spec.role == "single"     ? v.spec.goal
                                         : v.spec.role == "follower" ? v.aim
                                                                     : v.ref;
          double w[2];
          // A detour point about to be reached gives way to the goal (the table's target disk
          // around the reference would otherwise hold the vehicle there).
          if (relative &&
              hjt_automaton_waypoint(v.automaton, v.pose.data(), sc.detour_clearance, w) &&
              std::hypot(w[0] - v.pose[0], w[1] - v.pose[1]) > 0.5 * sc.detour_clearance)
            target = {w[0], w[1]};
          const double dx = target[0] - v.pose[0], dy = target[1] - v.pose[1],
                       d = std::hypot(dx, dy);
          const double scale = relative && d > sc.lookahead ? sc.lookahead / d : 1.0;
          v.ref = {v.pose[0] + scale * dx, v.pose[1] + scale * dy};
        }
        const double origin[2] = {relative ? v.ref[0] : 0.0, relative ? v.ref[1] : 0.0};
        if (v.automaton) hjt_automaton_set_origin(v.automaton, origin);
        if (v.spec.role == "follower") {
          shifted.resize(v.known.size());
          for (std::size_t i = 0; i < v.known.size(); ++i)
            shifted[i] = {v.known[i].x - origin[0], v.known[i].y - origin[1], v.known[i].r};
          hjt_controller_set_obstacles(v.ctrl, shifted.data(),
                                       static_cast<uint32_t>(shifted.size()));
        }
        Pose sensed = v.pose;
        sensed[0] += sc.position_noise * gauss(rng);
        sensed[1] += sc.position_noise * gauss(rng);
        sensed[2] += sc.heading_noise * gauss(rng);
        const auto sx = controller_state(sensed, v.nu, origin, six);
        const double* state = sx.data();
        if (v.planned)  // the last plan's z* against the true pose now
          res.vehicles[k].misses.push_back(
              {v.plan_t,
               std::hypot(v.plan.predicted[0] + v.plan_origin[0] - v.pose[0],
                          v.plan.predicted[1] + v.plan_origin[1] - v.pose[1]),
               v.plan_drift});
        // "estimated" tells nothing before its first plan: the table's drift stands until then.
        if (told && (!estimated || v.planned)) {
          std::array<double, 2> w = current_at(sc, t);
          if (estimated) {  // the sensed state in the frame the last z* was planned in
            auto seen = sx;
            seen[0] += origin[0] - v.plan_origin[0], seen[1] += origin[1] - v.plan_origin[1];
            double e[HJT_MAX_DIMS] = {0};
            const hjt_status es =
                hjt_controller_estimate_drift(v.ctrl, &v.plan, seen.data(), sc.estimator_gain, e);
            if (es < 0) runtime_fail("current estimate", es);
            w = {e[0], e[1]};
          }
          if (params->any()) {
            const std::vector<double> p = (*params)(w);
            const hjt_status ps = hjt_controller_set_params(v.ctrl, p.data());
            if (ps < 0) runtime_fail("situation parameters", ps);
          }
          const double drift[HJT_MAX_DIMS] = {w[0], w[1]};
          const hjt_status ds = hjt_controller_set_drift(v.ctrl, drift);
          if (ds < 0) runtime_fail("current as drift", ds);
        }
        hjt_asmpc_out out;
        const auto t0 = std::chrono::steady_clock::now();
        const hjt_status s = hjt_asmpc_step(v.ctrl, state, &out);
        latencies.push_back(
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                .count());
        if (s < 0) {
          ++res.vehicles[k].controller_errors;
          v.u = v.r = 0;
        } else {
          v.u = out.control[0], v.r = out.control[1];
        }
        v.planned = s >= 0;
        v.plan = out;
        v.plan_origin = {origin[0], origin[1]};
        v.plan_t = t;
        double drift[HJT_MAX_DIMS] = {0};
        hjt_controller_drift(v.ctrl, drift);
        v.plan_drift = {drift[0], drift[1]};
      }
    }
    // RAS-MPC sub-steps 2..N_T of the current plan, from the pose sensed then (sub-step 1 starts
    // where the plan was made).
    const std::size_t phase = step % per_control;
    const std::size_t sub = sc.ras_steps > 0 ? per_control / sc.ras_steps : 0;
    if (sub > 0 && phase != 0 && phase % sub == 0)
      for (std::size_t k = 0; k < vs.size(); ++k) {
        Vehicle& v = *vs[k];
        if (v.done || !v.planned) continue;
        Pose sensed = v.pose;
        sensed[0] += sc.position_noise * ras_gauss(ras_rng);
        sensed[1] += sc.position_noise * ras_gauss(ras_rng);
        sensed[2] += sc.heading_noise * ras_gauss(ras_rng);
        const auto state = controller_state(sensed, v.nu, v.plan_origin.data(), six);
        hjt_ras_out ro;
        const auto i = static_cast<uint32_t>(phase / sub + 1);
        if (hjt_rasmpc_substep(v.ctrl, &v.plan, i, state.data(), &ro) < 0) continue;  // keep the plan
        ++res.vehicles[k].ras_substeps;
        if (ro.control[0] != v.u || ro.control[1] != v.r) ++res.vehicles[k].ras_corrections;
        v.u = ro.control[0], v.r = ro.control[1];
      }
    // Record, check, integrate.
    for (std::size_t k = 0; k < vs.size(); ++k) {
      Vehicle& v = *vs[k];
      VehicleResult& vr = res.vehicles[k];
      const uint32_t mode = hjt_automaton_mode(v.automaton);
      const auto mission = v.spec.role == "follower" ? v.slot
                           : v.spec.role == "leader" ? path_xy
                                                     : v.spec.goal;
      const bool dyn = sc.plant == "auv3dof";
      const std::array<double, 3> nu = dyn ? v.nu : std::array<double, 3>{v.u, 0.0, v.r};
      res.samples.push_back({t, static_cast<std::uint32_t>(k), v.pose, v.u, v.r, mode, mission[0],
                             mission[1], v.ref[0], v.ref[1], nu});
      if (dyn && !six && !v.done) {  // the inner loop's tracking of the command
        const double eu = nu[0] - v.u, er = nu[2] - v.r;
        v.du2 += eu * eu, v.dr2 += er * er;
        vr.surge_error_max = nan_aware_max(vr.surge_error_max, std::abs(eu));
        vr.yaw_rate_error_max = nan_aware_max(vr.yaw_rate_error_max, std::abs(er));
        ++vr.plant_samples;
      }
      for (const auto& o : sc.obstacles)
        vr.min_clearance =
            nan_aware_min(vr.min_clearance, std::hypot(v.pose[0] - o.x, v.pose[1] - o.y) - o.r);
      for (std::size_t j = k + 1; j < vs.size(); ++j)
        res.min_vehicle_distance =
            nan_aware_min(res.min_vehicle_distance,
                     std::hypot(v.pose[0] - vs[j]->pose[0], v.pose[1] - vs[j]->pose[1]));
      const double to_ref = std::hypot(v.pose[0] - v.slot[0], v.pose[1] - v.slot[1]);
      if (v.spec.role == "follower") {
        vr.max_formation_error = nan_aware_max(vr.max_formation_error, to_ref);
        v.err_sum2 += to_ref * to_ref;
        ++v.err_n;
      }
      if (!vr.reached) {
        bool at_goal = false;
        if (v.spec.role == "single")
          at_goal =
              std::hypot(v.pose[0] - v.spec.goal[0], v.pose[1] - v.spec.goal[1]) <= sc.goal_radius;
        if (v.spec.role == "leader")
          at_goal = sc.path.speed * t >= sc.path.length &&
                    std::hypot(v.pose[0] - end_x, v.pose[1] - end_y) <= sc.goal_radius;
        if (v.spec.role == "follower") at_goal = leader_at_end && to_ref <= sc.goal_radius;
        if (at_goal) {
          vr.reached = true;
          vr.reach_time = t;
          if (v.spec.role == "single") v.done = true;  // stops at its goal
          if (v.spec.role == "leader") leader_at_end = true;
        }
      }
      if (v.done) continue;
      const std::array<double, 2> w = current_at(sc, t);
      if (sc.plant == "auv3dof") {
        hjb::Auv3dof plant = sc.auv;
        plant.current = w;
        const Auv3dofState s0{v.pose[0], v.pose[1], v.pose[2], v.nu[0], v.nu[1], v.nu[2]};
        std::array<double, 2> tau{v.u, v.r};  // a 6-D table's controls are the forces
        const Auv3dofState x = six ? auv3dof_integrate(plant, s0, tau, sc.dt)
                                   : auv3dof_step(plant, sc.inner, s0, v.u, v.r, sc.dt, &tau);
        v.tu2 += tau[0] * tau[0], v.tr2 += tau[1] * tau[1];
        vr.work += (std::abs(tau[0] * v.nu[0]) + std::abs(tau[1] * v.nu[2])) * sc.dt;
        ++vr.force_samples;
        v.pose = {x[0], x[1], x[2]};
        v.nu = {x[3], x[4], x[5]};
      } else {
        v.pose = rk4_step(v.pose, v.u, v.r, w, sc.dt);
      }
    }
    if (res.all_reached()) break;
  }
  for (std::size_t k = 0; k < vs.size(); ++k) {
    Vehicle& v = *vs[k];
    VehicleResult& vr = res.vehicles[k];
    if (v.err_n) vr.rms_formation_error = std::sqrt(v.err_sum2 / static_cast<double>(v.err_n));
    if (vr.force_samples) {
      vr.thrust_rms = std::sqrt(v.tu2 / static_cast<double>(vr.force_samples));
      vr.moment_rms = std::sqrt(v.tr2 / static_cast<double>(vr.force_samples));
    }
    if (vr.plant_samples) {
      vr.surge_error_rms = std::sqrt(v.du2 / static_cast<double>(vr.plant_samples));
      vr.yaw_rate_error_rms = std::sqrt(v.dr2 / static_cast<double>(vr.plant_samples));
    }
    if (!v.automaton) continue;
    vr.estimated.resize(hjt_automaton_obstacles(v.automaton, nullptr, nullptr, 0));
    hjt_automaton_obstacles(v.automaton, vr.estimated.data(), nullptr,
                            static_cast<uint32_t>(vr.estimated.size()));
    vr.penalties.resize(hjt_automaton_penalties(v.automaton, nullptr, 0));
    hjt_automaton_penalties(v.automaton, vr.penalties.data(),
                            static_cast<uint32_t>(vr.penalties.size()));
  }
  res.steps = latencies.size();
  if (!latencies.empty()) {
    std::sort(latencies.begin(), latencies.end());
    res.step_median_us = latencies[latencies.size() / 2];
    res.step_p99_us = latencies[std::min(latencies.size() - 1, latencies.size() * 99 / 100)];
    res.step_max_us = latencies.back();
  }
  return res;
}

}  // namespace hjtab::sim
