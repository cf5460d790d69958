// The family of a 6-D table's cloud, from the scenario's grid (see dynamic_table.hpp).
#include "hjtab/sim/dynamic_table.hpp"

#include <variant>

#include "hjtab/hjb/spec.hpp"

namespace hjtab::sim {

bool dynamic_table(const Scenario& sc) { return std::holds_alternative<hjb::Auv3dof>(sc.model); }

std::vector<hjb::CloudFamilyAxis> cloud_family(const Scenario& sc) {
  if (!dynamic_table(sc)) return {};
  const Grid grid = hjb::plan_build(sc.table_toml, sc.source.string() + " [table]").grid;
  std::vector<hjb::CloudFamilyAxis> family;
  for (std::size_t k = 3; k < 6 && k < grid.ndim(); ++k) {
    const Axis& a = grid.axis(k);
    family.push_back({k, a.lo, a.hi, a.n});
  }
  return family;
}

}  // namespace hjtab::sim
