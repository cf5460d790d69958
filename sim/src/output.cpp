// Simulation outputs: CSV files and a JSON summary through AtomicFile, and the matplotlib plot.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/hjt_automaton.h"
#include "hjtab/sim/simulate.hpp"

namespace hjtab::sim {
namespace {

void write_text(const std::filesystem::path& path, const std::string& text) {
  formats::AtomicFile f(path);
  f.write({reinterpret_cast<const unsigned char*>(text.data()), text.size()});
  f.commit();
}

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

}  // namespace

void write_outputs(const Scenario& sc, const Result& r, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::ostringstream tr;
  tr << "time,vehicle,x,y,psi,u,r,mode,ref_x,ref_y,aim_x,aim_y,nu_u,nu_v,nu_r\n";
  for (const auto& s : r.samples)
    tr << fmt("%.4f", s.t) << ',' << r.vehicles[s.vehicle].name << ',' << fmt("%.5f", s.pose[0])
       << ',' << fmt("%.5f", s.pose[1]) << ',' << fmt("%.5f", s.pose[2]) << ',' << fmt("%.4f", s.u)
       << ',' << fmt("%.4f", s.r) << ',' << hjt_mode_name(s.mode) << ',' << fmt("%.5f", s.ref_x)
       << ',' << fmt("%.5f", s.ref_y) << ',' << fmt("%.5f", s.aim_x) << ','
       << fmt("%.5f", s.aim_y) << ',' << fmt("%.5f", s.nu[0]) << ',' << fmt("%.5f", s.nu[1])
       << ',' << fmt("%.5f", s.nu[2]) << '\n';
  write_text(dir / "trajectory.csv", tr.str());
  std::ostringstream ev;
  ev << "time,vehicle,from,to,cause,obstacle,other,margin,gap\n";
  for (const auto& e : r.events)
    ev << fmt("%.3f", e.t) << ',' << r.vehicles[e.vehicle].name << ',' << hjt_mode_name(e.from)
       << ',' << hjt_mode_name(e.to) << ',' << hjt_cause_name(e.cause) << ',' << e.obstacle << ','
       << e.other << ',' << fmt("%.4f", e.margin) << ',' << fmt("%.4f", e.gap) << '\n';
  write_text(dir / "events.csv", ev.str());
  std::ostringstream ob;
  ob << "kind,vehicle,name,x,y,r\n";
  for (const auto& o : sc.obstacles)
    ob << "true,," << o.name << ',' << o.x << ',' << o.y << ',' << o.r << '\n';
  for (const auto& v : r.vehicles) {
    for (std::size_t i = 0; i < v.estimated.size(); ++i)
      ob << "estimated," << v.name << ",E" << i << ',' << v.estimated[i].x << ','
         << v.estimated[i].y << ',' << v.estimated[i].r << '\n';
    for (std::size_t i = 0; i < v.penalties.size(); ++i)
      ob << "penalty," << v.name << ",P" << i << ',' << v.penalties[i].x << ',' << v.penalties[i].y
         << ',' << v.penalties[i].r + sc.safety_distance << '\n';  // the safety circle: d_s outside
  }
  write_text(dir / "obstacles.csv", ob.str());
  std::ostringstream de;
  de << "vehicle,x,y\n";
  for (const auto& v : r.vehicles)
    for (const auto& p : v.detections)
      de << v.name << ',' << fmt("%.4f", p[0]) << ',' << fmt("%.4f", p[1]) << '\n';
  write_text(dir / "detections.csv", de.str());

  nlohmann::json j;
  j["title"] = sc.title;
  j["scenario"] = sc.source.string();
  j["table"] = r.table_path.string();
  j["table_seconds"] = r.table_seconds;
  j["safety_distance"] = sc.safety_distance;
  j["plant"] = sc.plant;
  j["table_model"] = model_name(sc);  // auv3dof: thrust and moment straight to the plant
  j["controller_current"] = sc.controller_current;
  j["all_reached"] = r.all_reached();
  j["collision"] = r.any_collision(sc.vehicle_radius);
  j["step_us"] = {{"median", r.step_median_us},
                  {"p99", r.step_p99_us},
                  {"max", r.step_max_us},
                  {"steps", r.steps}};
  if (r.vehicles.size() > 1) j["min_vehicle_distance"] = r.min_vehicle_distance;
  for (std::size_t k = 0; k < r.vehicles.size(); ++k) {
    const auto& v = r.vehicles[k];
    nlohmann::json x{{"name", v.name},
                     {"role", v.role},
                     {"reached", v.reached},
                     {"reach_time", v.reach_time},
                     {"min_clearance", v.min_clearance},
                     {"controller_errors", v.controller_errors},
                     {"transitions", r.transitions(static_cast<std::uint32_t>(k))}};
    if (sc.ras_steps > 0)
      x["ras"] = {{"steps_per_horizon", sc.ras_steps},
                  {"substeps", v.ras_substeps},
                  {"corrections", v.ras_corrections}};
    if (v.role == "follower") {
      x["max_formation_error"] = v.max_formation_error;
      x["rms_formation_error"] = v.rms_formation_error;
      x["formation_bound"] = sc.formation_bound;
    }
    if (!v.misses.empty()) {  // z* against the pose one horizon later, and the drift planned with
      double sum = 0, top = 0;
      for (const auto& m : v.misses) sum += m.miss, top = std::max(top, m.miss);
      x["prediction_miss"] = {{"mean", sum / static_cast<double>(v.misses.size())},
                              {"max", top},
                              {"plans", v.misses.size()},
                              {"last_drift", v.misses.back().drift}};
    }
    if (v.plant_samples)
      x["inner_loop"] = {{"surge_error_rms", v.surge_error_rms},
                         {"surge_error_max", v.surge_error_max},
                         {"yaw_rate_error_rms", v.yaw_rate_error_rms},
                         {"yaw_rate_error_max", v.yaw_rate_error_max}};
    if (v.force_samples)
      x["forces"] = {{"thrust_rms", v.thrust_rms}, {"moment_rms", v.moment_rms}, {"work", v.work}};
    j["vehicles"].push_back(x);
  }
  write_text(dir / "summary.json", j.dump(2) + "\n");
}

bool plot_outputs(const std::filesystem::path& dir, std::string* why) {
  const std::string script = HJTAB_SIM_PLOT_SCRIPT;
  if (!std::filesystem::exists("/usr/bin/python3")) {
    if (why) *why = "/usr/bin/python3 not found";
    return false;
  }
  if (!std::filesystem::exists(script)) {
    if (why) *why = script + " not found";
    return false;
  }
  // Paths are quoted; the script writes dir/plot.png.
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir.string() + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    if (why) *why = "cannot start /usr/bin/python3";
    return false;
  }
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = pclose(p);
  if (rc != 0 || !std::filesystem::exists(dir / "plot.png")) {
    if (why) *why = "plot script failed: " + out;
    return false;
  }
  return true;
}

}  // namespace hjtab::sim
