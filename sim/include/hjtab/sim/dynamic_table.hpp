// Tables over the full 3-DOF state (hjb's auv3dof: x, y, psi, u, v, r; thrust and yaw moment as
// controls): the controller senses the plant's whole state and its controls drive the auv3dof
// plant as they are, with no inner loop in between.
#pragma once
#include <vector>

#include "hjtab/hjb/cloud.hpp"
#include "hjtab/sim/scenario.hpp"

namespace hjtab::sim {

// Whether the scenario's [table.model] is auv3dof (its controls are forces, its state is 6-D).
bool dynamic_table(const Scenario& sc);

// The cloud's family over the body velocities: [table.grid]'s u, v, r ranges (state indices 3,
// 4, 5) at 4 family nodes per grid spacing, so each step starts its attainable set from a
// velocity node near the sensed one. Empty unless dynamic_table(sc).
std::vector<hjb::CloudFamilyAxis> cloud_family(const Scenario& sc);

}  // namespace hjtab::sim
