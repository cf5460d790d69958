// One situation of a build plan solved by all ranks together, its grid split into slabs along
// the first axis (`hjtab build --decompose`): semi-Lagrangian or level-set.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "hjtab/hjb/distributed/slab.hpp"
#include "hjtab/hjb/spec.hpp"

namespace hjtab::hjb {

// One rank's share of a decomposed situation: the stored values of its owned slabs (nodes
// layout.begin * slab .. layout.end * slab) and the situation's metadata, the same on every rank
// (whole-grid numbers such as the Lipschitz constant or the minimum come from reductions).
struct SlabTable {
  std::vector<double> owned;
  std::string metadata_json = "{}";
};

// Collective: every rank of `comm` calls it for the same k; `layout` receives this rank's slabs
// and halo. The owned values equal the nodes of solve_situation's table. Throws
// hjtab::Error(kInvalidArgument) for what the decomposition cannot do (policy iteration, float
// level sets, too few slabs for the ranks).
SlabTable solve_situation_slab(const BuildPlan& plan, std::size_t k, SlabComm& comm,
                               SlabLayout& layout, const SolveObserver& observer = {});

}  // namespace hjtab::hjb
