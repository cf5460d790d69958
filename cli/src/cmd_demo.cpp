// `hjtab demo [-o DIR]`: the project's main job end to end. Builds the default AUV TableSet
// (examples/auv_currents.toml by value iteration, about a minute on 2 cores), compresses it with a
// verified bound, adds a cloud and times AS-MPC steps on the compressed table, flies the Fig. 5
// scenarios and the Fig. 6 formation, and prints one short summary.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/hjt_controller.h"
#include "hjtab/hjtab.h"
#include "hjtab/nan_aware.hpp"

namespace hjtab::cli {
namespace {

namespace fs = std::filesystem;

struct DemoArgs {
  std::string out = "demo-out";
  std::string examples;  // folder of the shipped scenarios (default: beside the source tree)
  int threads = 2;
};

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Runs this executable with `args`; its output goes to `log` and, on failure, into the error.
// `allowed`: another exit status that is not a failure here (a simulate's failed mission, which
// the summary reports vehicle by vehicle). A failed run ends the demo with the run's own code.
std::string self_run(const std::string& args, const fs::path& log, int allowed = 0) {
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) throw Error(ErrorCode::kIo, "demo: cannot find its own executable (/proc/self/exe)");
  exe[n] = 0;
  const std::string cmd = quote(exe) + " " + args + " > " + quote(log.string()) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  if (rc != 0 && !(WIFEXITED(rc) && WEXITSTATUS(rc) == allowed))
    throw ExitStatus{WIFEXITED(rc) ? WEXITSTATUS(rc) : kExitInternal,
                     "error: demo: `hjtab " + args + "` failed:\n" + s.str()};
  return s.str();
}

fs::path find_examples(const std::string& given) {
  if (!given.empty()) return given;
  for (fs::path p : {fs::path("examples"), fs::path(HJTAB_DEMO_SOURCE_DIR) / "examples"})
    if (fs::exists(p / "auv_currents.toml")) return p;
  throw Error(
      ErrorCode::kIo,
      "demo: examples/auv_currents.toml not found (run from the source tree or pass --examples)");
}

struct Latency {
  double median = 0, p99 = 0;
  std::size_t steps = 0;
};

// AS-MPC steps on random poses in the table's box, 250 per situation in turn.
Latency time_steps(const fs::path& file) {
  hjt_status st;
  std::unique_ptr<hjt_table, void (*)(hjt_table*)> t(hjt_open(file.c_str(), &st), hjt_close);
  if (!t) throw Error(ErrorCode::kFormat, file.string() + ": " + hjt_status_message(st));
  hjt_controller* c = hjt_controller_create(t.get(), nullptr, &st);
  if (!c)
    throw Error(ErrorCode::kFormat, file.string() + ": controller: " + hjt_status_message(st));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.5, 3.5), uy(0.5, 9.5), up(-3.1, 3.1);
  std::vector<double> us;
  for (int k = 0; k < 3000; ++k) {
    // A new situation every 250 steps (the sensed current changed): its first steps decode tiles.
    if (k % 250 == 0)
      hjt_controller_set_situation(c,
                                   static_cast<uint32_t>(k / 250) % hjt_situation_count(t.get()));
    const double s[3] = {ux(rng), uy(rng), up(rng)};
    hjt_asmpc_out out;
    const auto t0 = std::chrono::steady_clock::now();
    hjt_asmpc_step(c, s, &out);
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  hjt_controller_destroy(c);
  std::sort(us.begin(), us.end());
  return {us[us.size() / 2], us[us.size() * 99 / 100], us.size()};
}

void run_demo(const DemoArgs& a) {
  formats::check_output_dir(a.out);  // before the build step
  const fs::path out = a.out, ex = find_examples(a.examples);
  fs::create_directories(out);
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const std::string th = std::to_string(a.threads);

  std::printf("[1/5] hjtab build %s (12 currents, value iteration)\n",
              (ex / "auv_currents.toml").c_str());
  std::fflush(stdout);
  self_run("build " + quote((ex / "auv_currents.toml").string()) + " -o " +
               quote((out / "auv.hjt").string()) + " --threads " + th +
               " -q --set solver_options.scheme=value_iteration" +
               " --set solver_options.tolerance=1e-4",
           out / "build.log");
  std::printf("      %.1f s\n[2/5] hjtab compress --tol 0.01 --relative\n", since());
  std::fflush(stdout);
  const std::string clog =
      self_run("compress " + quote((out / "auv.hjt").string()) + " -o " +
                   quote((out / "auv_z.hjt").string()) + " --tol 0.01 --relative",
               out / "compress.log");
  // The compressor's per-situation lines: measured max error and its tolerance.
  double worst_err = 0, worst_tol = 0, ratio = 0;
  std::istringstream lines(clog);
  for (std::string line; std::getline(lines, line);) {
    unsigned sit;
    char codec[32];
    unsigned long long raw, bytes;
    double r, err, tol;
    if (std::sscanf(line.c_str(), "%u %31s %llu %llu %lf %lf %lf", &sit, codec, &raw, &bytes, &r,
                    &err, &tol) == 7)
      worst_err = nan_aware_max(worst_err, err), worst_tol = nan_aware_max(worst_tol, tol);
    if (line.rfind("total:", 0) == 0) {
      const auto p = line.find("ratio ");
      if (p != std::string::npos) ratio = std::atof(line.c_str() + p + 6);
    }
  }
  std::printf("      %.1f s\n[2b/5] hjtab report (attainable sets, interpolation, compression)\n",
              since());
  std::fflush(stdout);
  self_run("report " + quote((out / "auv.hjt").string()) + " -o " + quote((out / "report").string()) +
               " -q --points 1000 --reference-sequences 5000 --max-refined-nodes 600000",
           out / "report.log");
  std::printf("      %.1f s\n[3/5] hjtab cloud (AS-MPC cloud, Delta 0.5 s) and step timing\n",
              since());
  std::fflush(stdout);
  self_run("cloud " + quote((out / "auv_z.hjt").string()) + " -o " +
               quote((out / "auv_z.hjt").string()) +
               " --model auv_kinematic --horizon 0.5 --levels 3,9",
           out / "cloud.log");
  const Latency lat = time_steps(out / "auv_z.hjt");

  struct Run {
    const char* name;
    const char* file;
  };
  const Run runs[] = {{"fig5", "fig5_obstacles.toml"},
                      {"fig5_unsafe", "fig5_unsafe.toml"},
                      {"fig6", "fig6_formation.toml"},
                      {"fig5_auv3dof", "fig5_auv3dof.toml"}};
  std::printf("      %.1f s\n[4/5] hjtab simulate: fig5, fig5_unsafe, fig6, fig5_auv3dof\n",
              since());
  std::fflush(stdout);
  std::vector<nlohmann::json> sums;
  for (const auto& r : runs) {
    self_run("simulate " + quote((ex / r.file).string()) + " -o " + quote((out / r.name).string()) +
                 " --tables " + quote((out / "tables").string()) + " -q",
             out / (std::string(r.name) + ".log"), kExitGoalNotMet);
    std::ifstream in(out / r.name / "summary.json");
    sums.push_back(nlohmann::json::parse(in));
  }
  std::printf("      %.1f s\n[5/5] summary\n", since());
  std::printf("table   %s: %ju bytes; compressed %s: %ju bytes (values ratio %.2f)\n",
              (out / "auv.hjt").c_str(),
              static_cast<std::uintmax_t>(fs::file_size(out / "auv.hjt")),
              (out / "auv_z.hjt").c_str(),
              static_cast<std::uintmax_t>(fs::file_size(out / "auv_z.hjt")), ratio);
  std::printf(
      "error   max |V - V'| over all nodes %.4g s (bound %.4g s, verified after decoding)\n",
      worst_err, worst_tol);
  std::printf("step    AS-MPC on the compressed table: median %.1f us, p99 %.1f us (%zu steps)\n",
              lat.median, lat.p99, lat.steps);
  bool ok = true;
  for (std::size_t k = 0; k < sums.size(); ++k) {
    const auto& s = sums[k];
    std::printf("%-12s step median %.1f us; plot %s\n", runs[k].name,
                s["step_us"]["median"].get<double>(), (out / runs[k].name / "plot.png").c_str());
    for (const auto& v : s["vehicles"]) {
      const bool reached = v["reached"].get<bool>();
      const bool clear = v["min_clearance"].get<double>() > 0;
      ok = ok && reached && clear;
      std::printf("  %-11s goal reached: %-3s  collision: %-3s  min clearance %.2f m",
                  v["name"].get<std::string>().c_str(), reached ? "yes" : "NO",
                  clear ? "no" : "YES", v["min_clearance"].get<double>());
      if (v.contains("max_formation_error"))
        std::printf("  formation error max %.2f m", v["max_formation_error"].get<double>());
      if (v.contains("inner_loop"))
        std::printf("  inner loop rms |u - u_c| %.3f m/s",
                    v["inner_loop"]["surge_error_rms"].get<double>());
      std::printf("\n");
    }
    if (s["collision"].get<bool>()) ok = false;
  }
  std::printf("demo %s in %.1f s; outputs in %s\n", ok ? "passed" : "FAILED", since(), out.c_str());
  if (!ok)
    throw ExitStatus{kExitGoalNotMet, "demo: a vehicle missed its goal or collided (see above)"};
}

void register_demo(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "demo", "The main job: build, compress, time, simulate Figs. 5-6, summarise");
  auto a = std::make_shared<DemoArgs>();
  cmd->add_option("-o,--out", a->out, "output folder (default demo-out)");
  cmd->add_option("--examples", a->examples,
                  "folder with auv_currents.toml and the fig*.toml scenarios");
  cmd->add_option("--threads", a->threads, "solver threads (default 2)");
  cmd->callback([&action, a] { action = [a] { run_demo(*a); }; });
}

const CommandRegistrar registrar{"demo", register_demo};
}  // namespace

}  // namespace hjtab::cli
