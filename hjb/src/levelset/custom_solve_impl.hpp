// Definitions of custom_solve.hpp's templates: the tables' kind picks the kernel, and the
// Engine (or the slab engine) is instantiated for it in both precisions.
#pragma once
#include "custom_kernel.hpp"
#include "custom_solve.hpp"
#include "hjtab/hjb/distributed/levelset_slab.hpp"
#include "hjtab/hjb/levelset/solver.hpp"

namespace hjtab::hjb::levelset::detail {

template <std::size_t D>
LevelSetResult solve_custom(const std::shared_ptr<const CustomTables>& tables,
                            const LevelSetProblem& prob, const LevelSetOptions& opt) {
  if (tables->kind == CustomTables::Kind::kSampled)
    return solve_levelset(CustomAt<D, CustomSampledAt>{tables}, prob, opt);
  if (tables->costate) return solve_levelset(CustomAt<D, CustomCostateAt>{tables}, prob, opt);
  // One or two columns (a turn rate; a control and a disturbance) unrolled, others at run time.
  switch (tables->nu + tables->nd) {
    case 1: return solve_levelset(CustomAt<D, CustomAffine<1>::template At>{tables}, prob, opt);
    case 2: return solve_levelset(CustomAt<D, CustomAffine<2>::template At>{tables}, prob, opt);
    default: return solve_levelset(CustomAt<D, CustomAffine<0>::template At>{tables}, prob, opt);
  }
}

template <std::size_t D>
LevelSetResult solve_custom_slab(const std::shared_ptr<const CustomTables>& tables,
                                 const LevelSetProblem& prob, const LevelSetOptions& opt,
                                 hjb::SlabComm& comm, hjb::SlabLayout* layout_out) {
  if (tables->kind == CustomTables::Kind::kSampled)
    return solve_levelset_slab(CustomAt<D, CustomSampledAt>{tables}, prob, opt, comm, layout_out);
  if (tables->costate)
    return solve_levelset_slab(CustomAt<D, CustomCostateAt>{tables}, prob, opt, comm, layout_out);
  return solve_levelset_slab(CustomAt<D, CustomAffine<0>::template At>{tables}, prob, opt, comm,
                             layout_out);
}

}  // namespace hjtab::hjb::levelset::detail
