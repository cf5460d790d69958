// Checkpoints, resume and the final TableSet of `hjtab build`, shared by the one-process build,
// the MPI situation queue and --decompose.
#include "build_parts.hpp"

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/distributed/slab_spec.hpp"

namespace hjtab::cli {

namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path + ": cannot read the spec file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path parts_dir(const BuildArgs& a) { return fs::path(a.out + ".parts"); }

fs::path part_path(const fs::path& dir, std::size_t k) {
  char name[64];
  std::snprintf(name, sizeof name, "situation-%05zu.hjt", k);
  return dir / name;
}

void prepare_parts(const BuildArgs& a) {
  const fs::path parts = parts_dir(a);
  std::error_code ec;
  if (!a.resume) fs::remove_all(parts, ec);
  fs::create_directories(parts, ec);
  if (ec)
    throw Error(ErrorCode::kIo, parts.string() + ": cannot create the folder of partial results");
}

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

void store_part(const BuildArgs& a, const hjb::BuildPlan& plan, std::size_t k, Table& table) {
  hjb::stamp_situation(plan, k, table);
  formats::write_hjt(part_path(parts_dir(a), k), table,
                     {formats::ValueType::kFloat64, command_line()});
}

void maybe_inject_failure(std::size_t k) {
  const char* v = std::getenv("HJTAB_TEST_FAIL_SITUATION");
  if (v && *v && std::strtoull(v, nullptr, 10) == k)
    throw Error(ErrorCode::kNumerical, "failure injected by HJTAB_TEST_FAIL_SITUATION=" +
                                           std::string(v) + " (test hook)");
}

void write_table_set(const BuildArgs& a, const hjb::BuildPlan& plan, std::vector<Table> tables,
                     std::size_t resumed, const std::string& extra_metadata_json) {
  TableSet set(plan.grid, plan.parameter_names);
  for (std::size_t k = 0; k < tables.size(); ++k)
    set.add(plan.situations[k].parameters, std::move(tables[k]));
  auto meta = nlohmann::json::parse(plan.metadata_json);
  meta["situations"] = plan.situations.size();
  meta["threads"] = a.threads > 0 ? a.threads : omp_get_max_threads();
  const auto extra = nlohmann::json::parse(extra_metadata_json);
  for (const auto& [key, value] : extra.items()) meta[key] = value;
  set.metadata_json = meta.dump();
  set.outside_slope = hjb::set_outside_slope(plan, set);
  formats::write_hjt(a.out, set,
                     {a.float32 ? formats::ValueType::kFloat32 : formats::ValueType::kFloat64,
                      command_line()});
  std::error_code ec;
  fs::remove_all(parts_dir(a), ec);
  std::printf("wrote %s: %zu situations (%zu resumed) on %zu nodes\n", a.out.c_str(), set.size(),
              resumed, plan.grid.size());
}

std::vector<Table> load_all_parts(const BuildArgs& a, const hjb::BuildPlan& plan) {
  std::vector<Table> tables(plan.situations.size());
  for (std::size_t k = 0; k < tables.size(); ++k)
    if (!load_part(part_path(parts_dir(a), k), plan, k, tables[k]))
      throw Error(ErrorCode::kIo, part_path(parts_dir(a), k).string() +
                                      ": the checkpoint of situation " + std::to_string(k) +
                                      " is missing or does not match the spec");
  return tables;
}

void build_decomposed(const BuildArgs& a, const hjb::BuildPlan& plan, hjb::SlabComm& comm,
                      const std::function<void(std::vector<unsigned char>&)>& broadcast) {
  const bool root = comm.rank() == 0;
  // Rank 0 decides what is left (resume) and tells the others: one byte per situation.
  std::vector<unsigned char> todo(plan.situations.size(), 1);
  std::size_t resumed = 0;
  if (root) {
    prepare_parts(a);
    Table t;
    for (std::size_t k = 0; k < todo.size(); ++k)
      if (a.resume && load_part(part_path(parts_dir(a), k), plan, k, t)) {
        todo[k] = 0;
        ++resumed;
      }
  }
  broadcast(todo);
  hjb::SlabLayout layout;
  double wall = 0.0;
  for (std::size_t k = 0; k < todo.size(); ++k) {
    if (!todo[k]) continue;
    const auto start = std::chrono::steady_clock::now();
    maybe_inject_failure(k);
    Table table = hjb::solve_situation_slab(plan, k, comm, layout);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    wall += seconds;
    // Rank 0's disk error must stop every rank, not leave them waiting in the next solve.
    std::string why;
    if (root) {
      try {
        store_part(a, plan, k, table);
      } catch (const std::exception& e) {
        why = e.what();
      }
    }
    if (comm.max(why.empty() ? 0.0 : 1.0) > 0.0) {
      if (root) throw Error(ErrorCode::kIo, why);
      throw Error(ErrorCode::kIo, "rank 0 could not store situation " + std::to_string(k + 1));
    }
    if (!root) continue;
    if (!a.quiet) {
      std::fprintf(stderr, "situation %zu/%zu: %d ranks, slabs of %zu nodes, halo %zu, %.2f s\n",
                   k + 1, todo.size(), comm.size(), layout.slab, layout.halo, seconds);
    }
  }
  if (!root) return;
  nlohmann::json extra = {{"ranks", comm.size()},
                          {"distribution", "decompose"},
                          {"decomposition", {{"axis", 0}, {"halo_slabs", layout.halo}}}};
  write_table_set(a, plan, load_all_parts(a, plan), resumed, extra.dump());
}

}  // namespace hjtab::cli
