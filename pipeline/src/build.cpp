// Steps 1-3 of a build: the checkpoint folder OUT.parts/ (one finished situation per file), what
// an earlier run left there, the solves, and the atomic checkpoint files.
#include "hjtab/pipeline/build.hpp"

#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"

namespace hjtab::pipeline {

namespace fs = std::filesystem;

namespace {

// Test-only failure hook: HJTAB_TEST_FAIL_SITUATION=k makes situation k throw (docs/cluster.md).
void maybe_inject_failure(std::size_t k) {
  const char* v = std::getenv("HJTAB_TEST_FAIL_SITUATION");
  if (v && *v && std::strtoull(v, nullptr, 10) == k)
    throw Error(ErrorCode::kNumerical,
                "failure injected by HJTAB_TEST_FAIL_SITUATION=" + std::string(v) + " (test hook)");
}

bool same_hash(const std::string& metadata_json, std::uint64_t hash) {
  const auto meta = nlohmann::json::parse(metadata_json, nullptr, false);
  return meta.is_object() && meta.value("spec_hash", std::string()) == std::to_string(hash);
}

// A finished situation from an earlier run, read whole, if its spec hash and grid match.
bool load_part(const fs::path& path, const hjb::BuildPlan& plan, std::size_t k, Table& out) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  try {
    TableSet set = formats::read_hjt(path);
    if (set.size() != 1 || !(set.grid() == plan.grid)) return false;
    if (!same_hash(set.table(0).metadata_json, plan.situations[k].hash)) return false;
    out = set.table(0);
    return true;
  } catch (const std::exception&) {
    return false;  // a part we cannot read is solved again
  }
}

}  // namespace

Build::Build(hjb::BuildPlan plan, BuildOptions options, bool owner)
    : plan_(std::move(plan)), options_(std::move(options)), owner_(owner) {}

Build::~Build() {
  if (!owner_ || options_.out.empty()) return;
  std::error_code ec;
  if (fs::is_empty(parts_dir(), ec) && !ec) fs::remove(parts_dir(), ec);
}

fs::path Build::parts_dir() const { return fs::path(options_.out.string() + ".parts"); }

fs::path Build::part_path(std::size_t k) const {
  char name[64];
  std::snprintf(name, sizeof name, "situation-%05zu.hjt", k);
  return parts_dir() / name;
}

std::vector<bool> Build::checkpointed(std::vector<Table>* tables) {
  const std::size_t n = plan_.situations.size();
  if (tables) tables->assign(n, Table());
  std::vector<bool> have(n, false);
  if (options_.out.empty()) return have;  // in memory: no checkpoints
  const fs::path parts = parts_dir();
  std::error_code ec;
  if (!options_.resume) fs::remove_all(parts, ec);
  fs::create_directories(parts, ec);
  if (ec)
    throw Error(ErrorCode::kIo, parts.string() + ": cannot create the folder of partial results");
  if (!options_.resume) return have;
  for (std::size_t k = 0; k < n; ++k) {
    if (tables) {
      have[k] = load_part(part_path(k), plan_, k, (*tables)[k]);
    } else {
      formats::PartHead head;
      have[k] = formats::read_part_head(part_path(k), plan_.grid, head) &&
                same_hash(head.situation_metadata, plan_.situations[k].hash);
    }
  }
  return have;
}

Table Build::solve(std::size_t k, const hjb::SolveObserver& observer) const {
  if (options_.threads > 0) omp_set_num_threads(options_.threads);  // a fresh thread's default
  maybe_inject_failure(k);
  Table table = hjb::solve_situation(plan_, k, observer);
  hjb::stamp_situation(plan_, k, table);
  return table;
}

hjb::levelset::SituationTables Build::solve_times(const hjb::BuildPlan& untimed, std::size_t k,
                                             const hjb::levelset::SituationProgress& progress) const {
  maybe_inject_failure(k);
  hjb::levelset::SituationTables solved = hjb::levelset::solve_situation_tables(
      untimed.situations[k].toml, untimed.source, untimed.grid, progress);
  const std::size_t nt = plan_.situations.size() / untimed.situations.size();
  for (std::size_t j = 0; j < solved.tables.size(); ++j)
    hjb::stamp_situation(plan_, k * nt + j, solved.tables[j]);
  return solved;
}

hjb::SlabTable Build::solve_slab(std::size_t k, hjb::SlabComm& comm,
                                 hjb::SlabLayout& layout) const {
  maybe_inject_failure(k);
  hjb::SlabTable table = hjb::solve_situation_slab(plan_, k, comm, layout);
  Table stamped;
  stamped.metadata_json = table.metadata_json;
  hjb::stamp_situation(plan_, k, stamped);
  table.metadata_json = stamped.metadata_json;
  return table;
}

void Build::store(std::size_t k, const Table& table) const {
  formats::write_hjt(part_path(k), table, {formats::ValueType::kFloat64, options_.command});
}

void Build::store_slab(std::size_t k, hjb::SlabComm& comm, const formats::SlabFileOpener& open,
                       const hjb::SlabLayout& l, const hjb::SlabTable& st) const {
  std::vector<formats::HjtSection> sections;
  if (comm.rank() == 0) {  // as write_hjt(path, Table): no parameters, outside slope 0
    const formats::HjtSetHead head{plan_.grid, {}, {{}}, {st.metadata_json}, "{}", 0.0};
    sections =
        formats::table_set_head_sections(head, {formats::ValueType::kFloat64, options_.command});
  }
  const auto* p = reinterpret_cast<const unsigned char*>(st.owned.data());
  CommRelay ranks(comm);
  formats::write_slab_container(
      ranks, open, part_path(k), sections, plan_.grid.size(), l.begin * l.slab, l.owned() * l.slab,
      [&](std::size_t, std::vector<unsigned char>& out, std::vector<unsigned char>&) {
        out.assign(p, p + st.owned.size() * sizeof(double));
      });
}

std::string Build::summary(std::size_t resumed) const {
  char line[64];
  std::snprintf(line, sizeof line, ": %zu situations (%zu resumed) on %zu nodes",
                plan_.situations.size(), resumed, plan_.grid.size());
  return "wrote " + options_.out.string() + line;
}

}  // namespace hjtab::pipeline
