// Whether a table fits a scenario, checked before anything flies: a table of another model read
// under a kinematic plant would take thrust for speed and fly into obstacles without an error.
#pragma once
#include <string>

#include "hjtab/hjtab.h"
#include "hjtab/sim/scenario.hpp"

namespace hjtab::sim {

// Throws hjtab::Error (kInvalidArgument) naming `table_name`, the scenario and the mismatch when
// the table's model (name, control bounds, current: its metadata read by hjb's model reader) is
// not the scenario's [table.model]; when its axes (count, names, units, periodicity) are not the
// scenario's [table.grid] or not in the plant's units (x, y in m, psi in rad); or when its first
// CLOUD section is not [controller]'s (state and control sizes, horizon, levels).
// Throws hjtab::Error (kInvalidSpec) naming the scenario when a 6-D table (its [table.model] is
// auv3dof) would not fly on its plant: the plant is not auv3dof, or the table's thrust or moment
// box is not inside [plant]'s (the controls reach the plant as they are, no inner loop).
void check_plant(const Scenario& sc);

void check_table(const Scenario& sc, const hjt_table* table, const std::string& table_name);

}  // namespace hjtab::sim
