// The SL solvers' instantiations for custom models, declared extern: they are compiled once in
// src/custom/sl_shapes_d*.cpp (one file per state count, so ninja builds them in parallel).
#pragma once
#include <vector>

#include "hjtab/hjb/custom/custom_model.hpp"
#include "hjtab/hjb/distributed/sl_slab.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"

#define HJTAB_CUSTOM_SL_SIGNATURES(PREFIX, D, C, Dd)                                             \
  PREFIX std::vector<double> solve_semi_lagrangian<CustomModel<D, C, Dd>>(                      \
      const CustomModel<D, C, Dd>&, const Grid&, const Problem&, const SolverOptions&,          \
      SolveSummary&, const SolveObserver&);                                                      \
  PREFIX std::vector<double> solve_semi_lagrangian_slab<CustomModel<D, C, Dd>>(                 \
      const CustomModel<D, C, Dd>&, const Grid&, const Problem&, const SolverOptions&,          \
      SlabComm&, SolveSummary&, SlabLayout*, const SolveObserver&);
#define HJTAB_CUSTOM_SL_EXTERN(D, C, Dd) HJTAB_CUSTOM_SL_SIGNATURES(extern template, D, C, Dd)
#define HJTAB_CUSTOM_SL_INSTANTIATE(D, C, Dd) HJTAB_CUSTOM_SL_SIGNATURES(template, D, C, Dd)

namespace hjtab::hjb {
HJTAB_CUSTOM_SHAPES(HJTAB_CUSTOM_SL_EXTERN)
}  // namespace hjtab::hjb
