// Dispatch of a decomposed situation to the slab driver of its solver; the level-set [levelset]
// section is read and its metadata built by build_entry.cpp's functions.
#include "hjtab/hjb/distributed/slab_spec.hpp"

#include <cmath>
#include <variant>

#include "../levelset/build_entry.hpp"
#include "hjtab/error.hpp"
#include "hjtab/hjb/distributed/levelset_slab.hpp"
#include "hjtab/hjb/levelset/spec.hpp"

namespace hjtab::hjb {
namespace detail {
SlabTable solve_semi_lagrangian_slab_spec(const std::string& text, const std::string& source,
                                          const Grid& grid, SlabComm& comm, SlabLayout& layout,
                                          const SolveObserver& observer);
}  // namespace detail

namespace {

SlabTable solve_levelset_slab_spec(const std::string& text, const std::string& source,
                                   const Grid& grid, SlabComm& comm, SlabLayout& layout) {
  const hjb::levelset::LevelSetSpec spec =
      detail::read_levelset_situation(text, source, &grid, &comm);
  hjb::levelset::LevelSetResult r = std::visit(
      [&](const auto& m) {
        return hjb::levelset::solve_levelset_slab(m, spec.problem, spec.options, comm, &layout);
      },
      spec.model);
  SlabTable t;
  t.metadata_json = detail::levelset_metadata(spec, r);
  if (spec.options.time_to_reach) {  // as LevelSetResult::time_to_reach_table, node by node
    t.owned = std::move(r.time_to_reach);
    for (double& x : t.owned)
      if (!std::isfinite(x)) x = spec.unreached;
  } else {
    t.owned = std::move(r.values.back());
  }
  return t;
}

}  // namespace

SlabTable solve_situation_slab(const BuildPlan& plan, std::size_t k, SlabComm& comm,
                               SlabLayout& layout, const SolveObserver& observer) {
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
