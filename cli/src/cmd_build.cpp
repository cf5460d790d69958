// `hjtab build SPEC.toml -o OUT.hjt`: solves every typified situation of a spec and writes one
// TableSet. Each finished situation is kept in OUT.hjt.parts/ so `--resume` loses nothing.
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "build_args.hpp"
#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hjt_slabs.hpp"
#include "hjtab/formats/memory_budget.hpp"
#include "hjtab/hjb/levelset/build.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/hjt_layout.h"
#if HJTAB_HAVE_MPI
#include "hjtab/distributed/mpi.hpp"
#endif

namespace hjtab::cli {
namespace {

// Progress of one situation: a redrawn line on a TTY, a log line every few seconds otherwise.
// The line shows the sweep, the error bound in the table's units against the tolerance, and an
// ETA from the observed contraction (sweeps to go x time per sweep, plus the situations left).
struct Progress {
  bool tty = false, quiet = false;
  std::size_t k = 0, total = 0;
  std::chrono::steady_clock::time_point build_start, start, last;
  std::size_t done_before = 0;  // situations solved in this run before this one
  double solved_seconds = 0.0;

  static void on_progress(void* self, const hjb::SweepProgress& p) {
    static_cast<Progress*>(self)->show(p);
  }
  void show(const hjb::SweepProgress& p) {
    if (quiet) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last).count();
    if (since < (tty ? 0.1 : 5.0)) return;
    last = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const std::string eta = eta_text(p, elapsed);
    char bound[96];
    if (*p.unit)
      std::snprintf(bound, sizeof bound, "bound %.3e %s (tol %.1e)", p.bound, p.unit, p.tolerance);
    else
      std::snprintf(bound, sizeof bound, "change %.3e", p.change);
    char rate[32] = "";
    if (std::isfinite(p.rate)) std::snprintf(rate, sizeof rate, "  rate %.3f", p.rate);
    if (tty)
      std::fprintf(stderr, "\r\033[Ksituation %zu/%zu  sweep %zu  %s%s  %.1f s  ETA %s", k + 1,
                   total, p.sweep, bound, rate, elapsed, eta.c_str());
    else
      std::fprintf(stderr, "situation %zu/%zu: sweep %zu, %s%s, %.1f s, ETA %s\n", k + 1, total,
                   p.sweep, bound, rate, elapsed, eta.c_str());
  }
  // "?" while the contraction rate is unknown; the situations after this one take the mean of
  // those solved in this run, or this one's projected time.
  std::string eta_text(const hjb::SweepProgress& p, double elapsed) const {
    if (!std::isfinite(p.sweeps_left) || p.sweep == 0) return "?";
    const double here = p.sweeps_left * elapsed / static_cast<double>(p.sweep);
    const double per = done_before > 0 ? solved_seconds / static_cast<double>(done_before)
                                       : elapsed + here;
    const double left = here + per * static_cast<double>(total - k - 1);
    return std::to_string(static_cast<long>(std::max(left, 0.0) + 0.5)) + " s";
  }
};

// ", error bound B s (tolerance t s)[ over T <= H s, N nodes beyond]" from a solved situation's
// stop-rule record, "" without one.
std::string stop_rule_text(const nlohmann::json& meta) {
  const auto it = meta.find("stop_rule");
  if (it == meta.end() || !it->is_object()) return "";
  const std::string unit = it->value("unit", "");
  const auto b = it->find("error_bound");
  char bound[32] = "unknown", text[128];
  if (b != it->end() && b->is_number()) std::snprintf(bound, sizeof bound, "%.3g", b->get<double>());
  std::snprintf(text, sizeof text, ", error bound %s %s (tolerance %.3g %s)", bound, unit.c_str(),
                it->value("tolerance", 0.0), unit.c_str());
  std::string out = text;
  const std::size_t beyond = it->value("nodes_beyond_horizon", std::size_t{0});
  if (beyond > 0) {  // minimum time: the bound covers T up to the horizon only
    std::snprintf(text, sizeof text, " over T <= %.3g s, %zu nodes beyond", it->value("horizon", 0.0),
                  beyond);
    out += text;
  }
  return out;
}

// Progress of one level-set solve: time to go t / T, steps and an ETA from the fraction of T done
// (the step is fixed, so time is proportional to t); redrawn on a TTY, a log line every 5 s else.
struct LevelSetProgress {
  bool tty = false, quiet = false;
  std::size_t k = 0, total = 0;
  std::chrono::steady_clock::time_point start, last;

  static void on_step(void* self, double tau, double final_time, std::size_t steps) {
    static_cast<LevelSetProgress*>(self)->show(tau, final_time, steps);
  }
  void show(double tau, double final_time, std::size_t steps) {
    if (quiet) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last).count() < (tty ? 0.1 : 5.0)) return;
    last = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const double eta = tau > 0 ? elapsed * (final_time - tau) / tau : 0.0;
    if (tty)
      std::fprintf(stderr, "\r\033[Ksituation %zu/%zu  t %.4g / %.4g  step %zu  %.1f s  ETA %.0f s",
                   k + 1, total, tau, final_time, steps, elapsed, eta);
    else
      std::fprintf(stderr, "situation %zu/%zu: t %.4g / %.4g, step %zu, %.1f s, ETA %.0f s\n",
                   k + 1, total, tau, final_time, steps, elapsed, eta);
  }
};

static_assert(hjb::kMaxSituations == HJT_MAX_SITUATIONS,
              "the spec's situation limit is the .hjt reader's");

// The level-set build: each situation solved once, every output time kept. With output_times
// the set gains a last parameter "t" (the times of every situation alike); each (situation, t)
// is one checkpoint, so --resume works per time as well.
void build_levelset(const BuildArgs& a, const hjb::BuildPlan& plan) {
  const pipeline::TimedPlan timed = pipeline::time_axis_plan(plan);
  const std::size_t nt = timed.times_per_situation;
  pipeline::Build job(timed.plan, build_options(a));
  std::vector<Table> tables;
  const std::vector<bool> have = job.checkpointed(&tables);
  LevelSetProgress progress;
  progress.tty = isatty(fileno(stderr));
  progress.quiet = a.quiet;
  progress.total = plan.situations.size();
  std::size_t resumed = 0;
  for (std::size_t k = 0; k < plan.situations.size(); ++k) {
    bool all = true;  // a situation is solved again unless every one of its times is kept
    for (std::size_t j = 0; j < nt; ++j) all = all && have[k * nt + j];
    if (all) {
      resumed += nt;
      continue;
    }
    progress.k = k;
    progress.start = progress.last = std::chrono::steady_clock::now();
    hjb::levelset::SituationTables solved =
        job.solve_times(plan, k, {&progress, &LevelSetProgress::on_step});
    for (std::size_t j = 0; j < nt; ++j) {
      tables[k * nt + j] = std::move(solved.tables[j]);
      job.store(k * nt + j, tables[k * nt + j]);
    }
    if (!a.quiet) {
      const hjb::levelset::LevelSetSummary& s = solved.summary;
      if (progress.tty) std::fprintf(stderr, "\r\033[K");
      std::fprintf(stderr,
                   "situation %zu/%zu: %zu steps to t = %.6g (%zu times kept), %.2f s, min %.6f, "
                   "%zu negative nodes\n",
                   k + 1, progress.total, s.steps, solved.times.back(), solved.times.size(),
                   s.wall_seconds, s.min_value, s.negative_nodes);
    }
  }
  job.write(job.assemble(std::move(tables)));
  std::printf("%s\n", job.summary(resumed).c_str());
}

void build(const BuildArgs& a) {
  formats::check_output_path(a.out);  // before any solving: a directory or unwritable folder
  if (a.threads < 0) throw Error(ErrorCode::kInvalidArgument, "--threads must be >= 1");
  if (a.threads > 0) omp_set_num_threads(a.threads);
#if HJTAB_HAVE_MPI
  if (distributed::launched_by_mpirun() && build_mpi(a)) return;
#endif
  const hjb::BuildPlan plan = pipeline::plan_file(a.spec, a.overrides, a.max_memory);
  if (a.decompose) {  // one process: the slab drivers with the periodic halo wrapping onto itself
    pipeline::Build job(plan, build_options(a));
    hjb::SerialSlabComm comm;
    const auto show = [&](std::size_t k, const hjb::SlabLayout& l, double seconds) {
      if (!a.quiet)
        std::fprintf(stderr, "situation %zu/%zu: %d ranks, slabs of %zu nodes, halo %zu, %.2f s\n",
                     k + 1, plan.situations.size(), comm.size(), l.slab, l.halo, seconds);
    };
    const std::size_t resumed =
        pipeline::build_decomposed(job, comm, formats::open_atomic_slab_file, show);
    std::printf("%s\n", job.summary(resumed).c_str());
    return;
  }
  if (plan.solver == "levelset") return build_levelset(a, plan);
  pipeline::Build job(plan, build_options(a));
  std::vector<Table> tables;
  const std::vector<bool> have = job.checkpointed(&tables);
  Progress progress;
  progress.tty = isatty(fileno(stderr));
  progress.quiet = a.quiet;
  progress.total = plan.situations.size();
  progress.build_start = std::chrono::steady_clock::now();

  std::size_t resumed = 0;
  for (std::size_t k = 0; k < plan.situations.size(); ++k) {
    if (have[k]) {
      ++resumed;
      continue;
    }
    progress.k = k;
    progress.start = progress.last = std::chrono::steady_clock::now();
    Table& table = tables[k];
    table = job.solve(k, {&progress, nullptr, &Progress::on_progress});
    job.store(k, table);
    progress.solved_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - progress.start).count();
    ++progress.done_before;
    if (!a.quiet) {
      const auto meta = nlohmann::json::parse(table.metadata_json);
      if (progress.tty) std::fprintf(stderr, "\r\033[K");
      std::fprintf(stderr, "situation %zu/%zu: %s after %s iterations%s, %.2f s\n", k + 1,
                   progress.total, meta.value("termination", "").c_str(),
                   std::to_string(meta.value("iterations", 0)).c_str(),
                   stop_rule_text(meta).c_str(), meta.value("wall_seconds", 0.0));
    }
  }
  job.write(job.assemble(std::move(tables)));
  std::printf("%s\n", job.summary(resumed).c_str());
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
  cmd->add_flag("--decompose", a->decompose,
                "split each situation's grid into slabs across the MPI ranks (docs/cluster.md)");
  auto memory = std::make_shared<std::string>();
  cmd->add_option("--max-memory", *memory,
                  "refuse a build whose estimated memory exceeds this (e.g. 24G; default: the "
                  "machine's physical memory)");
  cmd->callback([&action, a, memory] {
    action = [a, memory] {
      a->max_memory = static_cast<double>(memory->empty()
                                              ? formats::physical_memory_bytes()
                                              : formats::parse_bytes(*memory, "--max-memory"));
      build(*a);
    };
  });
}

const CommandRegistrar registrar{"build", register_build};

}  // namespace
}  // namespace hjtab::cli
