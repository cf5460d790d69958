// The level-set solver behind `solver = "levelset"` in a build spec: the [levelset] section is
// solved on the spec's [grid] (its axes are taken from there unless the section repeats them).
#include "build_entry.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "hjtab/error.hpp"
#include "hjtab/hjb/custom/spec_reader.hpp"
#include "hjtab/hjb/levelset/build.hpp"
#include "hjtab/hjb/levelset/solver.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/hjb/toml_limits.hpp"

namespace hjtab::hjb::detail {

hjb::levelset::LevelSetSpec read_levelset_situation(const std::string& situation_toml,
                                               const std::string& source, const Grid* grid,
                                               SlabComm* slab) {
  toml::table root;
  check_toml_depth(situation_toml, source);
  try {
    root = toml::parse(situation_toml, source);
  } catch (const toml::parse_error& e) {
    throw Error(ErrorCode::kInvalidSpec, source + ": " + std::string(e.description()));
  }
  toml::table* section = root["levelset"].as_table();
  if (!section)
    throw Error(ErrorCode::kInvalidSpec, source + ": field 'levelset': found nothing, expected a [levelset] "
                                                  "table (docs/spec-levelset.md) with solver = \"levelset\"");
  if (!section->contains("axes")) {  // the grid is written once, in [grid]
    toml::array axes;
    if (const toml::array* g = root["grid"]["axes"].as_array())
      for (const auto& a : *g) axes.push_back(*a.as_table());
    section->insert("axes", axes);
  }
  std::size_t first = 0, nodes = 0;
  if (slab && grid) {  // this rank's slabs, as the slab engine will partition them
    const SlabLayout l = partition_slabs(grid->axis(0).n, grid->stride(0), slab->rank(),
                                         slab->size(), grid->axis(0).periodic);
    first = l.begin * l.slab;
    nodes = l.owned() * l.slab;
  }
  // levelset.model = "custom" flies the spec's [model] table (name = "custom"), compiled once.
  std::optional<CompiledModel> custom;
  if (const toml::node* m = section->get("model"); m && m->value<std::string>() == "custom") {
    const toml::table* mt = root["model"].as_table();
    if (!mt)
      throw Error(ErrorCode::kInvalidSpec,
                  source + ": field 'model': found nothing, expected a [model] table with name = "
                           "\"custom\" (levelset.model = \"custom\" flies it; docs/spec.md, "
                           "\"Custom models\")");
    toml::table with_grid = root;  // the custom reader checks the states against [grid]
    if (!with_grid.contains("grid")) with_grid.insert("grid", toml::table{{"axes", *section->get("axes")}});
    custom = read_custom_model_spec(with_grid, *mt, source);
  }
  hjb::levelset::LevelSetSpec spec = hjb::levelset::parse_levelset_spec(*section, source, first, nodes,
                                                              custom ? &*custom : nullptr);
  // A decomposed solve keeps the final time only (the time axis is the one-process build's).
  if (slab && !(spec.options.output_times.empty() ||
                (spec.options.output_times.size() == 1 &&
                 spec.options.output_times[0] == spec.options.final_time)))
    throw Error(ErrorCode::kInvalidSpec,
                source + ": field 'levelset.output_times': --decompose stores the final time "
                         "only; leave output_times out or build without --decompose");
  if (grid && !(spec.problem.grid == *grid))
    throw Error(ErrorCode::kInvalidSpec, source + ": field 'levelset.axes': differs from [grid]; "
                                                  "leave it out to use the [grid] axes");
  return spec;
}

namespace {

std::string metadata_at(const hjb::levelset::LevelSetSpec& spec, const hjb::levelset::LevelSetResult& r,
                        double time) {
  nlohmann::json meta = nlohmann::json::parse(r.summary.to_json());
  meta["solver"] = "levelset";
  meta["time"] = time;
  meta["dissipation"] = std::string(hjb::levelset::to_string(spec.options.dissipation));
  if (spec.options.time_to_reach) {
    meta["stored"] = "time_to_reach";
    meta["unreached"] = spec.unreached;
  } else {
    meta["stored"] = "value";
  }
  return meta.dump();
}

// The time to reach within horizon `time`: nodes first reached later (or never) read unreached.
Table time_to_reach_at(const hjb::levelset::LevelSetSpec& spec, const hjb::levelset::LevelSetResult& r,
                       double time) {
  std::vector<double> v(r.time_to_reach);
  for (double& t : v)
    if (!(t <= time)) t = spec.unreached;
  return Table(r.grid, std::move(v), metadata_at(spec, r, time));
}

}  // namespace

std::string levelset_metadata(const hjb::levelset::LevelSetSpec& spec,
                              const hjb::levelset::LevelSetResult& r) {
  return metadata_at(spec, r, r.times.back());
}

Table levelset_table(const hjb::levelset::LevelSetSpec& spec, const hjb::levelset::LevelSetResult& r) {
  if (spec.options.time_to_reach) return time_to_reach_at(spec, r, r.times.back());
  return Table(r.grid, r.values.back(), levelset_metadata(spec, r));
}

// The engine's arrays (levelset/solver.hpp) from the section's sizes alone (the target is not
// evaluated): per node the target and obstacle values, phi and the RK stage, the left and right
// derivatives of every axis, each kept output time, the time to reach and its previous phi; in
// double, so a product of sizes cannot wrap.
MemoryEstimate memory_levelset(const std::string& situation_toml, const std::string& source,
                               const Grid& grid) {
  toml::table root;
  try {
    root = toml::parse(situation_toml, source);
  } catch (const toml::parse_error& e) {
    throw Error(ErrorCode::kInvalidSpec, source + ": " + std::string(e.description()));
  }
  const toml::table* section = root["levelset"].as_table();
  double real = 8, outputs = 1;
  bool ttr = false;
  if (section) {
    if (const auto p = (*section)["precision"].value<std::string>()) real = *p == "float" ? 4 : 8;
    if (const toml::array* t = (*section)["output_times"].as_array())
      outputs = std::max<double>(1, static_cast<double>(t->size()));
    ttr = (*section)["time_to_reach"].value_or(false);
  }
  const double d = static_cast<double>(grid.ndim());
  const double per_node = 8 + 8 + real * (2 + 2 * d + 1) + 8 * outputs + (ttr ? 8 + real : 0);
  MemoryEstimate m;
  m.bytes = static_cast<double>(grid.size()) * per_node;
  std::ostringstream o;
  o << "grid " << static_cast<double>(grid.size()) << " nodes x " << per_node << " B";
  m.detail = o.str();
  return m;
}

void validate_levelset(const std::string& situation_toml, const std::string& source) {
  read_levelset_situation(situation_toml, source, nullptr);
}

// One table a situation: V at the final time, or the time to reach (not reached within
// final_time reads `unreached`) when the section asks for time_to_reach. A time axis needs
// hjb::levelset::solve_situation_tables (the one-process `hjtab build` calls it).
Table solve_levelset_spec(const std::string& situation_toml, const std::string& source, const Grid& grid,
                          const SolveObserver& /*observer: one solve, no sweeps to report*/) {
  const hjb::levelset::LevelSetSpec spec = read_levelset_situation(situation_toml, source, &grid);
  if (hjb::levelset::detail::march_times(spec.options).size() > 1)
    throw Error(ErrorCode::kInvalidSpec,
                source + ": field 'levelset.output_times': several times are stored by the "
                         "one-process `hjtab build` only; leave output_times out here");
  return levelset_table(spec, hjb::levelset::run_levelset_spec(spec));
}

}  // namespace hjtab::hjb::detail

namespace hjtab::hjb::levelset {

std::vector<double> situation_output_times(const std::string& situation_toml,
                                           const std::string& source) {
  const LevelSetSpec spec = hjb::detail::read_levelset_situation(situation_toml, source, nullptr);
  if (spec.options.output_times.empty()) return {};
  return detail::march_times(spec.options);
}

SituationTables solve_situation_tables(const std::string& situation_toml, const std::string& source,
                                       const Grid& grid, const SituationProgress& progress) {
  LevelSetSpec spec = hjb::detail::read_levelset_situation(situation_toml, source, &grid);
  spec.options.progress_context = progress.context;
  spec.options.progress = progress.on_step;
  LevelSetResult r = run_levelset_spec(spec);
  SituationTables out;
  out.times = r.times;
  out.summary = r.summary;
  for (std::size_t k = 0; k < r.times.size(); ++k)
    out.tables.push_back(spec.options.time_to_reach
                             ? hjb::detail::time_to_reach_at(spec, r, r.times[k])
                             : Table(r.grid, std::move(r.values[k]),  // no second copy of V
                                     hjb::detail::metadata_at(spec, r, r.times[k])));
  return out;
}

}  // namespace hjtab::hjb::levelset
