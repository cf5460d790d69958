// A build of a spec into one TableSet, in four steps shared by `hjtab build` (one process, MPI
// situation queue, --decompose) and hjtab.build in Python:
//   plan -> solve situation -> store part -> assemble.
// Each finished situation is stored as its own .hjt in OUT.parts/ (written atomically), so a
// crash loses nothing and --resume solves only what is missing. No printing here: callers show
// progress from the observers and the tables' metadata.
#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hjtab/formats/hjt_slabs.hpp"
#include "hjtab/hjb/distributed/slab.hpp"
#include "hjtab/hjb/distributed/slab_spec.hpp"
#include "hjtab/hjb/levelset/build.hpp"
#include "hjtab/hjb/spec.hpp"

namespace hjtab::pipeline {

struct BuildOptions {
  std::filesystem::path out;  // the .hjt; its checkpoints go to OUT.parts/ (empty: none, in memory)
  bool resume = false;        // keep the checkpoints of an earlier run that match this plan
  bool float32 = false;       // store float32 values (checkpoints stay float64)
  int threads = 0;            // OpenMP threads of a solve and the set's "threads" (0: all)
  std::string command;        // provenance recorded in every file written
};

// Step 1: the spec file read and planned (hjb::plan_build); throws hjtab::Error naming the file.
hjb::BuildPlan plan_file(const std::string& spec_path, const std::vector<std::string>& overrides,
                         double max_memory_bytes);

// A level-set plan whose situations keep output times: one situation per (situation, time), the
// set gaining a last parameter "t"; `times_per_situation` 1 when they keep none (the plan as is).
struct TimedPlan {
  hjb::BuildPlan plan;
  std::size_t times_per_situation = 1;
};
TimedPlan time_axis_plan(const hjb::BuildPlan& plan);

class Build {
 public:
  // `owner`: this process keeps the checkpoint folder (rank 0 of an MPI job; every other rank
  // passes false and never touches it).
  Build(hjb::BuildPlan plan, BuildOptions options, bool owner = true);
  // Removes the checkpoint folder when it is left empty (a build that failed before any situation
  // was stored, e.g. on a full disk); a folder with checkpoints stays for --resume.
  ~Build();
  Build(const Build&) = delete;
  Build& operator=(const Build&) = delete;

  const hjb::BuildPlan& plan() const { return plan_; }
  const BuildOptions& options() const { return options_; }
  std::filesystem::path parts_dir() const;
  std::filesystem::path part_path(std::size_t k) const;

  // Step 1 (what is left): empties (unless resuming) and creates the checkpoint folder, and
  // returns per situation whether an earlier run's checkpoint matches this plan (its spec hash and
  // grid). With `tables`, those checkpoints are read whole (every checksum) into it, sized to the
  // plan; without, only their heads are read (their values are checked when assembled).
  std::vector<bool> checkpointed(std::vector<Table>* tables = nullptr);

  // Step 2: situation k solved, its metadata stamped with the spec hash and its parameters.
  // HJTAB_TEST_FAIL_SITUATION=k makes it throw (a test hook, docs/cluster.md).
  Table solve(std::size_t k, const hjb::SolveObserver& observer = {}) const;
  // Level set with kept times: situation k of the untimed plan, one table per time (stamped for
  // situations k * times .. of the timed plan this Build holds).
  hjb::levelset::SituationTables solve_times(const hjb::BuildPlan& untimed, std::size_t k,
                                        const hjb::levelset::SituationProgress& progress = {}) const;
  // Collective over `comm` (--decompose): this rank's slabs of situation k.
  hjb::SlabTable solve_slab(std::size_t k, hjb::SlabComm& comm, hjb::SlabLayout& layout) const;

  // Step 3: a solved situation's checkpoint, written atomically (float64).
  void store(std::size_t k, const Table& table) const;
  // Collective: situation k's checkpoint from every rank's slab of it.
  void store_slab(std::size_t k, hjb::SlabComm& comm, const formats::SlabFileOpener& open,
                  const hjb::SlabLayout& layout, const hjb::SlabTable& table) const;

  // Step 4 in memory: the TableSet of one table per situation with the set's metadata
  // (`extra_metadata_json` keys added) and outside slope; what Python returns.
  TableSet assemble(std::vector<Table> tables, const std::string& extra_metadata_json = "{}") const;
  // Step 4 to disk: `set` written to OUT (validated by the runtime before the rename), the
  // checkpoints removed.
  void write(const TableSet& set) const;
  // Step 4 from the checkpoints, collective over `comm` (all must be present and match the plan):
  // each rank copies nodes first .. first + count of every part into OUT, so no rank holds more
  // than its slab of one situation; the parts' checksums are checked on the way. Then the
  // checkpoints are removed.
  void assemble_from_parts(hjb::SlabComm& comm, const formats::SlabFileOpener& open,
                           std::size_t first, std::size_t count,
                           const std::string& extra_metadata_json) const;

  // "wrote OUT: N situations (R resumed) on M nodes": the line `hjtab build` ends with.
  std::string summary(std::size_t resumed) const;

 private:
  std::string set_metadata(const std::string& extra_metadata_json) const;
  formats::HjtWriteOptions write_options() const;
  void remove_parts() const;

  hjb::BuildPlan plan_;
  BuildOptions options_;
  bool owner_;
};

// The whole --decompose build over `comm` (one process or MPI): rank 0 decides what is left and
// tells the others, every rank solves every pending situation together and writes its slabs of
// the checkpoint and of the final table through `open`. `on_solved` (rank 0 may print) gets the
// situation, the layout and the seconds it took. Returns the number of resumed situations.
using SlabProgress =
    std::function<void(std::size_t k, const hjb::SlabLayout& layout, double seconds)>;
std::size_t build_decomposed(Build& build, hjb::SlabComm& comm, const formats::SlabFileOpener& open,
                             const SlabProgress& on_solved = {});

// hjb::SlabComm seen as the formats slab writer's relay (rank, size, broadcast, relay).
class CommRelay final : public formats::SlabRelay {
 public:
  explicit CommRelay(hjb::SlabComm& comm) : comm_(comm) {}
  int rank() const override { return comm_.rank(); }
  int size() const override { return comm_.size(); }
  void broadcast(std::vector<unsigned char>& bytes, int root) override {
    comm_.broadcast(bytes, root);
  }
  void receive_left(std::vector<unsigned char>& bytes) override { comm_.receive_left(bytes); }
  void send_right(const std::vector<unsigned char>& bytes) override { comm_.send_right(bytes); }

 private:
  hjb::SlabComm& comm_;
};

}  // namespace hjtab::pipeline
