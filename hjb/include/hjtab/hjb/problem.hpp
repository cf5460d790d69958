// Optimal-control problems for the semi-Lagrangian solver (minimum time, discounted, finite
// horizon), their penalties, the solver's options and the summary every solve returns.
#pragma once
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace hjtab::hjb {

enum class ProblemKind { kMinimumTime, kDiscounted, kFiniteHorizon };
enum class FootScheme { kEuler, kHeun };
enum class Scheme { kValueIteration, kPolicyIteration };
enum class OutOfDomain { kClamp, kExitCost };
enum class LinearSolver { kAuto, kUmfpack, kBicgstab };

// Obstacles live in the first two state coordinates (x, y of every planar model).
struct CircleObstacle {
  double cx = 0, cy = 0, radius = 0;
};
struct BoxObstacle {
  double xlo = 0, ylo = 0, xhi = 0, yhi = 0;
};
// A state constraint lo <= x[axis] <= hi, enforced by a penalty on the violation.
struct StateConstraint {
  std::size_t axis = 0;
  double lo = -INFINITY, hi = INFINITY;
};

struct Problem {
  ProblemKind kind = ProblemKind::kMinimumTime;
  // Target (minimum time; distance term of the terminal cost): a ball about `target_center`
  // in the first target_center.size() state coordinates.
  std::vector<double> target_center;
  double target_radius = 0.0;
  // Quadratic running cost (x - x_ref)' diag(q) (x - x_ref) + (u - u_ref)' diag(r) (u - u_ref);
  // differences along periodic axes are wrapped to half a period.
  std::vector<double> q, r, x_ref, u_ref;
  double discount_rate = 1.0;  // lambda [1/s], discounted problems
  double horizon = 1.0;        // T [s], finite horizon
  std::vector<double> q_terminal;          // g = (x - x_ref)' diag(q_terminal) (x - x_ref)
  double terminal_distance_weight = 0.0;   //   + w max(|x - c| - radius, 0)
  // Continuous penalties added to the running cost: weight x (margin + depth) inside an obstacle,
  // weight x (margin - distance) within `margin` of it, 0 farther; weight x violation for constraints.
  std::vector<CircleObstacle> circles;
  std::vector<BoxObstacle> boxes;
  std::vector<StateConstraint> constraints;
  double penalty_weight = 10.0;
  double penalty_margin = 0.0;
  OutOfDomain out_of_domain = OutOfDomain::kClamp;
  double exit_cost = 1.0;  // value of a foot outside the domain (Kruzkov units for minimum time)
};

struct SolverOptions {
  Scheme scheme = Scheme::kPolicyIteration;
  // Value iterations (and policy iteration's warm sweeps) in place, Gauss-Seidel with alternating
  // directions, where the model has translation axes (axis 0 among them); Jacobi otherwise.
  bool gauss_seidel = true;
  FootScheme foot = FootScheme::kEuler;
  double dt = 0.0;   // time step h [s]; 0: cfl x (smallest spacing) / K
  double cfl = 1.0;
  // 1: multilinear feet (above). 2: limited cubic interpolation, Heun feet, exact target entry
  // (cubic_kernel.hpp, target_crossing.hpp); value iteration only (docs/spec.md).
  int order = 1;
  std::vector<std::size_t> control_samples;  // per control dimension; empty: 5 each
  // The accuracy that stops the iteration, in the table's units: seconds of T for minimum time,
  // cost units otherwise; the a-posteriori bound of stop_rule.hpp must be at most this.
  double tolerance = 1e-6;
  // Minimum time [s]: the seconds bound is asked for nodes with T up to this (the spec passes its
  // time_cap); it is lowered to the largest T double precision resolves to `tolerance`.
  double tolerance_horizon = INFINITY;
  // Games (a model with kDisturbanceDim > 0): samples per disturbance dimension, ends included;
  // empty: kDefaultDisturbanceSamples each. Refused for a model without disturbances.
  std::vector<std::size_t> disturbance_samples;
  static constexpr std::size_t kDefaultDisturbanceSamples = 3;  // both ends and the midpoint
  std::size_t max_iterations = 100000;
  std::size_t warm_sweeps = 10;              // value iterations before the first policy solve
  LinearSolver linear_solver = LinearSolver::kAuto;
  double direct_memory_limit = 4e9;  // [bytes] UMFPACK estimate above which BiCGSTAB is used
  double direct_flop_limit = 2e10;   // UMFPACK flop estimate above which BiCGSTAB is used
  double linear_tolerance = 1e-13;   // BiCGSTAB relative residual
};

struct SolveSummary {
  std::string scheme;                 // "value_iteration" or "policy_iteration"
  std::string sweeps = "jacobi";      // value iterations: "gauss_seidel" or "jacobi"
  // "converged", "policy_stable" (both: the bound holds), "max_iterations", "precision_limit"
  // (the change at the rounding floor, the bound not met), "horizon" (finite horizon)
  std::string termination;
  std::size_t iterations = 0;         // Bellman sweeps (value iterations and policy improvements)
  std::size_t linear_solves = 0;      // policy evaluations
  std::vector<std::string> linear_solvers;  // per policy evaluation: "umfpack" or "bicgstab"
  std::vector<double> residuals;      // sup-norm change after each sweep (Kruzkov for min time)
  // The stop rule (stop_rule.hpp): tolerance and a-posteriori error bound in the table's units
  // ("s" minimum time, "cost" otherwise; empty for the finite horizon, which is not iterative).
  std::string tolerance_unit;
  double tolerance = 0.0;
  double error_bound = NAN;           // at termination, over the covered nodes
  std::vector<double> error_bounds;   // after each sweep
  double contraction = 1.0;           // beta per sweep
  double bound_horizon = INFINITY;    // minimum time: the bound covers nodes with T <= this [s]
  std::size_t nodes_beyond_horizon = 0;  // nodes it does not cover (T above it, unreached)
  bool bound_rigorous = true;         // false for order 2 (limited cubic: not proven to contract)
  bool converged = false;             // the bound holds (finite horizon: true, nothing iterates)
  double wall_seconds = 0.0;
  double dt = 0.0;
  std::size_t controls = 0;
  std::size_t disturbances = 0;       // disturbance samples of a game; 0 without disturbances
  std::size_t nodes = 0;
  double node_control_updates = 0.0;  // dynamics + interpolation evaluations (x disturbances)
};

// A sweep as progress reports show it: the change, the error bound in the table's units, and
// the observed contraction with the sweeps it predicts until the tolerance (NaN: unknown).
struct SweepProgress {
  std::size_t sweep = 0;
  double change = 0.0;             // sup-norm change (solver units: Kruzkov for minimum time)
  double bound = NAN;              // error bound in `unit`; NaN for the finite horizon
  double tolerance = NAN;
  const char* unit = "";           // "s", "cost" or "" (finite horizon)
  double rate = NAN;               // geometric mean of recent change ratios
  double sweeps_left = NAN;        // at that rate; 0 once the bound holds
};

// Called after each sweep with (sweep, sup-norm change) and, where set, with the full progress;
// keeps the solver free of I/O.
struct SolveObserver {
  void* context = nullptr;
  void (*on_sweep)(void* context, std::size_t sweep, double residual) = nullptr;
  void (*on_progress)(void* context, const SweepProgress& progress) = nullptr;
  void operator()(std::size_t sweep, double residual) const {
    if (on_sweep) on_sweep(context, sweep, residual);
  }
  void operator()(const SweepProgress& p) const {
    if (on_sweep) on_sweep(context, p.sweep, p.change);
    if (on_progress) on_progress(context, p);
  }
};

}  // namespace hjtab::hjb
