// Dispatch of a decomposed situation to the slab driver of its solver; the level-set [levelset]
// section is read as in build_entry.cpp and its table built the same way.
#include "hjtab/hjb/distributed/slab_spec.hpp"

#include <nlohmann/json.hpp>
#include <toml++/toml.h>
#include <variant>

#include "hjtab/error.hpp"
#include "hjtab/hjb/distributed/levelset_slab.hpp"
#include "hjtab/hjb/levelset/spec.hpp"

namespace hjtab::hjb {
namespace detail {
Table solve_semi_lagrangian_slab_spec(const std::string& text, const std::string& source,
                                      const Grid& grid, SlabComm& comm, SlabLayout& layout,
                                      const SolveObserver& observer);
}  // namespace detail

namespace {

levelset::LevelSetSpec read_levelset(const std::string& text, const std::string& source,
                                     const Grid& grid) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw Error(ErrorCode::kInvalidSpec, source + ": " + std::string(e.description()));
  }
  toml::table* section = root["levelset"].as_table();
  if (!section)
    throw Error(ErrorCode::kInvalidSpec,
                source + ": field 'levelset': found nothing, expected a [levelset] table");
  if (!section->contains("axes")) {
    toml::array axes;
    if (const toml::array* g = root["grid"]["axes"].as_array())
      for (const auto& a : *g) axes.push_back(*a.as_table());
    section->insert("axes", axes);
  }
  levelset::LevelSetSpec spec = levelset::parse_levelset_spec(*section, source);
  if (!(spec.problem.grid == grid))
    throw Error(ErrorCode::kInvalidSpec, source + ": field 'levelset.axes': differs from [grid]");
  return spec;
}

Table solve_levelset_slab_spec(const std::string& text, const std::string& source,
                               const Grid& grid, SlabComm& comm, SlabLayout& layout) {
  const levelset::LevelSetSpec spec = read_levelset(text, source, grid);
  const levelset::LevelSetResult r = std::visit(
      [&](const auto& m) {
        return levelset::solve_levelset_slab(m, spec.problem, spec.options, comm, &layout);
      },
      spec.model);
  if (comm.rank() != 0) return Table{};
  nlohmann::json meta = nlohmann::json::parse(r.summary.to_json());
  meta["solver"] = "levelset";
  if (spec.options.time_to_reach) {
    Table t = r.time_to_reach_table(spec.options.final_time);
    meta["stored"] = "time_to_reach";
    t.metadata_json = meta.dump();
    return t;
  }
  meta["stored"] = "value";
  meta["time"] = r.times.back();
  return Table(r.grid, r.values.back(), meta.dump());
}

}  // namespace

Table solve_situation_slab(const BuildPlan& plan, std::size_t k, SlabComm& comm, SlabLayout& layout,
                           const SolveObserver& observer) {
  const std::string& text = plan.situations.at(k).toml;
  if (plan.solver == "semi_lagrangian")
    return detail::solve_semi_lagrangian_slab_spec(text, plan.source, plan.grid, comm, layout,
                                                   observer);
  if (plan.solver == "levelset")
    return solve_levelset_slab_spec(text, plan.source, plan.grid, comm, layout);
  throw Error(ErrorCode::kInvalidArgument,
              plan.source + ": --decompose: solver \"" + plan.solver + "\" has no slab driver");
}

}  // namespace hjtab::hjb
