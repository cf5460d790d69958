// `hjtab simulate SCENARIO.toml -o DIR`: solves the scenario's table (cached in DIR or --tables),
// flies the closed loop and writes trajectory.csv, events.csv, obstacles.csv, summary.json,
// plot.png. Exit status: 0 every mission accomplished, 5 (kExitGoalNotMet) a vehicle collided or
// missed its goal (outputs still written), an error its class's code (exit_codes.hpp).
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/sim/simulate.hpp"

namespace hjtab::cli {
namespace {

struct SimulateArgs {
  std::string scenario, out = "sim-out", tables, table;
  bool no_plot = false, quiet = false;
};

void print_result(const sim::Scenario& sc, const sim::Result& r) {
  std::printf("%s\n", sc.title.c_str());
  for (std::size_t k = 0; k < r.vehicles.size(); ++k) {
    const auto& v = r.vehicles[k];
    std::printf("  %-10s %-8s reached %-3s", v.name.c_str(), v.role.c_str(),
                v.reached ? "yes" : "no");
    if (v.reached) std::printf(" at %6.2f s", v.reach_time);
    if (sc.obstacles.empty())
      std::printf("  no obstacles");
    else
      std::printf("  min clearance %.3f m (d_s %.2f)", v.min_clearance, sc.safety_distance);
    if (v.role == "follower")
      std::printf("  formation error max %.3f m rms %.3f m (bound %.2f)", v.max_formation_error,
                  v.rms_formation_error, sc.formation_bound);
    if (v.plant_samples)
      std::printf("  inner loop |u - u_c| rms %.3f m/s, |r - r_c| rms %.3f rad/s",
                  v.surge_error_rms, v.yaw_rate_error_rms);
    std::printf("\n");
    if (v.role != "follower")
      std::printf("    %s\n", r.transitions(static_cast<std::uint32_t>(k)).c_str());
  }
  std::printf(
      "  collision: %s   AS-MPC step: median %.1f us, p99 %.1f us, max %.1f us over %zu steps\n",
      r.any_collision(sc.vehicle_radius) ? "YES" : "no", r.step_median_us, r.step_p99_us,
      r.step_max_us, r.steps);
}

void run_simulate(const SimulateArgs& a) {
  formats::check_output_dir(a.out);  // before simulating
  const sim::Scenario sc = sim::load_scenario(a.scenario);
  sim::SimOptions o;
  o.table_dir = a.tables.empty() ? std::filesystem::path(a.out) : std::filesystem::path(a.tables);
  o.table = a.table;
  o.quiet = a.quiet;
  const sim::Result r = sim::simulate(sc, o);
  sim::write_outputs(sc, r, a.out);
  std::string why;
  if (!a.no_plot && !sim::plot_outputs(a.out, &why))
    std::fprintf(stderr, "hjtab simulate: no plot: %s\n", why.c_str());
  if (!a.quiet) print_result(sc, r);
  std::printf("wrote %s/{trajectory.csv,events.csv,obstacles.csv,detections.csv,summary.json%s}\n",
              a.out.c_str(), a.no_plot ? "" : ",plot.png");
  if (r.mission_failed(sc.vehicle_radius)) {
    std::fprintf(stderr, "hjtab simulate: mission failed: %s (exit %d)\n",
                 !r.all_reached() && r.any_collision(sc.vehicle_radius)
                     ? "a goal missed and a collision"
                 : r.all_reached() ? "a collision"
                                   : "a goal missed",
                 kExitGoalNotMet);
    throw ExitStatus{kExitGoalNotMet, ""};  // a result, not an error: the line above says why
  }
}

void register_simulate(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("simulate", "Fly a closed-loop scenario (docs/simulation.md)");
  cmd->footer(
      "Exit status: 0 when every vehicle reached its goal without a collision; 5 when a vehicle\n"
      "collided or missed its goal (the outputs and summary.json are still written); on an\n"
      "error the code of its class (hjtab --help): 3 a bad scenario field or a --table that\n"
      "does not fit the scenario, 4 I/O.");
  auto a = std::make_shared<SimulateArgs>();
  cmd->add_option("SCENARIO", a->scenario, "a scenario .toml (examples/fig5_obstacles.toml)")
      ->required();
  cmd->add_option("-o,--out", a->out, "output folder (default sim-out)");
  cmd->add_option("--tables", a->tables,
                  "folder where solved tables are cached (default: the output folder)");
  cmd->add_option("--table", a->table,
                  "fly this .hjt (with a CLOUD section) instead of solving [table]; refused unless "
                  "its model, axes, units and cloud are the scenario's");
  cmd->add_flag("--no-plot", a->no_plot, "skip plot.png");
  cmd->add_flag("-q,--quiet", a->quiet, "no summary");
  cmd->callback([&action, a] { action = [a] { run_simulate(*a); }; });
}

const CommandRegistrar registrar{"simulate", register_simulate};
}  // namespace

}  // namespace hjtab::cli
