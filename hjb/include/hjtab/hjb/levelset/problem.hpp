// Level-set problem (grid, boundary conditions, target and obstacle functions) and result
// (values at the requested times, time to reach, summary) with conversion to Table/TableSet.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "hjtab/hjb/levelset/options.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::hjb::levelset {

struct LevelSetProblem {
  Grid grid;
  // One per axis; empty: periodic axes periodic, the others extrapolated away from zero
  // (ToolboxLS).
  std::vector<Boundary> boundary;
  std::vector<double> target;    // phi_0 at the nodes, negative inside the target set
  std::vector<double> obstacle;  // optional, negative inside obstacles: V = max(V, -obstacle)
  // A decomposed solve's slab (slab_nodes > 0): target and obstacle hold only the nodes
  // slab_first .. slab_first + slab_nodes, so no rank stores the whole grid.
  std::size_t slab_first = 0, slab_nodes = 0;
  void validate() const;         // throws hjtab::Error(kInvalidArgument)
  std::vector<Boundary> resolved_boundary() const;
};

struct LevelSetResult {
  Grid grid;
  std::vector<double> times;                // times to go of the kept outputs, ascending
  std::vector<std::vector<double>> values;  // V(., t) for each kept time
  std::vector<double> time_to_reach;        // if asked: first tau with V <= 0 (interpolated), +inf
  LevelSetSummary summary;

  // One Table per kept time; several times become a TableSet with situation parameter "t".
  TableSet to_table_set(const std::string& extra_metadata_json = "{}") const;
  // Time to reach with never-reached nodes set to `unreached` (a Table holds finite values only).
  Table time_to_reach_table(double unreached) const;
};

// Gradient of a table at x: central differences at the nodes of the enclosing cell (one-sided at
// non-periodic edges), interpolated multilinearly; out-of-domain points are clamped.
std::vector<double> gradient_at(const Table& table, std::span<const double> x);

// The optimal control of `model` at x from the table's gradient (the most asked-for toolbox call).
template <class Model>
std::vector<double> optimal_control_at(const Model& model, const Table& table,
                                       std::span<const double> x) {
  const std::vector<double> p = gradient_at(table, x);
  return model.optimal_control(x, p);
}

}  // namespace hjtab::hjb::levelset
