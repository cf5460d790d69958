// The semi-Lagrangian solver on one slab of a grid split along its first axis: value iteration
// or backward march over the owned nodes, feet interpolated from the slab plus its halo.
#pragma once
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/hjb/distributed/slab.hpp"
#include "hjtab/hjb/grid_kernel.hpp"
#include "hjtab/hjb/model.hpp"
#include "hjtab/hjb/problem.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"
#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb {

// The node terms of detail::SlSolver (SlNodeTerms: controls, step, Euler/Heun feet, costs) and
// its multilinear kernel (GridKernel, axis 0 mapped into the window), so the owned values equal
// a one-process solve up to the order of the cost sum.
// Policy iteration needs a distributed sparse solve and is refused. Returns this rank's owned
// slabs (layout begin .. end of the first axis); no rank ever holds the whole grid.
template <Model M>
std::vector<double> solve_semi_lagrangian_slab(const M& model, const Grid& grid,
                                               const Problem& problem, const SolverOptions& options,
                                               SlabComm& comm, SolveSummary& summary,
                                               SlabLayout* layout_out = nullptr,
                                               const SolveObserver& observer = {});

namespace detail {

template <Model M>
class SlabSl : SlNodeTerms<M> {
  using Base = SlNodeTerms<M>;
  using Base::axes_, Base::control_cost_, Base::controls_, Base::h_, Base::beta_, Base::steps_,
      Base::o_, Base::p_;
  using Base::foot;

 public:
  static constexpr std::size_t D = M::kStateDim;
  static constexpr std::size_t C = M::kControlDim;

  SlabSl(const M& model, const Grid& grid, const Problem& p, const SolverOptions& o, SlabComm& comm)
      : Base(model, grid, p, o), grid_(grid), comm_(comm), kernel_(grid) {
    this->sample_controls();
    this->choose_step(grid);
    l_ = partition_slabs(axes_.n[0], axes_.stride[0], comm.rank(), comm.size(), axes_.periodic[0]);
    precompute_nodes();
    set_halo(l_, measure_halo(), "semi_lagrangian");
    base_ = static_cast<long>(l_.begin) - static_cast<long>(l_.halo);
    n0_ = static_cast<long>(axes_.n[0]);
  }

  const SlabLayout& layout() const { return l_; }
  double dt() const { return h_; }
  std::size_t steps() const { return steps_; }
  std::size_t control_count() const { return controls_.size(); }
  std::size_t owned_nodes() const { return l_.owned() * l_.slab; }
  double fixed_total() const { return fixed_total_; }

  // Local window arrays (owned slabs at offset halo * slab) with the initial values.
  std::vector<double> initial_window() const {
    std::vector<double> v(l_.window() * l_.slab, 0.0);
    double* own = v.data() + l_.halo * l_.slab;
    for (std::size_t i = 0; i < owned_nodes(); ++i) {
      if (p_.kind == ProblemKind::kMinimumTime) own[i] = fixed_[i] ? 0.0 : 1.0;
      if (p_.kind == ProblemKind::kFiniteHorizon) own[i] = terminal_[i];
    }
    return v;
  }

  // Halo exchange, then one Bellman sweep of the owned nodes; returns the global sup change.
  double sweep(std::vector<double>& vin, std::vector<double>& vout) {
    comm_.exchange(vin.data(), l_);
    const long n = static_cast<long>(owned_nodes());
    const std::size_t off = l_.halo * l_.slab;
    const double* v = vin.data();
    const auto slab_map = [this](std::size_t g) { return local_slab(g); };
    double change = 0.0;
    std::size_t first_nan = kNoNode;
#pragma omp parallel for schedule(static) reduction(max : change) reduction(min : first_nan)
    for (long li = 0; li < n; ++li) {
      const std::size_t i = static_cast<std::size_t>(li);
      if (fixed_[i]) {
        vout[off + i] = vin[off + i];
        continue;
      }
      const double* x = &coords_[i * D];
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < controls_.size(); ++j) {
        double y[D];
        foot(x, controls_[j].data(), y);
        double val;
        if (unlocatable(y))  // NaN, never a cell index from a NaN (nor a slab outside the window)
          val = std::numeric_limits<double>::quiet_NaN();
        else if (!kernel_.interpolate(v, y, clamp(), val, slab_map))
          val = p_.exit_cost;
        const double q = cost(i, j) + discount(i) * val;
        if (q < best || std::isnan(q)) best = q;  // a NaN sticks (std::min would drop it)
      }
      vout[off + i] = best;
      if (std::isnan(best)) first_nan = std::min(first_nan, i);
      change = std::max(change, best == vin[off + i] ? 0.0 : std::abs(best - vin[off + i]));
    }
    // Every rank learns of a NaN anywhere (and its lowest global node), so all refuse together.
    const std::size_t none = grid_.size();
    const std::size_t nan_node =
        lowest_node(comm_, first_nan == kNoNode ? none : l_.begin * l_.slab + first_nan, none);
    if (nan_node != none) refuse_nan_sweep(grid_, sweeps_ + 1, nan_node);
    ++sweeps_;
    return comm_.max(change);
  }

 private:
  bool clamp() const { return p_.out_of_domain == OutOfDomain::kClamp; }
  double discount(std::size_t i) const {
    if (p_.kind == ProblemKind::kMinimumTime) return node_beta_[i];
    return p_.kind == ProblemKind::kDiscounted ? beta_ : 1.0;
  }
  double cost(std::size_t i, std::size_t j) const {
    if (p_.kind == ProblemKind::kMinimumTime) return 1.0 - node_beta_[i];
    return h_ * (node_cost_[i] + control_cost_[j]);
  }
  // A foot no cell holds: a NaN coordinate, or an infinite one on a periodic axis.
  bool unlocatable(const double* y) const {
    bool bad = false;
    for (std::size_t k = 0; k < D; ++k) bad |= axes_.unlocatable(k, y[k]);
    return bad;
  }

  // The global axis-0 cell of a foot (GridAxes::locate, as GridKernel), false when outside.
  bool cell0(const double* y, std::size_t& i0, std::size_t& i1) const {
    for (std::size_t k = 0; k < D; ++k) {
      std::size_t i;
      double t;
      if (!axes_.locate(k, y[k], clamp(), i, t)) return false;
      if (k == 0) i0 = i, i1 = axes_.next(0, i);
    }
    return true;
  }

  // SlabLayout::local without its modulo (hot loop): g - (begin - halo), wrapped once; the
  // measured halo guarantees the result lies in the window.
  std::size_t local_slab(std::size_t g) const {
    long k = static_cast<long>(g) - base_;
    if (l_.periodic) k += k < 0 ? n0_ : (k >= n0_ ? -n0_ : 0);
    return static_cast<std::size_t>(k);
  }

  // Halo in slabs: the farthest axis-0 cell any owned foot reads, over all ranks (the largest
  // characteristic displacement in cells plus the interpolation support, measured).
  std::size_t measure_halo() {
    std::size_t need = 0;
    const long n = static_cast<long>(owned_nodes());
    const long b = static_cast<long>(l_.begin), e = static_cast<long>(l_.end);
    const long n0 = static_cast<long>(axes_.n[0]);
#pragma omp parallel for schedule(static) reduction(max : need)
    for (long li = 0; li < n; ++li) {
      const std::size_t i = static_cast<std::size_t>(li);
      if (fixed_[i]) continue;
      for (std::size_t j = 0; j < controls_.size(); ++j) {
        double y[D];
        std::size_t c0 = 0, c1 = 0;
        foot(&coords_[i * D], controls_[j].data(), y);
        if (!cell0(y, c0, c1)) continue;
        for (long g : {static_cast<long>(c0), static_cast<long>(c1)}) {
          long below = b - g, above = g - (e - 1);
          if (l_.periodic) {  // the shorter way round
            below = ((below % n0) + n0) % n0;
            above = ((above % n0) + n0) % n0;
            const long d = std::min(below, above);
            need = std::max(need, static_cast<std::size_t>(g >= b && g < e ? 0 : d));
          } else {
            need = std::max(need, static_cast<std::size_t>(std::max({below, above, 0L})));
          }
        }
      }
    }
    return static_cast<std::size_t>(comm_.max(static_cast<double>(need)));
  }

  void precompute_nodes() {
    const std::size_t n = owned_nodes(), first = l_.begin * l_.slab;
    coords_.resize(n * D);
    fixed_.assign(n, 0);
    node_cost_.assign(n, 0.0);
    node_beta_.assign(n, 1.0);
    terminal_.assign(n, 0.0);
    std::array<double, D> x;
    double fixed = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      grid_.node_coordinates(first + i, x);
      std::copy(x.begin(), x.end(), &coords_[i * D]);
      const SlNode t = this->node_terms(x.data());
      fixed_[i] = t.fixed;
      fixed += fixed_[i];
      node_beta_[i] = t.beta;
      node_cost_[i] = t.cost;
      terminal_[i] = t.terminal;
    }
    fixed_total_ = comm_.sum(fixed);
    this->compute_control_costs();
  }

  const Grid& grid_;
  SlabComm& comm_;
  GridKernel<D> kernel_;
  SlabLayout l_;
  std::size_t sweeps_ = 0;  // sweeps done, for messages
  long base_ = 0, n0_ = 0;
  double fixed_total_ = 0.0;
  std::vector<double> coords_, node_cost_, node_beta_, terminal_;
  std::vector<unsigned char> fixed_;
};

}  // namespace detail

template <Model M>
std::vector<double> solve_semi_lagrangian_slab(const M& model, const Grid& grid,
                                               const Problem& problem, const SolverOptions& options,
                                               SlabComm& comm, SolveSummary& summary,
                                               SlabLayout* layout_out,
                                               const SolveObserver& observer) {
  if constexpr (detail::game_dim<M>() > 0)  // its sweep has no inner max over disturbances
    throw Error(ErrorCode::kInvalidArgument,
                "--decompose: model " + std::string(M::kName) +
                    " is a game (disturbances), which the slab solver does not solve; drop "
                    "--decompose");
  if (options.order != 1)
    throw Error(ErrorCode::kInvalidArgument,
                "--decompose: solver_options.order = 2 is not in the slab solver (multilinear "
                "feet only); drop --decompose or use order = 1");
  if (problem.kind != ProblemKind::kFiniteHorizon && options.scheme != Scheme::kValueIteration)
    throw Error(ErrorCode::kInvalidArgument,
                "--decompose: policy iteration needs a distributed sparse solve, which hjtab does "
                "not have; set solver_options.scheme = \"value_iteration\"");
  if (problem.kind != ProblemKind::kFiniteHorizon && options.gauss_seidel)
    throw Error(ErrorCode::kInvalidArgument,
                "--decompose: Gauss-Seidel sweeps update nodes in place in one order over the "
                "whole grid, which slabs cannot reproduce; set solver_options.sweeps = \"jacobi\"");
  const auto start = std::chrono::steady_clock::now();
  detail::SlabSl<M> s(model, grid, problem, options, comm);
  if (layout_out) *layout_out = s.layout();
  summary = SolveSummary{};
  summary.dt = s.dt();
  summary.controls = s.control_count();
  summary.nodes = grid.size();
  std::vector<double> v = s.initial_window(), next(v.size(), 0.0);
  auto record = [&](double change) {
    summary.residuals.push_back(change);
    ++summary.iterations;
    observer(summary.iterations, change);
  };
  if (problem.kind == ProblemKind::kFiniteHorizon) {
    summary.scheme = "backward_march";
    for (std::size_t k = 0; k < s.steps(); ++k) {
      record(s.sweep(v, next));
      v.swap(next);
    }
    summary.termination = "horizon";
    summary.converged = true;  // not iterative: no tolerance applies
  } else {
    // The one-process stop rule (stop_rule.hpp) on the owned nodes' scan, reduced over the ranks.
    summary.scheme = "value_iteration";
    summary.termination = "max_iterations";
    StopTracker stop(StopRule(problem.kind, sweep_contraction(problem, s.dt()), options.tolerance,
                              options.tolerance_horizon),
                     true, summary, observer);
    const SlabLayout& l = s.layout();
    while (summary.iterations < options.max_iterations) {
      const double change = s.sweep(v, next);
      v.swap(next);
      ValueScan scan = stop.rule().scan(v.data() + l.halo * l.slab, l.owned() * l.slab);
      scan.covered_max = comm.max(scan.covered_max);
      scan.magnitude = comm.max(scan.magnitude);
      scan.beyond = static_cast<std::size_t>(comm.sum(static_cast<double>(scan.beyond)));
      if (stop.record(change, scan).met) {
        summary.termination = "converged";
        break;
      }
      if (stop.stalled()) {
        summary.termination = "precision_limit";
        break;
      }
    }
  }
  summary.node_control_updates = (static_cast<double>(grid.size()) - s.fixed_total()) *
                                 static_cast<double>(s.control_count()) *
                                 static_cast<double>(summary.iterations);
  const SlabLayout& l = s.layout();
  std::vector<double>().swap(next);  // so the owned copy adds nothing to the peak memory
  const auto owned = v.begin() + static_cast<long>(l.halo * l.slab);
  std::vector<double> out(owned, owned + static_cast<long>(l.owned() * l.slab));
  summary.wall_seconds =
      comm.max(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return out;
}

}  // namespace hjtab::hjb
