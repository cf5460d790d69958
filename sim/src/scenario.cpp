// Scenario TOML parsing: every field optional except [table] and the vehicles; unknown roles,
// bad sizes and out-of-range numbers are errors naming the file and field.
#include "hjtab/sim/scenario.hpp"

#include <toml++/toml.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hjtab/error.hpp"
#include "hjtab/hjb/model_params.hpp"
#include "hjtab/hjb/toml_limits.hpp"

namespace hjtab::sim {
namespace {

[[noreturn]] void fail(const std::filesystem::path& src, const std::string& field,
                       const std::string& what) {
  throw Error(ErrorCode::kInvalidSpec, src.string() + ": " + field + ": " + what);
}

void get(const toml::table& t, const char* key, double& out, const std::filesystem::path& src,
         const std::string& where) {
  if (auto n = t[key]) {
    auto v = n.value<double>();
    if (!v) fail(src, where + key, "expected a number");
    out = *v;
  }
}

template <std::size_t N>
void get_array(const toml::table& t, const char* key, std::array<double, N>& out,
               const std::filesystem::path& src, const std::string& where) {
  auto n = t[key];
  if (!n) return;
  const toml::array* a = n.as_array();
  if (!a || a->size() != N)
    fail(src, where + key, "expected an array of " + std::to_string(N) + " numbers");
  for (std::size_t i = 0; i < N; ++i) {
    auto v = (*a)[i].value<double>();
    if (!v) fail(src, where + key, "expected numbers");
    out[i] = *v;
  }
}

const toml::table& sub(const toml::table& root, const char* key) {
  static const toml::table kEmpty;
  const toml::table* t = root[key].as_table();
  return t ? *t : kEmpty;
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::filesystem::path& source) {
  toml::table root;
  hjb::check_toml_depth(text, source.string());
  try {
    root = toml::parse(text, source.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source.string() << ":" << e.source().begin.line << ": " << e.description();
    throw Error(ErrorCode::kInvalidSpec, s.str());
  }
  Scenario sc;
  sc.source = source;
  sc.title = root["title"].value_or(std::string(source.stem().string()));
  const toml::table* table = root["table"].as_table();
  if (!table)
    fail(source, "[table]", "missing: a build spec (docs/spec.md) for the vehicles' table");
  std::ostringstream spec;
  spec << *table;
  sc.table_toml = spec.str();
  const toml::table& model = sub(*table, "model");
  sc.model = model["name"].value_or(std::string("unicycle"));
  if (sc.model == "unicycle") {
    sc.umin = model["vmin"].value_or(0.0), sc.umax = model["vmax"].value_or(1.0);
    sc.rmax = model["wmax"].value_or(1.0);
  } else if (sc.model == "auv_kinematic") {
    sc.umin = model["umin"].value_or(0.0), sc.umax = model["umax"].value_or(1.5);
    sc.rmax = model["rmax"].value_or(0.5);
  } else {
    fail(source, "table.model.name",
         "'" + sc.model + "' is not simulated (unicycle, auv_kinematic)");
  }
  const toml::table& sim = sub(root, "simulation");
  sc.frame = sim["frame"].value_or(std::string("absolute"));
  if (sc.frame != "absolute" && sc.frame != "relative")
    fail(source, "simulation.frame", "'" + sc.frame + "' (expected absolute or relative)");
  get(sim, "duration", sc.duration, source, "simulation.");
  get(sim, "dt", sc.dt, source, "simulation.");
  get(sim, "goal_radius", sc.goal_radius, source, "simulation.");
  get(sim, "vehicle_radius", sc.vehicle_radius, source, "simulation.");
  get(sim, "formation_bound", sc.formation_bound, source, "simulation.");
  get(sim, "formation_min_speed", sc.formation_min_speed, source, "simulation.");
  get(sim, "formation_turn_rate", sc.formation_turn_rate, source, "simulation.");
  if (!(sc.formation_min_speed >= 0 && sc.formation_turn_rate > 0))
    fail(source, "simulation.formation_turn_rate",
         "expected formation_min_speed >= 0 and formation_turn_rate > 0");
  get(sim, "lookahead", sc.lookahead, source, "simulation.");
  get(sim, "detour_clearance", sc.detour_clearance, source, "simulation.");
  if (!(sc.dt > 0 && sc.duration > sc.dt))
    fail(source, "simulation.dt", "expected 0 < dt < duration");

  sc.plant = sim["plant"].value_or(std::string("kinematic"));
  if (sc.plant != "kinematic" && sc.plant != "auv3dof")
    fail(source, "simulation.plant", "'" + sc.plant + "' (expected kinematic or auv3dof)");
  if (const toml::table* p = root["plant"].as_table()) {
    if (sc.plant != "auv3dof")
      fail(source, "[plant]", "coefficients for simulation.plant = \"auv3dof\" only");
    toml::table coeffs = *p;
    get(*p, "surge_gain", sc.inner.surge_gain, source, "plant.");
    get(*p, "yaw_gain", sc.inner.yaw_gain, source, "plant.");
    if (!(sc.inner.surge_gain > 0 && sc.inner.yaw_gain > 0))
      fail(source, "plant.surge_gain", "expected surge_gain and yaw_gain > 0");
    if (p->contains("current"))
      fail(source, "plant.current", "the current is set in [disturbance]");
    coeffs.erase("surge_gain");
    coeffs.erase("yaw_gain");
    std::ostringstream js;
    js << toml::json_formatter{coeffs};
    nlohmann::json j = nlohmann::json::parse(js.str());
    j["name"] = "auv3dof";
    sc.auv = std::get<hjb::Auv3dof>(hjb::model_from_json(j, source.string() + " [plant]"));
  }
  const toml::table& c = sub(root, "controller");
  get(c, "horizon", sc.horizon, source, "controller.");
  get(c, "penalty_weight", sc.penalty_weight, source, "controller.");
  get(c, "penalty_distance", sc.penalty_distance, source, "controller.");
  if (const toml::array* lv = c["levels"].as_array()) {
    sc.levels.clear();
    for (const auto& v : *lv) sc.levels.push_back(static_cast<std::size_t>(v.value_or(0)));
    if (sc.levels.size() != 2 || sc.levels[0] < 2 || sc.levels[1] < 2)
      fail(source, "controller.levels", "expected two levels >= 2 (speed, turn rate)");
  }
  if (!(sc.horizon >= sc.dt)) fail(source, "controller.horizon", "expected >= simulation.dt");

  const toml::table& a = sub(root, "automaton");
  get(a, "delta_max_deg", sc.delta_max_deg, source, "automaton.");
  get(a, "safety_distance", sc.safety_distance, source, "automaton.");
  get(a, "association_gap", sc.association_gap, source, "automaton.");
  get(a, "clear_distance", sc.clear_distance, source, "automaton.");
  const toml::table& s = sub(root, "range_finder");
  get(s, "max_range", sc.max_range, source, "range_finder.");
  get(s, "rate_deg", sc.rate_deg, source, "range_finder.");
  get(s, "noise", sc.range_noise, source, "range_finder.");
  if (!(sc.delta_max_deg > 0 && sc.delta_max_deg <= 180))
    fail(source, "automaton.delta_max_deg", "expected in (0, 180]");
  const toml::table& d = sub(root, "disturbance");
  get_array(d, "current", sc.current, source, "disturbance.");
  sc.auv.current = sc.current;
  get(d, "position_noise", sc.position_noise, source, "disturbance.");
  get(d, "heading_noise", sc.heading_noise, source, "disturbance.");
  sc.seed = static_cast<std::uint64_t>(d["seed"].value_or(1));

  if (const toml::table* p = root["path"].as_table()) {
    sc.path.enabled = true;
    get_array(*p, "origin", sc.path.origin, source, "path.");
    get(*p, "direction", sc.path.direction, source, "path.");
    get(*p, "speed", sc.path.speed, source, "path.");
    get(*p, "amplitude", sc.path.amplitude, source, "path.");
    get(*p, "wavelength", sc.path.wavelength, source, "path.");
    get(*p, "length", sc.path.length, source, "path.");
    if (!(sc.path.speed > 0 && sc.path.wavelength > 0 && sc.path.length > 0))
      fail(source, "path", "expected speed, wavelength and length > 0");
  }
  if (const toml::array* obs = root["obstacles"].as_array()) {
    for (std::size_t i = 0; i < obs->size(); ++i) {
      const toml::table* t = (*obs)[i].as_table();
      const std::string where = "obstacles[" + std::to_string(i) + "].";
      if (!t) fail(source, where, "expected a table");
      TrueObstacle o;
      o.name = (*t)["name"].value_or("O" + std::to_string(i + 1));
      std::array<double, 2> ctr{0, 0};
      get_array(*t, "center", ctr, source, where);
      o.x = ctr[0], o.y = ctr[1];
      get(*t, "radius", o.r, source, where);
      if (!(o.r > 0)) fail(source, where + "radius", "expected > 0");
      sc.obstacles.push_back(o);
    }
  }
  const toml::array* vs = root["vehicles"].as_array();
  if (!vs || vs->empty()) fail(source, "[[vehicles]]", "missing: at least one vehicle");
  int leaders = 0;
  for (std::size_t i = 0; i < vs->size(); ++i) {
    const toml::table* t = (*vs)[i].as_table();
    const std::string where = "vehicles[" + std::to_string(i) + "].";
    if (!t) fail(source, where, "expected a table");
    VehicleSpec v;
    v.name = (*t)["name"].value_or("v" + std::to_string(i + 1));
    v.role = (*t)["role"].value_or(std::string("single"));
    get_array(*t, "start", v.start, source, where);
    get_array(*t, "goal", v.goal, source, where);
    get_array(*t, "offset", v.offset, source, where);
    if (v.role == "leader")
      ++leaders;
    else if (v.role != "single" && v.role != "follower")
      fail(source, where + "role", "'" + v.role + "' (expected single, leader or follower)");
    if (v.role == "leader" && !sc.path.enabled)
      fail(source, where + "role", "a leader needs [path]");
    sc.vehicles.push_back(v);
  }
  for (const auto& v : sc.vehicles)
    if (v.role == "follower" && leaders != 1)
      fail(source, "[[vehicles]]",
           "followers need exactly one leader, found " + std::to_string(leaders));
  if (leaders > 0 && sc.frame != "relative")
    fail(source, "simulation.frame", "a leader tracks a moving reference: expected relative");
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
