// One situation of a build plan solved by all ranks together, its grid split into slabs along
// the first axis (`hjtab build --decompose`): semi-Lagrangian or level-set.
#pragma once
#include <cstddef>

#include "hjtab/hjb/distributed/slab.hpp"
#include "hjtab/hjb/spec.hpp"

namespace hjtab::hjb {

// Collective: every rank of `comm` calls it for the same k. Returns the situation's table on rank
// 0 (as solve_situation would) and an empty Table elsewhere; `layout` receives this rank's slabs
// and halo. Throws hjtab::Error(kInvalidArgument) for what the decomposition cannot do
// (policy iteration, float level sets, too few slabs for the ranks).
Table solve_situation_slab(const BuildPlan& plan, std::size_t k, SlabComm& comm, SlabLayout& layout,
                           const SolveObserver& observer = {});

}  // namespace hjtab::hjb
