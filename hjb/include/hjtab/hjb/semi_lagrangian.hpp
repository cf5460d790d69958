// Semi-Lagrangian (Falcone-Ferretti) solver templated over the model: value iteration (in-place
// Gauss-Seidel or Jacobi, OpenMP) and Howard policy iteration, Euler or Heun feet, multilinear;
// or (SolverOptions::order = 2) limited cubic feet, Heun, exact target entry, value iteration.
// A game (a model with disturbances) takes the upper value: min over controls, max over
// disturbance samples, in every value-iteration scheme; policy iteration refuses it. The node
// updates are detail::SlSolver (sl_solver.hpp); this header drives the iteration.
#pragma once
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "hjtab/hjb/model.hpp"
#include "hjtab/hjb/problem.hpp"
#include "hjtab/hjb/sl_node_terms.hpp"
#include "hjtab/hjb/sl_solver.hpp"
#include "hjtab/hjb/stop_rule.hpp"
#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb {

// Minimum-time values: T = -log(1 - v) from the Kruzkov transform, `cap` where v reaches 1.
double kruzkov_to_time(double v, double cap);

// The value function of `problem` for `model` on `grid`. For minimum time the returned values
// are Kruzkov v = 1 - exp(-T) (convert with kruzkov_to_time); otherwise the cost itself.
template <Model M>
std::vector<double> solve_semi_lagrangian(const M& model, const Grid& grid, const Problem& problem,
                                          const SolverOptions& options, SolveSummary& summary,
                                          const SolveObserver& observer = {});

template <Model M>
std::vector<double> solve_semi_lagrangian(const M& model, const Grid& grid, const Problem& problem,
                                          const SolverOptions& options, SolveSummary& summary,
                                          const SolveObserver& observer) {
  const auto start = std::chrono::steady_clock::now();
  detail::SlSolver<M> s(model, grid, problem, options);
  summary = SolveSummary{};
  summary.dt = s.dt();
  summary.controls = s.control_count();
  summary.disturbances = s.disturbance_count();
  summary.nodes = s.size();
  std::vector<double> v = s.initial_values(), next(v.size());
  const bool gauss_seidel = options.gauss_seidel && s.gauss_seidel_ready();
  auto value_sweep = [&] {
    if (gauss_seidel) return s.gauss_seidel_sweep(v, summary.iterations);
    const double change = s.sweep(v, next, nullptr, summary.iterations + 1);
    v.swap(next);
    return change;
  };
  if (problem.kind == ProblemKind::kFiniteHorizon) {
    // Not iterative: the backward march is the scheme's exact result, no tolerance applies.
    summary.scheme = "backward_march";
    for (std::size_t k = 0; k < s.steps(); ++k) {
      const double change = s.sweep(v, next, nullptr, summary.iterations + 1);
      v.swap(next);
      summary.residuals.push_back(change);
      ++summary.iterations;
      SweepProgress p;
      p.sweep = summary.iterations;
      p.change = change;
      p.sweeps_left = static_cast<double>(s.steps() - summary.iterations);
      observer(p);
    }
    summary.termination = "horizon";
    summary.converged = true;
  } else {
    // Stop when the a-posteriori bound (stop_rule.hpp) in the table's units meets the tolerance;
    // Jacobi and Gauss-Seidel sweeps both contract by beta in the sup norm.
    StopTracker stop(StopRule(problem.kind, sweep_contraction(problem, s.dt()), options.tolerance,
                              options.tolerance_horizon),
                     options.order == 1, summary, observer);
    summary.sweeps = gauss_seidel ? "gauss_seidel" : "jacobi";
    summary.termination = "max_iterations";
    // Value sweeps until the bound holds, the change stalls at the rounding floor, or the limit.
    auto value_iterate = [&] {
      while (summary.iterations < options.max_iterations) {
        if (stop.record(value_sweep(), v).met) {
          summary.termination = "converged";
          return;
        }
        if (stop.stalled()) {
          summary.termination = "precision_limit";
          return;
        }
      }
    };
    if (options.scheme == Scheme::kValueIteration) {
      summary.scheme = "value_iteration";
      value_iterate();
    } else {
      // Policy iteration: each evaluation solves its policy exactly (up to the linear solver);
      // the stop rule is the same bound on the Bellman sweep after it. A stable policy without
      // the bound (an inexact evaluation) goes on with value sweeps.
      summary.scheme = "policy_iteration";
      bool done = false;
      for (std::size_t k = 0; k < options.warm_sweeps && summary.iterations < options.max_iterations; ++k)
        if (stop.record(value_sweep(), v).met) {
          summary.termination = "converged";
          done = true;
          break;
        }
      std::vector<int> policy(v.size(), 0), previous;
      while (!done && summary.iterations < options.max_iterations) {
        const double change = s.sweep(v, next, &policy, summary.iterations + 1);
        v.swap(next);
        const bool stable = policy == previous;
        if (stop.record(change, v).met) {
          summary.termination = stable ? "policy_stable" : "converged";
          done = true;
        } else if (stable) {
          value_iterate();
          done = true;
        } else if (stop.stalled()) {
          summary.termination = "precision_limit";
          done = true;
        } else {
          summary.linear_solvers.push_back(s.evaluate_policy(policy, v));
          ++summary.linear_solves;
          previous.swap(policy);
          policy.assign(v.size(), 0);
        }
      }
    }
  }
  s.restore_target(v);
  summary.node_control_updates = s.updates();
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return v;
}

}  // namespace hjtab::hjb
