// Checkpoints, resume and the final TableSet of `hjtab build`, shared by the one-process build,
// the MPI situation queue and --decompose.
#include "build_parts.hpp"

#include <omp.h>

#include <chrono>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/distributed/slab.hpp"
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

PartsFolderCleanup::~PartsFolderCleanup() {
  std::error_code ec;
  if (active && fs::is_empty(parts_dir(args), ec) && !ec) fs::remove(parts_dir(args), ec);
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

namespace {

// The set-level metadata of the final table.
std::string set_metadata(const BuildArgs& a, const hjb::BuildPlan& plan,
                         const std::string& extra_metadata_json) {
  auto meta = nlohmann::json::parse(plan.metadata_json);
  meta["situations"] = plan.situations.size();
  meta["threads"] = a.threads > 0 ? a.threads : omp_get_max_threads();
  const auto extra = nlohmann::json::parse(extra_metadata_json);
  for (const auto& [key, value] : extra.items()) meta[key] = value;
  return meta.dump();
}

formats::HjtWriteOptions write_options(const BuildArgs& a) {
  return {a.float32 ? formats::ValueType::kFloat32 : formats::ValueType::kFloat64, command_line()};
}


void finish(const BuildArgs& a, const hjb::BuildPlan& plan, std::size_t resumed) {
  std::error_code ec;
  fs::remove_all(parts_dir(a), ec);
  std::printf("wrote %s: %zu situations (%zu resumed) on %zu nodes\n", a.out.c_str(),
              plan.situations.size(), resumed, plan.grid.size());
}

// Situation k's checkpoint from this rank's slab of it, written in parallel (float64).
void store_part_slab(const BuildArgs& a, const hjb::BuildPlan& plan, std::size_t k,
                     hjb::SlabComm& comm, const SlabFileOpener& open, const hjb::SlabLayout& l,
                     const hjb::SlabTable& st) {
  std::vector<formats::HjtSection> sections;
  if (comm.rank() == 0) {  // as write_hjt(path, Table): no parameters, outside slope 0
    Table t;
    t.metadata_json = st.metadata_json;
    hjb::stamp_situation(plan, k, t);
    const formats::HjtSetHead head{plan.grid, {}, {{}}, {t.metadata_json}, "{}", 0.0};
    sections = formats::table_set_head_sections(head, {formats::ValueType::kFloat64, command_line()});
  }
  const auto* p = reinterpret_cast<const unsigned char*>(st.owned.data());
  write_slab_container(comm, open, part_path(parts_dir(a), k), sections, plan.grid.size(),
                       l.begin * l.slab, l.owned() * l.slab,
                       [&](std::size_t, std::vector<unsigned char>& out, std::vector<unsigned char>&) {
                         out.assign(p, p + st.owned.size() * sizeof(double));
                       });
}

}  // namespace

void write_table_set(const BuildArgs& a, const hjb::BuildPlan& plan, std::vector<Table> tables,
                     std::size_t resumed, const std::string& extra_metadata_json) {
  TableSet set(plan.grid, plan.parameter_names);
  for (std::size_t k = 0; k < tables.size(); ++k)
    set.add(plan.situations[k].parameters, std::move(tables[k]));
  set.metadata_json = set_metadata(a, plan, extra_metadata_json);
  set.outside_slope = hjb::set_outside_slope(plan, set);
  formats::write_hjt(a.out, set, write_options(a));
  finish(a, plan, resumed);
}

bool part_matches(const BuildArgs& a, const hjb::BuildPlan& plan, std::size_t k) {
  PartHead head;
  if (!read_part_head(part_path(parts_dir(a), k), plan.grid, head)) return false;
  const auto meta = nlohmann::json::parse(head.situation_metadata, nullptr, false);
  return meta.is_object() &&
         meta.value("spec_hash", std::string()) == std::to_string(plan.situations[k].hash);
}

void write_set_from_parts(const BuildArgs& a, const hjb::BuildPlan& plan, hjb::SlabComm& comm,
                          const SlabFileOpener& open, std::size_t first, std::size_t count,
                          std::size_t resumed, const std::string& extra_metadata_json) {
  const std::size_t n = plan.situations.size();
  std::vector<PartHead> heads(n);
  std::vector<std::uint64_t> hashes(n);
  // Every rank reads the heads (where its slab lies); a bad part fails every rank alike.
  for (std::size_t k = 0; k < n; ++k) {
    const fs::path path = part_path(parts_dir(a), k);
    const auto meta = nlohmann::json::parse(
        read_part_head(path, plan.grid, heads[k]) ? heads[k].situation_metadata : "null");
    if (!meta.is_object() ||
        meta.value("spec_hash", std::string()) != std::to_string(plan.situations[k].hash))
      throw Error(ErrorCode::kIo, path.string() + ": the checkpoint of situation " +
                                      std::to_string(k) + " is missing or does not match the spec");
    hashes[k] = heads[k].values_hash;
  }
  std::vector<formats::HjtSection> sections;
  if (comm.rank() == 0) {
    formats::HjtSetHead head{plan.grid, plan.parameter_names, {}, {}, "{}", 0.0};
    for (std::size_t k = 0; k < n; ++k) {
      head.parameters.push_back(plan.situations[k].parameters);
      head.situation_metadata.push_back(heads[k].situation_metadata);
    }
    head.metadata_json = set_metadata(a, plan, extra_metadata_json);
    head.outside_slope = hjb::set_outside_slope(plan, head.situation_metadata);
    sections = formats::table_set_head_sections(head, write_options(a));
  }
  write_slab_container(
      comm, open, a.out, sections, plan.grid.size(), first, count,
      [&](std::size_t k, std::vector<unsigned char>& out, std::vector<unsigned char>& source) {
        read_bytes(part_path(parts_dir(a), k), heads[k].values_offset + first * sizeof(double),
                   count * sizeof(double), source);
        if (!a.float32) {
          out = source;
          return;
        }
        out.resize(count * sizeof(float));
        for (std::size_t i = 0; i < count; ++i) {
          double d;
          std::memcpy(&d, source.data() + i * sizeof d, sizeof d);
          const auto f = static_cast<float>(d);
          std::memcpy(out.data() + i * sizeof f, &f, sizeof f);
        }
      },
      hashes);
  if (comm.rank() == 0) finish(a, plan, resumed);
}

void build_decomposed(const BuildArgs& a, const hjb::BuildPlan& plan, hjb::SlabComm& comm,
                      const SlabFileOpener& open) {
  const bool root = comm.rank() == 0;
  // Rank 0 decides what is left (resume) and tells the others: one byte per situation.
  std::vector<unsigned char> todo(plan.situations.size(), 1);
  std::size_t resumed = 0;
  std::string why;
  const PartsFolderCleanup cleanup{a, root};
  if (root) {
    try {
      prepare_parts(a);
    } catch (const std::exception& e) {
      why = e.what();
    }
    for (std::size_t k = 0; k < todo.size() && why.empty(); ++k)
      if (a.resume && part_matches(a, plan, k)) {
        todo[k] = 0;
        ++resumed;
      }
  }
  // Rank 0's disk error must stop every rank, not leave them waiting in the first solve.
  if (comm.max(why.empty() ? 0.0 : 1.0) > 0.0) {
    if (root) throw Error(ErrorCode::kIo, why);
    throw Error(ErrorCode::kIo, "rank 0 could not create the checkpoint folder");
  }
  comm.broadcast(todo, 0);
  resumed = static_cast<std::size_t>(comm.max(static_cast<double>(resumed)));
  hjb::SlabLayout layout;
  for (std::size_t k = 0; k < todo.size(); ++k) {
    if (!todo[k]) continue;
    const auto start = std::chrono::steady_clock::now();
    maybe_inject_failure(k);
    const hjb::SlabTable table = hjb::solve_situation_slab(plan, k, comm, layout);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    store_part_slab(a, plan, k, comm, open, layout, table);
    if (root && !a.quiet)
      std::fprintf(stderr, "situation %zu/%zu: %d ranks, slabs of %zu nodes, halo %zu, %.2f s\n",
                   k + 1, todo.size(), comm.size(), layout.slab, layout.halo, seconds);
  }
  if (resumed == todo.size())  // nothing solved: the partition of the first situation
    layout = hjb::partition_slabs(plan.grid.axis(0).n, plan.grid.stride(0), comm.rank(),
                                  comm.size(), plan.grid.axis(0).periodic);
  nlohmann::json extra = {{"ranks", comm.size()},
                          {"distribution", "decompose"},
                          {"decomposition", {{"axis", 0}, {"halo_slabs", layout.halo}}}};
  write_set_from_parts(a, plan, comm, open, layout.begin * layout.slab,
                       layout.owned() * layout.slab, resumed, extra.dump());
}

}  // namespace hjtab::cli
