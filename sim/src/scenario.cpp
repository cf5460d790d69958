// Scenario TOML parsing with hjb's strict field reader: every table and key is known, typed and
// range-checked, and errors name the file, the field, the value found and what is allowed. The
// model of [table] and the auv3dof plant's coefficients are read by hjb's own model reader.
#include "hjtab/sim/scenario.hpp"

#include <toml++/toml.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "hjtab/error.hpp"
#include "hjtab/hjb/spec_fields.hpp"
#include "hjtab/hjb/toml_limits.hpp"

namespace hjtab::sim {
namespace {

using hjb::Fields;

// At most this many plant steps (duration / dt): every step stores one sample per vehicle.
constexpr double kMaxSteps = 1e6;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A table's reader; an absent table reads as empty, so every field takes its default.
Fields section(const toml::table* t, const std::string& path, const std::string& source) {
  static const toml::table kEmpty;
  return Fields(t ? *t : kEmpty, path, source);
}

template <std::size_t N>
std::array<double, N> point(Fields& f, const std::string& key, const std::array<double, N>& def) {
  const auto v = f.numbers(key, std::vector<double>(def.begin(), def.end()), N);
  std::array<double, N> out{};
  std::copy(v.begin(), v.end(), out.begin());
  return out;
}
template <std::size_t N>
std::array<double, N> required_point(Fields& f, const std::string& key, const char* what) {
  if (!f.has(key)) f.fail(key, "nothing", std::string(what) + " (this field is required)");
  return point<N>(f, key, {});
}

// The model the vehicles' table is built for: hjb reads and checks its parameters.
void read_table(const toml::table* table, Scenario& sc, const std::string& src) {
  std::ostringstream spec;
  spec << *table;
  sc.table_toml = spec.str();
  Fields t(*table, "table", src);  // the rest of [table] is a build spec: plan_build checks it
  const toml::table* model = t.table("model");
  if (!model) t.fail("model", "nothing", "a [table.model] table: unicycle, auv_kinematic or auv3dof");
  Fields m(*model, "table.model", src);
  const std::vector<std::string> flown{"unicycle", "auv_kinematic", "auv3dof"};
  if (!m.has("name")) m.fail("name", "nothing", "\"unicycle\", \"auv_kinematic\" or \"auv3dof\"");
  sc.model = hjb::read_any_model(m, flown[m.choice("name", flown, 0)]);
  m.finish();
}

void read_simulation(Fields f, Scenario& sc) {
  sc.plant = f.choice("plant", {"kinematic", "auv3dof"}, 0) ? "auv3dof" : "kinematic";
  sc.frame = f.choice("frame", {"absolute", "relative"}, 0) ? "relative" : "absolute";
  sc.duration = f.number("duration", sc.duration, 0, INFINITY, true);
  sc.dt = f.number("dt", sc.dt, 0, INFINITY, true);
  if (!(sc.dt < sc.duration))
    f.fail("dt", num(sc.dt), "0 < dt < duration (" + num(sc.duration) + ")");
  if (sc.duration / sc.dt > kMaxSteps)
    f.fail("duration", num(sc.duration),
           "at most 1e6 steps of dt (" + num(sc.dt) + " s): every step is stored");
  sc.goal_radius = f.number("goal_radius", sc.goal_radius, 0, INFINITY, true);
  sc.vehicle_radius = f.number("vehicle_radius", sc.vehicle_radius, 0);
  sc.formation_bound = f.number("formation_bound", sc.formation_bound, 0, INFINITY, true);
  sc.formation_min_speed = f.number("formation_min_speed", sc.formation_min_speed, 0);
  sc.formation_turn_rate =
      f.number("formation_turn_rate", sc.formation_turn_rate, 0, INFINITY, true);
  sc.lookahead = f.number("lookahead", sc.lookahead, 0, INFINITY, true);
  sc.detour_clearance = f.number("detour_clearance", sc.detour_clearance, 0, INFINITY, true);
  f.finish();
}

// [plant]: the auv3dof coefficients through hjb's model reader (REMUS-100 defaults) and the
// inner loop's gains; the current comes from [disturbance].
void read_plant(const Fields& top, const toml::table* p, Scenario& sc) {
  if (p && sc.plant != "auv3dof")
    top.fail("plant", "a [plant] table",
             "none: its coefficients are for simulation.plant = \"auv3dof\" only");
  if (sc.plant != "auv3dof") return;
  Fields f = section(p, "plant", top.source());
  sc.inner.surge_gain = f.number("surge_gain", sc.inner.surge_gain, 0, INFINITY, true);
  sc.inner.yaw_gain = f.number("yaw_gain", sc.inner.yaw_gain, 0, INFINITY, true);
  for (const char* k : {"current", "current_speed", "current_direction"})
    if (f.has(k))
      f.fail(k, Fields::show(*f.node(k)), "nothing here: the current is set in [disturbance]");
  sc.auv = std::get<hjb::Auv3dof>(hjb::read_any_model(f, "auv3dof"));
  f.finish();
}

void read_controller(Fields f, Scenario& sc) {
  sc.horizon = f.number("horizon", sc.horizon, 0, INFINITY, true);
  if (!(sc.horizon >= sc.dt))
    f.fail("horizon", num(sc.horizon), "a horizon >= simulation.dt (" + num(sc.dt) + ")");
  sc.penalty_weight = f.number("penalty_weight", sc.penalty_weight, 0);
  sc.penalty_distance = f.number("penalty_distance", sc.penalty_distance, 0);
  if (const toml::array* lv = f.array("levels")) {
    const std::string what = "two integers >= 2 (levels of speed, turn rate)";
    if (lv->size() != 2) f.fail("levels", Fields::show(*f.node("levels")), what);
    sc.levels.clear();
    for (const auto& e : *lv) {
      const auto v = e.value<std::int64_t>();
      if (!e.is_integer() || !v || *v < 2) f.fail("levels", Fields::show(*f.node("levels")), what);
      sc.levels.push_back(static_cast<std::size_t>(*v));
    }
  }
  const std::vector<std::string> currents{"table", "measured", "estimated"};
  sc.controller_current = currents[f.choice("current", currents, 0)];
  if (f.has("estimator_gain") && sc.controller_current != "estimated")
    f.fail("estimator_gain", Fields::show(*f.node("estimator_gain")),
           "none: the gain is for controller.current = \"estimated\" only");
  sc.estimator_gain = f.number("estimator_gain", sc.estimator_gain, 0, 1, true);
  const std::vector<std::string> situations{"nearest", "interpolated"};
  sc.situation = situations[f.choice("situation", situations, 0)];
  sc.ras_steps = f.count("ras_steps", 0);
  if (sc.ras_steps > 64) f.fail("ras_steps", std::to_string(sc.ras_steps), "an integer 0..64");
  const auto per_horizon = static_cast<std::int64_t>(std::llround(sc.horizon / sc.dt));
  if (sc.ras_steps > 0 && per_horizon % static_cast<std::int64_t>(sc.ras_steps) != 0)
    f.fail("ras_steps", std::to_string(sc.ras_steps),
           "a divisor of horizon / simulation.dt (" + std::to_string(per_horizon) +
               " plant steps per horizon)");
  if (f.has("ras_dead_band") && sc.ras_steps == 0)
    f.fail("ras_dead_band", Fields::show(*f.node("ras_dead_band")),
           "none: the dead band is for controller.ras_steps > 0 only");
  sc.ras_dead_band = f.number("ras_dead_band", -1.0, 0.0);
  f.finish();
}

// current_schedule = [ {t = 0, current = [wx, wy]}, ...]: from t = 0, times increasing.
void read_schedule(Fields& d, Scenario& sc) {
  const toml::array* a = d.array("current_schedule");
  if (!a) return;
  if (d.has("current"))
    d.fail("current_schedule", "both current and current_schedule",
           "one of them (the schedule's first entry is the current at t = 0)");
  if (a->empty()) d.fail("current_schedule", "[]", "at least one {t, current} entry");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string at = "current_schedule[" + std::to_string(i) + "]";
    const toml::table* t = a->get(i)->as_table();
    if (!t) d.fail(at, Fields::show(*a->get(i)), "a table {t = seconds, current = [wx, wy]}");
    Fields f(*t, d.field(at), d.source());
    CurrentChange c;
    c.t = f.required_number("t", 0);
    if (sc.current_schedule.empty() && c.t != 0)
      f.fail("t", num(c.t), "0: the schedule's first entry is the current from the start");
    if (!sc.current_schedule.empty() && !(c.t > sc.current_schedule.back().t))
      f.fail("t", num(c.t),
             "a time after the previous entry's (" + num(sc.current_schedule.back().t) + " s)");
    c.current = required_point<2>(f, "current", "[wx, wy] in m/s");
    f.finish();
    sc.current_schedule.push_back(c);
  }
  sc.current = sc.current_schedule[0].current;
}

void read_sensing(Fields a, Fields r, Fields d, Scenario& sc) {
  sc.delta_max_deg = a.number("delta_max_deg", sc.delta_max_deg, 0, 180, true);
  sc.safety_distance = a.number("safety_distance", sc.safety_distance, 0);
  sc.association_gap = a.number("association_gap", sc.association_gap, 0, INFINITY, true);
  sc.clear_distance = a.number("clear_distance", sc.clear_distance, 0, INFINITY, true);
  a.finish();
  sc.max_range = r.number("max_range", sc.max_range, 0, INFINITY, true);
  sc.rate_deg = r.number("rate_deg", sc.rate_deg, 0, INFINITY, true);
  sc.range_noise = r.number("noise", sc.range_noise, 0);
  r.finish();
  sc.current = point<2>(d, "current", sc.current);
  read_schedule(d, sc);
  sc.auv.current = sc.current;
  sc.position_noise = d.number("position_noise", sc.position_noise, 0);
  sc.heading_noise = d.number("heading_noise", sc.heading_noise, 0);
  sc.seed = d.count("seed", sc.seed, 0);
  d.finish();
}

void read_path(const toml::table* p, Scenario& sc, const std::string& src) {
  if (!p) return;
  Fields f(*p, "path", src);
  SinusoidPath& s = sc.path;
  s.enabled = true;
  s.origin = point<2>(f, "origin", s.origin);
  s.direction = f.number("direction", s.direction);
  s.speed = f.number("speed", s.speed, 0, INFINITY, true);
  s.amplitude = f.number("amplitude", s.amplitude);
  s.wavelength = f.number("wavelength", s.wavelength, 0, INFINITY, true);
  s.length = f.number("length", s.length, 0, INFINITY, true);
  f.finish();
}

// Each element of an array of tables, read by `fn(fields, index)`.
template <class Fn>
void each_table(Fields& top, const toml::array* a, const std::string& key, Fn&& fn) {
  if (!a) return;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string at = key + "[" + std::to_string(i) + "]";
    const toml::table* t = a->get(i)->as_table();
    if (!t) top.fail(at, Fields::show(*a->get(i)), "a table");
    Fields f(*t, at, top.source());
    fn(f, i);
    f.finish();
  }
}

void read_obstacles(Fields& top, const toml::array* obs, Scenario& sc) {
  each_table(top, obs, "obstacles", [&](Fields& f, std::size_t i) {
    TrueObstacle o;
    o.name = f.string("name", "O" + std::to_string(i + 1));
    const auto c = required_point<2>(f, "center", "[x, y]");
    o.x = c[0], o.y = c[1];
    o.r = f.required_number("radius", 0, INFINITY, true);
    sc.obstacles.push_back(o);
  });
}

void read_vehicles(Fields& top, const toml::array* vs, Scenario& sc) {
  if (!vs || vs->empty()) top.fail("vehicles", "nothing", "at least one [[vehicles]] table");
  int leaders = 0;
  const std::vector<std::string> roles{"single", "leader", "follower"};
  each_table(top, vs, "vehicles", [&](Fields& f, std::size_t i) {
    VehicleSpec v;
    v.name = f.string("name", "v" + std::to_string(i + 1));
    v.role = roles[f.choice("role", roles, 0)];
    v.start = required_point<3>(f, "start", "[x, y, psi]");
    if (v.role == "single")
      v.goal = required_point<2>(f, "goal", "[x, y]: a single vehicle's goal");
    else if (f.has("goal"))
      f.fail("goal", Fields::show(*f.node("goal")),
             "none for a " + v.role + " (only role = \"single\" has a goal)");
    if (v.role == "follower")
      v.offset = required_point<2>(f, "offset", "[ahead, left] of the leader: a follower's slot");
    else if (f.has("offset"))
      f.fail("offset", Fields::show(*f.node("offset")),
             "none for a " + v.role + " (only role = \"follower\" has an offset)");
    if (v.role == "leader") {
      ++leaders;
      if (!sc.path.enabled)
        f.fail("role", "\"leader\"", "a leader with a [path] to follow (none given)");
    }
    sc.vehicles.push_back(v);
  });
  for (const auto& v : sc.vehicles)
    if (v.role == "follower" && leaders != 1)
      top.fail("vehicles", std::to_string(leaders) + " leaders",
               "exactly one leader for the followers");
  if (leaders > 0 && sc.frame != "relative")
    top.fail("simulation.frame", "\"" + sc.frame + "\"",
             "\"relative\": a leader tracks a moving reference");
}

}  // namespace

std::string model_name(const Scenario& sc) {
  return std::visit([](const auto& m) { return std::string(m.kName); }, sc.model);
}

Scenario parse_scenario(const std::string& text, const std::filesystem::path& source) {
  const std::string src = source.string();
  toml::table root;
  hjb::check_toml_depth(text, src);
  try {
    root = toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << src << ":" << e.source().begin.line << ": " << e.description();
    throw Error(ErrorCode::kInvalidSpec, s.str());
  }
  Scenario sc;
  sc.source = source;
  // Every top-level key is asked for first, so a misspelt table is the first error reported.
  Fields top(root, "", src);
  sc.title = top.string("title", source.stem().string());
  const toml::table* table = top.table("table");
  const toml::table* simulation = top.table("simulation");
  const toml::table* plant = top.table("plant");
  const toml::table* controller = top.table("controller");
  const toml::table* automaton = top.table("automaton");
  const toml::table* range_finder = top.table("range_finder");
  const toml::table* disturbance = top.table("disturbance");
  const toml::table* path = top.table("path");
  const toml::array* obstacles = top.array("obstacles");
  const toml::array* vehicles = top.array("vehicles");
  top.finish();
  if (!table)
    top.fail("table", "nothing", "a [table] build spec (docs/spec.md) for the vehicles' table");
  read_table(table, sc, src);
  read_simulation(section(simulation, "simulation", src), sc);
  read_plant(top, plant, sc);
  read_controller(section(controller, "controller", src), sc);
  read_sensing(section(automaton, "automaton", src), section(range_finder, "range_finder", src),
               section(disturbance, "disturbance", src), sc);
  read_path(path, sc, src);
  read_obstacles(top, obstacles, sc);
  read_vehicles(top, vehicles, sc);
  return sc;
}

Scenario load_scenario(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path.string() + ": cannot read the scenario file");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_scenario(s.str(), path);
}

}  // namespace hjtab::sim
