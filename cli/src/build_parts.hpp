// Shared steps of `hjtab build` in one process and under MPI: the checkpoint folder OUT.parts/
// (one finished situation per file), resuming from it, and writing the final TableSet.
#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hjtab/hjb/distributed/slab.hpp"
#include "hjtab/hjb/spec.hpp"
#include "slab_writer.hpp"

namespace hjtab::cli {

struct BuildArgs {
  std::string spec, out;
  std::vector<std::string> overrides;
  int threads = 0;
  bool resume = false;
  bool quiet = false;
  bool float32 = false;
  bool decompose = false;
  double max_memory = 0;  // bytes one situation's solve may need (--max-memory; 0: unchecked)
};

std::string read_text(const std::string& path);
std::filesystem::path parts_dir(const BuildArgs& a);
std::filesystem::path part_path(const std::filesystem::path& dir, std::size_t k);
// Empties (unless resuming) and creates the checkpoint folder.
void prepare_parts(const BuildArgs& a);
// Removes the checkpoint folder when it is left empty (a build that failed before any situation
// was stored, e.g. on a full disk); a folder with checkpoints stays for --resume.
struct PartsFolderCleanup {
  const BuildArgs& args;
  bool active = true;  // the rank that owns the folder
  ~PartsFolderCleanup();
};
// A finished situation from an earlier run, if its spec hash and grid match this plan.
bool load_part(const std::filesystem::path& path, const hjb::BuildPlan& plan, std::size_t k,
               Table& out);
// Adds spec_hash and the situation's parameters to a solved table's metadata, writes the part.
void store_part(const BuildArgs& a, const hjb::BuildPlan& plan, std::size_t k, Table& table);
// Test-only failure hook: HJTAB_TEST_FAIL_SITUATION=k makes situation k throw (docs/cluster.md).
void maybe_inject_failure(std::size_t k);
// The final .hjt from one table per situation; removes the checkpoints; prints the summary.
void write_table_set(const BuildArgs& a, const hjb::BuildPlan& plan, std::vector<Table> tables,
                     std::size_t resumed, const std::string& extra_metadata_json);
// A checkpoint of situation k of this plan (head only: its spec hash and grid).
bool part_matches(const BuildArgs& a, const hjb::BuildPlan& plan, std::size_t k);
// The final .hjt from every checkpoint (all must be present and match the plan), collective over
// `comm`: each rank copies nodes first .. first + count of every part into the output, so no
// rank holds more than its slab of one situation; checksums of the parts are checked on the way.
// Removes the checkpoints and prints the summary on rank 0.
void write_set_from_parts(const BuildArgs& a, const hjb::BuildPlan& plan, hjb::SlabComm& comm,
                          const SlabFileOpener& open, std::size_t first, std::size_t count,
                          std::size_t resumed, const std::string& extra_metadata_json);

// --decompose over `comm` (one process or MPI): every rank solves every pending situation
// together and writes its slabs of the checkpoint and of the final table through `open`.
void build_decomposed(const BuildArgs& a, const hjb::BuildPlan& plan, hjb::SlabComm& comm,
                      const SlabFileOpener& open);

#if HJTAB_HAVE_MPI
// `hjtab build` under mpirun with more than one rank; false when the job has one rank.
bool build_mpi(const BuildArgs& a);
#endif

}  // namespace hjtab::cli
