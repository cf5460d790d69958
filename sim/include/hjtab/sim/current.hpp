// How the closed loop's current changes (a scenario's [disturbance] schedule) and how a
// controller is told the current: a measured or estimated current expressed in the table's
// situation parameters (the [[sweep]]s of model.current_speed / current_direction / current[i]).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "hjtab/hjtab.h"
#include "hjtab/sim/scenario.hpp"

namespace hjtab::sim {

// The plant's current at time t: the last current_schedule entry with t_i <= t, else `current`.
std::array<double, 2> current_at(const Scenario& sc, double t);

// The table's situation parameters for a world-frame current. A parameter swept over
// model.current_speed takes |w|, model.current_direction atan2(wy, wx) in degrees (written as
// the multiple of 360 nearest the swept directions, so 350 deg lies next to 0), model.current[i]
// w_i; any other parameter keeps situation 0's value.
class SituationParams {
 public:
  // From the scenario's [table] sweeps (name -> key) and the table's parameters. Throws
  // hjtab::Error (kInvalidArgument) when a table parameter is not one of the scenario's sweeps.
  SituationParams(const Scenario& sc, const hjt_table* table, const std::string& table_name);
  // Whether any parameter depends on the current (else set_params would change nothing).
  bool any() const { return any_; }
  std::vector<double> operator()(const std::array<double, 2>& w) const;

 private:
  enum Kind { kOther, kSpeed, kDirection, kX, kY };
  std::vector<Kind> kinds_;
  std::vector<double> fixed_;                    // situation 0's values
  std::vector<std::vector<double>> swept_;       // each parameter's values over the situations
  bool any_ = false;
};

}  // namespace hjtab::sim
