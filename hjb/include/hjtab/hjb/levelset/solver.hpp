// The level-set solver: phi_tau = H(x, grad phi) marched in time to go tau from phi_0 = target;
// Lax-Friedrichs flux, upwind/ENO/WENO derivatives, TVD-RK, a template over the model's kernel.
#pragma once
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/hjb/levelset/engine.hpp"
#include "hjtab/hjb/levelset/problem.hpp"

namespace hjtab::hjb::levelset {
namespace detail {

int stages_of(Integrator integrator);
std::vector<double> march_times(const LevelSetOptions& opt);  // kept times, ascending

template <class Model, class R>
LevelSetResult solve(const Model& model, const LevelSetProblem& prob, const LevelSetOptions& opt) {
  opt.validate();
  prob.validate();
  if (prob.slab_nodes)
    throw Error(ErrorCode::kInvalidArgument,
                "levelset: the problem holds one slab of the grid; solve it with solve_levelset_slab");
  constexpr std::size_t D = Model::kDim;
  using Kernel = decltype(model.template kernel<R>(prob.grid));
  Engine<Kernel, R, D> engine(model.template kernel<R>(prob.grid), prob, opt);

  LevelSetResult res;
  res.grid = prob.grid;
  res.times = march_times(opt);
  res.values.assign(res.times.size(), std::vector<double>(prob.grid.size()));
  const std::size_t n = prob.grid.size();
  const bool ttr = opt.time_to_reach;
  if (ttr) res.time_to_reach.assign(n, std::numeric_limits<double>::infinity());
  // First crossing of V = 0, interpolated linearly within the step (prev holds V before it).
  std::vector<R> prev(ttr ? n : 0);
  auto record_ttr = [&](double tau, double h) {
    const std::vector<R>& phi = engine.phi();
    for (std::size_t i = 0; i < n; ++i) {
      if (phi[i] <= R(0) && !(res.time_to_reach[i] <= tau)) {
        const double a = static_cast<double>(prev[i]), b = static_cast<double>(phi[i]);
        res.time_to_reach[i] = (h > 0 && a > 0) ? tau - h + h * a / (a - b) : tau;
      }
      prev[i] = phi[i];
    }
  };
  if (ttr) record_ttr(0.0, 0.0);

  const double dt = engine.dt();
  double tau = 0.0;
  std::size_t steps = 0, next = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  auto keep = [&]() {
    while (next < res.times.size() && res.times[next] <= tau + 1e-12 * (1.0 + tau)) {
      const std::vector<R>& phi = engine.phi();
      // A NaN node compares false: it would count as neither reached nor negative, silently.
      for (std::size_t i = 0; i < phi.size(); ++i)
        if (std::isnan(static_cast<double>(phi[i])))
          throw Error(ErrorCode::kNumerical, "levelset: the value at node " + std::to_string(i) +
                                                 " is NaN at t = " + std::to_string(tau) +
                                                 " (after " + std::to_string(steps) + " steps)");
      std::copy(phi.begin(), phi.end(), res.values[next].begin());
      ++next;
    }
  };
  keep();
  for (std::size_t seg = 0; seg < res.times.size(); ++seg) {
    const double goal = res.times[seg];
    while (tau < goal - 1e-12 * (1.0 + goal)) {
      // Stretch or shorten the last step so that the output time is hit exactly.
      double h = std::min(dt, goal - tau);
      if (goal - tau - h < 1e-9 * dt) h = goal - tau;
      engine.step(static_cast<R>(h));
      tau = (goal - tau - h <= 0.0) ? goal : tau + h;
      ++steps;
      if (ttr) record_ttr(tau, h);
      if (opt.progress) opt.progress(opt.progress_context, tau, opt.final_time, steps);
    }
    keep();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;

  LevelSetSummary& s = res.summary;
  s.model = std::string(Model::kName);
  s.nodes = n;
  s.steps = steps;
  s.stages = stages_of(opt.integrator);
  s.threads = engine.threads();
  s.dt = dt;
  s.wall_seconds = wall;
  s.cpu_seconds = cpu;
  s.node_steps_per_second =
      wall > 0 ? static_cast<double>(n) * static_cast<double>(steps) / wall : 0;
  const std::vector<R>& phi = engine.phi();
  s.min_value = static_cast<double>(*std::min_element(phi.begin(), phi.end()));
  s.negative_nodes =
      static_cast<std::size_t>(std::count_if(phi.begin(), phi.end(), [](R v) { return v < R(0); }));
  for (std::size_t d = 0; d < D; ++d) s.alpha.push_back(static_cast<double>(engine.alpha()[d]));
  return res;
}

}  // namespace detail

// Solves in the precision the options ask for (double by default, float as an option).
template <class Model>
LevelSetResult solve_levelset(const Model& model, const LevelSetProblem& prob,
                              const LevelSetOptions& opt) {
  if (opt.precision == Precision::kFloat) return detail::solve<Model, float>(model, prob, opt);
  return detail::solve<Model, double>(model, prob, opt);
}

}  // namespace hjtab::hjb::levelset
