// The Proposition 1 study (seed section IV): the closed-loop cost sum_k J_k of the applied AS-MPC
// steps until the target is reached, against the table's optimal value V(x0), per horizon Delta.
// The controller is a callback (hjb does not link the runtime): the CLI and the tests wire
// hjt_asmpc_step in; the plant is the model's own dynamics under RK4 (detail::integrate).
#pragma once
#include <cstddef>
#include <functional>
#include <vector>

#include "hjtab/hjb/model_params.hpp"

namespace hjtab::hjb::report {

// The control sequence to apply over the next Delta from `state` (segments x control_dim values,
// applied in equal parts of Delta). Throws to stop the run.
using ClosedLoopController = std::function<std::vector<double>(const std::vector<double>& state)>;
using ClosedLoopValue = std::function<double(const std::vector<double>& state)>;

struct ClosedLoopOptions {
  double delta = 1.0;                  // the horizon of the cloud the controller scores [s]
  std::vector<double> target_center;   // reached when |x[0..c) - center| <= radius
  double target_radius = 0.0;
  double max_time = 100.0;             // a run that has not reached the target by then fails
  double time_weight = 1.0;            // running cost l = time_weight + sum_k R_k u_k^2
  std::vector<double> control_weights;
  std::size_t pieces = 32;             // sub-intervals per step in which the crossing is located
  double max_step = 0.0;               // RK4 step bound; 0: min(piece, 0.5 / K_f)
};

struct ClosedLoopRun {
  std::vector<double> start;
  double value0 = 0.0;                 // V(x0) from the table
  double cost = 0.0;                   // sum_k J_k, the last step cut where it enters the target
  bool reached = false;
  std::vector<double> step_costs;      // J_k of each applied step
  std::vector<double> value_drops;     // V(x_k) - V(x_{k+1}): what the optimal process pays there
  std::vector<std::vector<double>> path;  // x_0, x_1, ... and the crossing state last
};

// One closed loop from `start` with `model` as the plant.
ClosedLoopRun closed_loop_run(const AnyModel& model, const ClosedLoopController& controller,
                              const ClosedLoopValue& value, const std::vector<double>& start,
                              const ClosedLoopOptions& options);

// What the study reports per Delta over its runs (reached runs only in the means).
struct ClosedLoopSummary {
  double delta = 0.0;
  std::size_t runs = 0, reached = 0;
  double mean_ratio = 0.0, min_ratio = 0.0, max_ratio = 0.0;  // cost / V(x0)
  // Proposition 1 (ii): mean over the steps of |J_k - (V(x_k) - V(x_{k+1}))| / Delta, the per-step
  // gap to the optimal process's cost as the table measures it (0 on an optimal process).
  double mean_step_gap = 0.0;
};
ClosedLoopSummary summarize(double delta, const std::vector<ClosedLoopRun>& runs);

}  // namespace hjtab::hjb::report
