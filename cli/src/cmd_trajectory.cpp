// `hjtab trajectory TABLE --from x0 -o PATH.csv`: the optimal trajectory of a table's model from
// x0 (helperOC's computeOptTraj): control from the table's gradient, held over each step, RK4.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "query_table.hpp"
#include "trajectory_plot.hpp"

namespace hjtab::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct TrajectoryArgs {
  std::string path, from, situation, out, plot;
  double dt = 0.0, t_max = 0.0;
  bool no_plot = false;
};

std::vector<double> parse_state(const std::string& text, std::size_t ndim) {
  std::vector<double> x;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v))
      throw Error(ErrorCode::kInvalidArgument,
                  "--from '" + text + "': '" + item + "' is not a number");
    x.push_back(v);
  }
  if (x.size() != ndim)
    throw Error(ErrorCode::kInvalidArgument, "--from '" + text + "': " + std::to_string(x.size()) +
                                                 " coordinates, the grid has " +
                                                 std::to_string(ndim) + " axes");
  return x;
}

// The table's quantity as a time, where it is one (SL minimum time, level-set time to reach):
// what the default --t-max is taken from. Negative when the table stores no time.
double stored_time(const HjtFile& f, std::uint32_t k, double v) {
  const json set = json::parse(f.set_metadata, nullptr, false);
  const json sit = json::parse(f.situation_metadata[k], nullptr, false);
  if (sit.is_object() && sit.value("stored", std::string()) == "time_to_reach") return v;
  if (sit.is_object() && sit.value("stored", std::string()) == "value" && sit.contains("time"))
    return sit["time"].get<double>();  // a level-set value at horizon T: at most T to go
  if (!set.is_object() || !set.contains("problem") || !set["problem"].is_object()) return -1;
  const json& p = set["problem"];
  if (p.value("kind", std::string("minimum_time")) != "minimum_time") return -1;
  if (p.value("store", std::string("time")) == "kruzkov") return v < 1 ? -std::log1p(-v) : -1;
  return v;
}

// Wraps periodic coordinates into [lo, hi), as the grid stores them.
void wrap(const Grid& g, std::vector<double>& x) {
  for (std::size_t k = 0; k < x.size(); ++k) {
    const Axis& a = g.axis(k);
    if (!a.periodic) continue;
    const double period = a.hi - a.lo;
    x[k] -= period * std::floor((x[k] - a.lo) / period);
  }
}

void run_plot(const std::string& target, const json& data) {
  const fs::path dir =
      fs::temp_directory_path() / ("hjtab-trajectory-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  struct Cleanup {
    fs::path d;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(d, ec);
    }
  } cleanup{dir};
  std::ofstream(dir / "plot.py") << kTrajectoryPlotScript;
  std::ofstream(dir / "trajectory.json") << data.dump();
  const fs::path svg = dir / "trajectory.svg";
  const std::string cmd = "MPLBACKEND=Agg /usr/bin/python3 '" + (dir / "plot.py").string() + "' '" +
                          (dir / "trajectory.json").string() + "' '" + svg.string() + "' 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw Error(ErrorCode::kIo, "trajectory: cannot run /usr/bin/python3");
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) output += buf;
  if (pclose(p) != 0)
    throw Error(ErrorCode::kIo, "trajectory: the plot script failed (--no-plot skips it): " +
                                    output.substr(0, 400));
  std::ifstream in(svg, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  formats::AtomicFile f(target);
  f.write({reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()});
  f.commit();
}

// Value isolines and the target function over the first two axes through x0, for the plot.
json value_slice(const HjtFile& f, const SituationValue& value, const hjb::Policy& policy,
                 const std::vector<double>& x0) {
  const Grid& g = f.grid;
  const std::size_t n = 80;
  json xs = json::array(), ys = json::array(), vs = json::array(), ts = json::array();
  const Axis &ax = g.axis(0), &ay = g.axis(1);
  for (std::size_t i = 0; i < n; ++i) {
    xs.push_back(ax.lo + (ax.hi - ax.lo) * double(i) / double(n - 1));
    ys.push_back(ay.lo + (ay.hi - ay.lo) * double(i) / double(n - 1));
  }
  std::vector<double> p = x0;
  for (std::size_t j = 0; j < n; ++j) {
    json vrow = json::array(), trow = json::array();
    for (std::size_t i = 0; i < n; ++i) {
      p[0] = xs[i];
      p[1] = ys[j];
      vrow.push_back(value.value(p));
      if (policy.target) trow.push_back(policy.target(p));
    }
    vs.push_back(vrow);
    if (policy.target) ts.push_back(trow);
  }
  json s = {{"x", xs}, {"y", ys}, {"values", vs}};
  if (policy.target) s["target"] = ts;
  return s;
}

void run_trajectory(const TrajectoryArgs& a) {
  const HjtFile f(a.path);
  const std::uint32_t k = pick_situations(f, a.situation, false).front();
  const std::size_t d = f.grid.ndim();
  std::vector<double> x = parse_state(a.from, d);
  formats::check_output_path(a.out);
  const std::string plot =
      a.plot.empty() ? fs::path(a.out).replace_extension(".svg").string() : a.plot;
  if (!a.no_plot) formats::check_output_path(plot);
  const SituationValue value(f, k);
  const hjb::Policy policy = situation_policy(f, k);
  const auto V = [&](std::span<const double> y) { return value.value(y); };
  // Reached: inside the target set, or a value <= 0 where the problem has no target function.
  const auto target_fn = [&](std::span<const double> y) {
    return policy.target ? policy.target(y) : V(y);
  };

  const auto feedback = [&](const std::vector<double>& y, std::vector<double>& u,
                            std::vector<double>& w) {
    const std::vector<double> g = hjb::value_gradient(f.grid, V, y);
    u = policy.control(y, g);
    w = policy.disturbance ? policy.disturbance(y, g) : std::vector<double>{};
  };
  const auto rhs = [&](const std::vector<double>& y, const std::vector<double>& u,
                       const std::vector<double>& w, std::vector<double>& dy) {
    dy.assign(d, 0.0);
    policy.dynamics(y, u, w, dy);
  };

  std::vector<double> u, w, k1, k2, k3, k4, y(d);
  feedback(x, u, w);
  double dt = a.dt;
  if (dt <= 0) {  // half a cell per step at the start's speed
    rhs(x, u, w, k1);
    dt = INFINITY;
    for (std::size_t i = 0; i < d; ++i)
      if (std::abs(k1[i]) > 0) dt = std::min(dt, 0.5 * f.grid.axis(i).spacing() / std::abs(k1[i]));
    if (!std::isfinite(dt)) dt = 0.01;
  }
  const double v0 = V(x);
  double t_max = a.t_max;
  if (t_max <= 0) {
    const double t0 = stored_time(f, k, v0);
    if (!(t0 >= 0) || !std::isfinite(t0))
      throw Error(ErrorCode::kInvalidArgument,
                  f.path + ": the table stores no time to reach: give --t-max SECONDS");
    t_max = 2.0 * t0 + 10.0 * dt;  // room for a table that underestimates
  }

  std::string csv = "t";
  for (const Axis& ax : f.grid.axes()) csv += "," + ax.name;
  csv += ",value";
  for (const auto& n : policy.control_names) csv += ",u_" + n;
  for (const auto& n : policy.disturbance_names) csv += ",d_" + n;
  csv += "\n";
  json path = json::array();
  char buf[40];
  const auto row = [&](double t, double v) {
    std::snprintf(buf, sizeof buf, "%.10g", t);
    csv += buf;
    json p = json::array({t});
    for (double c : x) std::snprintf(buf, sizeof buf, ",%.10g", c), csv += buf, p.push_back(c);
    std::snprintf(buf, sizeof buf, ",%.10g", v);
    csv += buf;
    for (double c : u) std::snprintf(buf, sizeof buf, ",%.10g", c), csv += buf;
    for (double c : w) std::snprintf(buf, sizeof buf, ",%.10g", c), csv += buf;
    csv += "\n";
    path.push_back(p);
  };

  double t = 0.0, phi = target_fn(x), reached_at = -1.0;
  std::size_t steps = 0;
  row(t, v0);
  const std::size_t max_steps = static_cast<std::size_t>(std::ceil(t_max / dt - 1e-9));
  if (phi <= 0) reached_at = 0.0;
  while (reached_at < 0 && steps < max_steps) {
    const auto add = [&](const std::vector<double>& kk, double s) {
      for (std::size_t i = 0; i < d; ++i) y[i] = x[i] + s * kk[i];
    };
    rhs(x, u, w, k1);  // the control (and disturbance) held over the step: sampled feedback
    add(k1, 0.5 * dt);
    rhs(y, u, w, k2);
    add(k2, 0.5 * dt);
    rhs(y, u, w, k3);
    add(k3, dt);
    rhs(y, u, w, k4);
    for (std::size_t i = 0; i < d; ++i) x[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    wrap(f.grid, x);
    ++steps;
    const double phi_new = target_fn(x);
    // The crossing of the target's boundary, linear in the target function within the step.
    if (phi_new <= 0) reached_at = t + dt * phi / (phi - phi_new);
    t += dt;
    phi = phi_new;
    feedback(x, u, w);
    row(t, V(x));
  }

  formats::AtomicFile out(a.out);
  out.write({reinterpret_cast<const unsigned char*>(csv.data()), csv.size()});
  out.commit();
  const std::string wrote = "wrote " + a.out + (a.no_plot ? "" : " and " + plot);
  char line[400];
  if (reached_at >= 0)
    std::snprintf(line, sizeof line,
                  "reached the target at t = %.6g s (%zu steps of dt = %g s, RK4); the table's "
                  "value at the start: %.6g",
                  reached_at, steps, dt, v0);
  else
    std::snprintf(line, sizeof line,
                  "stopped at the time limit t = %.6g s (--t-max) before the target: %zu steps of "
                  "dt = %g s, target function %.4g and value %.6g at the end",
                  t, steps, dt, phi, V(x));
  if (!a.no_plot) {
    json data = {
        {"path", path}, {"axes", json::array()}, {"title", std::string(line).substr(0, 120)}};
    for (const Axis& ax : f.grid.axes()) data["axes"].push_back(ax.name);
    if (d >= 2) {
      const std::vector<double> first = path[0].get<std::vector<double>>();
      data["slice"] = value_slice(f, value, policy, {first.begin() + 1, first.end()});
    }
    run_plot(plot, data);
  }
  if (reached_at < 0) throw ExitStatus{kExitGoalNotMet, "trajectory: " + std::string(line) + "; " + wrote};
  std::fprintf(stderr, "hjtab: trajectory: %s; %s\n", line, wrote.c_str());
}

void register_trajectory(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "trajectory",
      "Integrate the optimal trajectory of a table's model from a state to CSV and an SVG plot");
  auto a = std::make_shared<TrajectoryArgs>();
  cmd->add_option("TABLE", a->path, "a .hjt file written by hjtab build")->required();
  cmd->add_option("--from", a->from, "start state x0, comma-separated, one value per axis")
      ->required();
  cmd->add_option("--situation", a->situation,
                  "situation index (0-based) or name=value,...; required when the file holds "
                  "several");
  cmd->add_option("--dt", a->dt, "step [s] (default: half a cell at the start's speed)");
  cmd->add_option("--t-max", a->t_max,
                  "time limit [s] (default: twice the table's time to reach at x0, + 10 steps); "
                  "stopping there before the target exits 5, the CSV written");
  cmd->add_option("-o,--output", a->out, "CSV of t, state, value, controls per step")->required();
  cmd->add_option("--plot", a->plot, "SVG plot (default: the CSV path with .svg)");
  cmd->add_flag("--no-plot", a->no_plot, "write the CSV only (no python needed)");
  cmd->callback([&action, a] { action = [a] { run_trajectory(*a); }; });
}

const CommandRegistrar registrar{"trajectory", register_trajectory};

}  // namespace
}  // namespace hjtab::cli
