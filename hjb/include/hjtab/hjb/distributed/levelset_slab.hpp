// The level-set solver on one slab of a grid split along its first axis: the WENO/ENO stencil
// reads 3 halo slabs each side, exchanged before every Runge-Kutta stage.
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
#include "hjtab/hjb/distributed/slab.hpp"
#include "hjtab/hjb/levelset/solver.hpp"

namespace hjtab::hjb::levelset {

// The decomposed counterpart of solve_levelset (double precision): detail::Engine on the owned
// slabs plus a 3-slab halo, with the step lengths of detail::solve. Every rank gets its owned
// slabs' final values (and time to reach) and the summary (whole-grid numbers reduced); no rank
// holds the whole grid.
template <class Model>
LevelSetResult solve_levelset_slab(const Model& model, const LevelSetProblem& prob,
                                   const LevelSetOptions& opt, hjb::SlabComm& comm,
                                   hjb::SlabLayout* layout_out = nullptr) {
  opt.validate();
  prob.validate();
  if (opt.precision != Precision::kDouble)
    throw Error(ErrorCode::kInvalidArgument,
                "--decompose: the level-set solver decomposes in double precision only; "
                "leave precision at \"double\"");
  constexpr std::size_t D = Model::kDim;
  static_assert(D >= 2, "a slab decomposition needs a second axis");
  using Kernel = decltype(model.template kernel<double>(prob.grid));
  detail::Engine<Kernel, double, D> engine(model.template kernel<double>(prob.grid), prob, opt,
                                           &comm);
  if (layout_out) *layout_out = engine.layout();
  const std::size_t n = engine.owned_nodes();
  const bool ttr = opt.time_to_reach;
  std::vector<double> reach(ttr ? n : 0, std::numeric_limits<double>::infinity());
  std::vector<double> prev(reach.size());
  auto record_ttr = [&](double tau, double h) {
    const double* phi = engine.owned_phi();
    for (std::size_t i = 0; i < n; ++i) {
      if (phi[i] <= 0.0 && !(reach[i] <= tau)) {
        const double a = prev[i], b = phi[i];
        reach[i] = (h > 0 && a > 0) ? tau - h + h * a / (a - b) : tau;
      }
      prev[i] = phi[i];
    }
  };
  if (ttr) record_ttr(0.0, 0.0);
  const std::vector<double> times = detail::march_times(opt);
  const double dt = engine.dt();
  double tau = 0.0;
  std::size_t steps = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (std::size_t seg = 0; seg < times.size(); ++seg) {  // the step lengths of detail::solve
    const double goal = times[seg];
    while (tau < goal - 1e-12 * (1.0 + goal)) {
      double h = std::min(dt, goal - tau);
      if (goal - tau - h < 1e-9 * dt) h = goal - tau;
      engine.step(h);
      tau = (goal - tau - h <= 0.0) ? goal : tau + h;
      ++steps;
      if (ttr) record_ttr(tau, h);
      if (opt.progress) opt.progress(opt.progress_context, tau, opt.final_time, steps);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;

  LevelSetResult res;
  res.grid = prob.grid;
  res.times = {times.back()};
  const double* phi = engine.owned_phi();
  {  // A NaN node compares false: it would count as neither reached nor negative, silently.
    std::size_t mine = prob.grid.size();
    for (std::size_t i = 0; i < n && mine == prob.grid.size(); ++i)
      if (std::isnan(phi[i])) mine = engine.layout().begin * engine.layout().slab + i;
    const std::size_t first = hjb::lowest_node(comm, mine, prob.grid.size());
    if (first != prob.grid.size())
      throw Error(ErrorCode::kNumerical, "levelset: the value at node " + std::to_string(first) +
                                             " is NaN at t = " + std::to_string(tau) + " (after " +
                                             std::to_string(steps) + " steps)");
  }
  double lowest = std::numeric_limits<double>::infinity(), negative = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    lowest = std::min(lowest, phi[i]);
    negative += phi[i] < 0.0;
  }
  LevelSetSummary& s = res.summary;
  s.model = std::string(Model::kName);
  s.nodes = prob.grid.size();
  s.steps = steps;
  s.stages = detail::stages_of(opt.integrator);
  s.threads = engine.threads();
  s.dt = dt;
  s.wall_seconds = comm.max(wall);
  s.cpu_seconds = comm.sum(cpu);
  const double node_steps = static_cast<double>(s.nodes) * static_cast<double>(steps);
  s.node_steps_per_second = s.wall_seconds > 0 ? node_steps / s.wall_seconds : 0;
  s.min_value = -comm.max(-lowest);
  s.negative_nodes = static_cast<std::size_t>(comm.sum(negative));
  for (std::size_t d = 0; d < D; ++d) s.alpha.push_back(engine.alpha()[d]);
  engine.release_work();
  res.values.emplace_back(phi, phi + n);
  if (ttr) res.time_to_reach = std::move(reach);
  return res;
}

}  // namespace hjtab::hjb::levelset
