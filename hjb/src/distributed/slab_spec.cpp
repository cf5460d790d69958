// Dispatch of a decomposed situation to the slab driver of its solver; the level-set [levelset]
// section is read and its table built by build_entry.cpp's functions.
#include "hjtab/hjb/distributed/slab_spec.hpp"

#include <variant>

#include "../levelset/build_entry.hpp"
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

Table solve_levelset_slab_spec(const std::string& text, const std::string& source,
                               const Grid& grid, SlabComm& comm, SlabLayout& layout) {
  const levelset::LevelSetSpec spec = detail::read_levelset_situation(text, source, &grid);
  const levelset::LevelSetResult r = std::visit(
      [&](const auto& m) {
        return levelset::solve_levelset_slab(m, spec.problem, spec.options, comm, &layout);
      },
      spec.model);
  if (comm.rank() != 0) return Table{};
  return detail::levelset_table(spec, r);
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
