// `mpirun -n N hjtab build`: situations handed to ranks by a dynamic work queue, or (with
// --decompose) each situation's grid split into slabs across the ranks (docs/cluster.md).
#if HJTAB_HAVE_MPI
#include <mpi.h>

#include <cstdio>
#include <exception>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "build_args.hpp"
#include "exit_codes.hpp"
#include "hjtab/distributed/mpi.hpp"
#include "hjtab/error.hpp"

namespace hjtab::cli {

namespace {

// This rank alone cannot go on (call inside a catch block): one line, then every rank ends with
// the exit code of the error's class.
[[noreturn]] void abort_job(const distributed::Session& s) {
  const Failure f = current_failure();
  std::fprintf(stderr, "hjtab: %s: rank %d: %s\n", f.kind, s.rank(), f.message.c_str());
  std::fflush(nullptr);
  s.abort(f.code);
}

// Peak resident memory of this process (VmHWM) in bytes, 0 where /proc is missing.
double peak_resident_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) * 1024.0;  // kB
  return 0.0;
}

// Situations across ranks (rank 0 solves too): rank 0 keeps the checkpoints and streams the
// table from them, one situation at a time.
void build_queue(const BuildArgs& a, const hjb::BuildPlan& plan, const distributed::Session& s) {
  std::vector<std::size_t> pending;
  std::size_t resumed = 0;
  std::vector<std::pair<std::size_t, std::string>> failures;
  const bool root = s.rank() == 0;
  pipeline::Build job(plan, build_options(a), root);
  if (root) {
    const std::vector<bool> have = job.checkpointed();
    for (std::size_t k = 0; k < plan.situations.size(); ++k) {
      if (have[k])
        ++resumed;
      else
        pending.push_back(k);
    }
    if (!a.quiet)
      std::fprintf(stderr, "%zu situations to solve on %d ranks (%zu resumed)\n", pending.size(),
                   s.size(), resumed);
  }
  distributed::QueueCallbacks cb;
  cb.solve = [&](std::size_t k) { return job.solve(k); };
  std::size_t done = 0;
  cb.store = [&](std::size_t k, Table table, int rank) {
    job.store(k, table);
    ++done;
    if (!a.quiet) {
      const auto meta = nlohmann::json::parse(table.metadata_json);
      std::fprintf(stderr, "situation %zu/%zu on rank %d: %s, %.2f s (%zu of %zu done)\n", k + 1,
                   plan.situations.size(), rank, meta.value("termination", "solved").c_str(),
                   meta.value("wall_seconds", 0.0), done, pending.size());
    }
  };
  cb.failed = [&](std::size_t k, int rank, const std::string& why) {
    std::fprintf(stderr, "situation %zu/%zu failed on rank %d: %s\n", k + 1, plan.situations.size(),
                 rank, why.c_str());
    failures.emplace_back(
        k, "situation " + std::to_string(k + 1) + " (rank " + std::to_string(rank) + "): " + why);
  };
  try {
    distributed::run_situation_queue(s, pending, plan.grid, cb);
  } catch (...) {  // a rank 0 disk error: the workers would wait forever
    abort_job(s);
  }
  if (!root) return;
  if (!failures.empty()) {
    std::string list;
    for (const auto& f : failures) list += (list.empty() ? "" : "; ") + f.second;
    throw Error(ErrorCode::kNumerical,
                std::to_string(failures.size()) + " of " + std::to_string(plan.situations.size()) +
                    " situations failed (" + list + "); the " +
                    std::to_string(plan.situations.size() - failures.size()) +
                    " finished ones are kept in " + job.parts_dir().string() +
                    ", run again with --resume to solve the rest");
  }
  const nlohmann::json extra = {{"ranks", s.size()}, {"distribution", "situations"}};
  hjb::SerialSlabComm one;  // rank 0 alone, every node, one checkpoint in memory at a time
  job.assemble_from_parts(one, formats::open_atomic_slab_file, 0, plan.grid.size(), extra.dump());
  std::printf("%s\n", job.summary(resumed).c_str());
}

}  // namespace

bool build_mpi(const BuildArgs& a) {
  distributed::Session session;
  if (session.size() < 2 && !a.decompose) return false;
  try {
    // Every rank plans (cheap, deterministic); a bad spec fails identically everywhere.
    // --max-memory per rank: a rank solves whole situations, or with --decompose about
    // 1 / ranks of each (the estimate is for a whole situation).
    const double limit = a.decompose ? a.max_memory * session.size() : a.max_memory;
    const hjb::BuildPlan plan = pipeline::plan_file(a.spec, a.overrides, limit);
    if (!a.decompose) {
      build_queue(a, plan, session);
      return true;
    }
    distributed::MpiSlabComm comm(session);
    const double t0 = MPI_Wtime();
    pipeline::Build job(plan, build_options(a), session.rank() == 0);
    const auto open = [](const std::filesystem::path& p) {
      return distributed::open_slab_file(p.string());
    };
    const std::size_t resumed = pipeline::build_decomposed(
        job, comm, open, [&](std::size_t k, const hjb::SlabLayout& l, double seconds) {
          if (session.rank() == 0 && !a.quiet)
            std::fprintf(stderr,
                         "situation %zu/%zu: %d ranks, slabs of %zu nodes, halo %zu, %.2f s\n",
                         k + 1, plan.situations.size(), comm.size(), l.slab, l.halo, seconds);
        });
    if (session.rank() == 0) std::printf("%s\n", job.summary(resumed).c_str());
    if (!a.quiet)  // per rank: what the weak-scaling model in docs/benchmarks.md is built from
      std::fprintf(stderr,
                   "rank %d: %zu halo exchanges, %.1f MB sent, %.3f s exchanging of %.3f s, "
                   "peak memory %.1f MB\n",
                   session.rank(), comm.exchanges(), comm.bytes_exchanged() / 1e6,
                   comm.seconds_exchanging(), MPI_Wtime() - t0, peak_resident_bytes() / 1e6);
  } catch (const RankError&) {  // one rank's disk: the others cannot go on
    abort_job(session);
  } catch (const Error&) {
    // hjtab::Error reaches every rank alike (plan, solver settings, rank 0's disk: build_decomposed
    // shares that verdict), so all ranks finalise; rank 0 alone reports it (main: its exit code).
    if (session.rank() == 0) throw;
  } catch (...) {  // one rank only (out of memory, a bug): the others cannot go on
    abort_job(session);
  }
  return true;
}

}  // namespace hjtab::cli
#endif
