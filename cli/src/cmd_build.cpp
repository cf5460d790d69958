// `hjtab build SPEC.toml -o OUT.hjt`: solves every typified situation of a spec and writes one
// TableSet. Each finished situation is kept in OUT.hjt.parts/ so `--resume` loses nothing.
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/spec.hpp"

namespace hjtab::cli {
namespace {

namespace fs = std::filesystem;

struct BuildArgs {
  std::string spec, out;
  std::vector<std::string> overrides;
  int threads = 0;
  bool resume = false;
  bool quiet = false;
  bool float32 = false;
};

// Progress of one situation: a redrawn line on a TTY, a log line every few seconds otherwise.
struct Progress {
  bool tty = false, quiet = false;
  std::size_t k = 0, total = 0;
  std::chrono::steady_clock::time_point build_start, start, last;
  std::size_t done_before = 0;  // situations solved in this run before this one
  double solved_seconds = 0.0;

  static void on_sweep(void* self, std::size_t sweep, double residual) {
    static_cast<Progress*>(self)->show(sweep, residual);
  }
  void show(std::size_t sweep, double residual) {
    if (quiet) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last).count();
    if (since < (tty ? 0.1 : 5.0)) return;
    last = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    std::string eta = "?";
    if (done_before > 0) {
      const double per = solved_seconds / static_cast<double>(done_before);
      const double left = per * static_cast<double>(total - k) - elapsed;
      eta = std::to_string(static_cast<long>(std::max(left, 0.0))) + " s";
    }
    if (tty)
      std::fprintf(stderr, "\r\033[Ksituation %zu/%zu  iteration %zu  residual %.3e  %.1f s  ETA %s",
                   k + 1, total, sweep, residual, elapsed, eta.c_str());
    else
      std::fprintf(stderr, "situation %zu/%zu: iteration %zu, residual %.3e, %.1f s, ETA %s\n",
                   k + 1, total, sweep, residual, elapsed, eta.c_str());
  }
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path + ": cannot read the spec file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path part_path(const fs::path& dir, std::size_t k) {
  char name[64];
  std::snprintf(name, sizeof name, "situation-%05zu.hjt", k);
  return dir / name;
}

// A finished situation from an earlier run, if its spec hash and grid match this plan.
bool load_part(const fs::path& path, const hjb::BuildPlan& plan, std::size_t k, Table& out) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  try {
    TableSet set = formats::read_hjt(path);
    if (set.size() != 1 || !(set.grid() == plan.grid)) return false;
    const auto meta = nlohmann::json::parse(set.table(0).metadata_json);
    if (meta.value("spec_hash", std::string()) != std::to_string(plan.situations[k].hash))
      return false;
    out = set.table(0);
    return true;
  } catch (const std::exception&) {
    return false;  // a part we cannot read is solved again
  }
}

void build(const BuildArgs& a) {
  if (a.threads < 0) throw Error(ErrorCode::kInvalidArgument, "--threads must be >= 1");
  if (a.threads > 0) omp_set_num_threads(a.threads);
  const hjb::BuildPlan plan = hjb::plan_build(read_text(a.spec), a.spec, a.overrides);
  const fs::path out(a.out);
  const fs::path parts = fs::path(a.out + ".parts");
  std::error_code ec;
  if (!a.resume) fs::remove_all(parts, ec);
  fs::create_directories(parts, ec);
  if (ec) throw Error(ErrorCode::kIo, parts.string() + ": cannot create the folder of partial results");

  Progress progress;
  progress.tty = isatty(fileno(stderr));
  progress.quiet = a.quiet;
  progress.total = plan.situations.size();
  progress.build_start = std::chrono::steady_clock::now();
  const formats::HjtWriteOptions options{
      a.float32 ? formats::ValueType::kFloat32 : formats::ValueType::kFloat64, command_line()};

  TableSet set(plan.grid, plan.parameter_names);
  std::size_t resumed = 0;
  double outside_slope = plan.outside_slope;
  for (std::size_t k = 0; k < plan.situations.size(); ++k) {
    Table table;
    const fs::path part = part_path(parts, k);
    if (a.resume && load_part(part, plan, k, table)) {
      ++resumed;
    } else {
      progress.k = k;
      progress.start = progress.last = std::chrono::steady_clock::now();
      table = hjb::solve_situation(plan, k, {&progress, &Progress::on_sweep});
      auto meta = nlohmann::json::parse(table.metadata_json);
      meta["spec_hash"] = std::to_string(plan.situations[k].hash);
      meta["parameters"] = nlohmann::json::object();
      for (std::size_t j = 0; j < plan.parameter_names.size(); ++j)
        meta["parameters"][plan.parameter_names[j]] = plan.situations[k].parameters[j];
      table.metadata_json = meta.dump();
      formats::write_hjt(part, table, {formats::ValueType::kFloat64, command_line()});
      progress.solved_seconds += std::chrono::duration<double>(
                                     std::chrono::steady_clock::now() - progress.start)
                                     .count();
      ++progress.done_before;
      if (!a.quiet) {
        if (progress.tty) std::fprintf(stderr, "\r\033[K");
        std::fprintf(stderr, "situation %zu/%zu: %s after %s iterations, %.2f s\n", k + 1,
                     progress.total, meta.value("termination", "").c_str(),
                     std::to_string(meta.value("iterations", 0)).c_str(),
                     meta.value("wall_seconds", 0.0));
      }
    }
    // The set's out-of-domain slope: the steepest of its situations' (each solver's metadata).
    const auto tmeta = nlohmann::json::parse(table.metadata_json, nullptr, false);
    if (tmeta.is_object() && tmeta.contains("outside_slope") && tmeta["outside_slope"].is_number())
      outside_slope = std::max(outside_slope, tmeta["outside_slope"].get<double>());
    set.add(plan.situations[k].parameters, std::move(table));
  }
  auto meta = nlohmann::json::parse(plan.metadata_json);
  meta["situations"] = plan.situations.size();
  meta["threads"] = a.threads > 0 ? a.threads : omp_get_max_threads();
  set.metadata_json = meta.dump();
  set.outside_slope = outside_slope;
  formats::write_hjt(out, set, options);
  fs::remove_all(parts, ec);
  std::printf("wrote %s: %zu situations (%zu resumed) on %zu nodes\n", a.out.c_str(), set.size(),
              resumed, plan.grid.size());
}

void register_build(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("build", "Solve every situation of a spec (docs/spec.md) into a .hjt");
  auto a = std::make_shared<BuildArgs>();
  cmd->add_option("spec", a->spec, "spec file (TOML)")->required();
  cmd->add_option("-o,--output", a->out, "output .hjt file")->required();
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: all)");
  cmd->add_option("--set", a->overrides, "override a spec value: key.path=value (repeatable)");
  cmd->add_flag("--resume", a->resume, "reuse the situations an interrupted build finished");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  cmd->add_flag("--float32", a->float32, "store float32 values");
  cmd->callback([&action, a] { action = [a] { build(*a); }; });
}

const CommandRegistrar registrar{"build", register_build};

}  // namespace
}  // namespace hjtab::cli
