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
  // Games (a model with kDisturbanceDim > 0): samples per disturbance dimension, ends included;
  // empty: kDefaultDisturbanceSamples each. Refused for a model without disturbances.
  std::vector<std::size_t> disturbance_samples;
  static constexpr std::size_t kDefaultDisturbanceSamples = 3;  // both ends and the midpoint
  double tolerance = 1e-6;                   // sup-norm change that stops the iteration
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
  std::string termination;            // "converged", "max_iterations", "policy_stable", "horizon"
  std::size_t iterations = 0;         // Bellman sweeps (value iterations and policy improvements)
  std::size_t linear_solves = 0;      // policy evaluations
  std::vector<std::string> linear_solvers;  // per policy evaluation: "umfpack" or "bicgstab"
  std::vector<double> residuals;      // sup-norm change after each sweep
  double wall_seconds = 0.0;
  double dt = 0.0;
  std::size_t controls = 0;
  std::size_t disturbances = 0;       // disturbance samples of a game; 0 without disturbances
  std::size_t nodes = 0;
  double node_control_updates = 0.0;  // dynamics + interpolation evaluations (x disturbances)
};

// Called after each sweep with (sweep, sup-norm change); keeps the solver free of I/O.
struct SolveObserver {
  void* context = nullptr;
  void (*on_sweep)(void* context, std::size_t sweep, double residual) = nullptr;
  void operator()(std::size_t sweep, double residual) const {
    if (on_sweep) on_sweep(context, sweep, residual);
  }
};

}  // namespace hjtab::hjb
