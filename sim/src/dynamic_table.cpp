// The family of a 6-D table's cloud, from the scenario's grid (see dynamic_table.hpp).
#include "hjtab/sim/dynamic_table.hpp"

#include <variant>

#include "hjtab/hjb/spec.hpp"

namespace hjtab::sim {
namespace {
// Family nodes per grid spacing: the surge is slow (m11 / (2 |X_uu| u) ~ 20 s at 0.5 m/s), so a
// cloud started from a velocity node off the sensed u by du misplaces z* by about du Delta;
// at the grid's own spacing (0.27 m/s) that was up to 0.33 m over a 2.5 s horizon.
constexpr std::size_t kFamilyRefinement = 4;
}  // namespace

bool dynamic_table(const Scenario& sc) { return std::holds_alternative<hjb::Auv3dof>(sc.model); }

std::vector<hjb::CloudFamilyAxis> cloud_family(const Scenario& sc) {
  if (!dynamic_table(sc)) return {};
  const Grid grid = hjb::plan_build(sc.table_toml, sc.source.string() + " [table]").grid;
  std::vector<hjb::CloudFamilyAxis> family;
  for (std::size_t k = 3; k < 6 && k < grid.ndim(); ++k) {
    const Axis& a = grid.axis(k);
    family.push_back({k, a.lo, a.hi, kFamilyRefinement * (a.n - 1) + 1});
  }
  return family;
}

}  // namespace hjtab::sim
