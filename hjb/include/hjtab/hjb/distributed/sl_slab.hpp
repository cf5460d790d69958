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
#include "hjtab/hjb/grid_axes.hpp"
#include "hjtab/hjb/model.hpp"
#include "hjtab/hjb/problem.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"
#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb {

// Same node update as detail::SlSolver (Euler/Heun foot, multilinear interpolation with the
// arithmetic of GridKernel, the same costs), so the owned values equal a one-process solve.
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
class SlabSl {
 public:
  static constexpr std::size_t D = M::kStateDim;
  static constexpr std::size_t C = M::kControlDim;
  static constexpr std::size_t K = std::size_t{1} << D;

  SlabSl(const M& model, const Grid& grid, const Problem& p, const SolverOptions& o, SlabComm& comm)
      : model_(model), grid_(grid), p_(p), o_(o), comm_(comm), g_(grid) {
    const auto lo = model.control_lower(), hi = model.control_upper();
    std::vector<std::size_t> counts = o.control_samples;
    if (counts.empty()) counts.assign(C, 5);
    if (counts.size() != C)
      throw Error(ErrorCode::kInvalidArgument, "control_samples has " +
                                                   std::to_string(counts.size()) +
                                                   " entries, expected " + std::to_string(C));
    for (auto& s : control_samples({lo.begin(), lo.end()}, {hi.begin(), hi.end()}, counts)) {
      std::array<double, C> u{};
      std::copy(s.begin(), s.end(), u.begin());
      controls_.push_back(u);
    }
    h_ = o.dt;
    if (!(h_ > 0)) {
      double dmin = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < D; ++k) dmin = std::min(dmin, grid.axis(k).spacing());
      h_ = o.cfl * dmin / std::max(model.speed_bound(), 1e-12);
    }
    if (p.kind == ProblemKind::kFiniteHorizon) {
      steps_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(p.horizon / h_ - 1e-9)));
      h_ = p.horizon / static_cast<double>(steps_);
    }
    beta_ = std::exp(-p.discount_rate * h_);
    l_ = partition_slabs(g_.n[0], g_.stride[0], comm.rank(), comm.size(), g_.periodic[0]);
    precompute_nodes();
    set_halo(l_, measure_halo(), "semi_lagrangian");
    base_ = static_cast<long>(l_.begin) - static_cast<long>(l_.halo);
    n0_ = static_cast<long>(g_.n[0]);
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
        if (unlocatable(y))  // as GridKernel: NaN, never a cell index from a NaN
          val = std::numeric_limits<double>::quiet_NaN();
        else if (!interpolate(v, y, val))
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
  void foot(const double* x, const double* u, double* y) const {
    double k1[D];
    model_.dynamics(x, u, k1);
    if (o_.foot == FootScheme::kEuler) {
      for (std::size_t k = 0; k < D; ++k) y[k] = x[k] + h_ * k1[k];
      return;
    }
    double z[D], k2[D];
    for (std::size_t k = 0; k < D; ++k) z[k] = x[k] + h_ * k1[k];
    model_.dynamics(z, u, k2);
    for (std::size_t k = 0; k < D; ++k) y[k] = x[k] + 0.5 * h_ * (k1[k] + k2[k]);
  }

  // A foot no cell holds: a NaN coordinate, or an infinite one on a periodic axis.
  bool unlocatable(const double* y) const {
    bool bad = false;
    for (std::size_t k = 0; k < D; ++k) bad |= g_.unlocatable(k, y[k]);
    return bad;
  }

  // GridKernel::corners per axis (global cell indices), false when outside and not clamped.
  bool cells(const double* y, std::size_t* i0, std::size_t* i1, double* t) const {
    for (std::size_t k = 0; k < D; ++k) {
      if (!g_.locate(k, y[k], clamp(), i0[k], t[k])) return false;
      i1[k] = g_.next(k, i0[k]);
    }
    return true;
  }

  // Interpolation from the local window: axis-0 cells are mapped to local slabs.
  bool interpolate(const double* values, const double* y, double& value) const {
    std::size_t i0[D], i1[D];
    double t[D];
    if (!cells(y, i0, i1, t)) return false;
    i0[0] = local_slab(i0[0]);
    i1[0] = local_slab(i1[0]);
    double s = 0.0;
    for (std::size_t c = 0; c < K; ++c) {
      std::size_t flat = 0;
      double weight = 1.0;
      for (std::size_t k = 0; k < D; ++k) {
        const bool up = (c >> (D - 1 - k)) & 1u;
        flat += (up ? i1[k] : i0[k]) * g_.stride[k];
        weight *= up ? t[k] : 1.0 - t[k];
      }
      s += weight * values[flat];
    }
    value = s;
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
    const long n0 = static_cast<long>(g_.n[0]);
#pragma omp parallel for schedule(static) reduction(max : need)
    for (long li = 0; li < n; ++li) {
      const std::size_t i = static_cast<std::size_t>(li);
      if (fixed_[i]) continue;
      for (std::size_t j = 0; j < controls_.size(); ++j) {
        double y[D], t[D];
        std::size_t c0[D], c1[D];
        foot(&coords_[i * D], controls_[j].data(), y);
        if (!cells(y, c0, c1, t)) continue;
        for (long g : {static_cast<long>(c0[0]), static_cast<long>(c1[0])}) {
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

  double wrapped(std::size_t k, double d) const {
    if (!g_.periodic[k]) return d;
    const double per = static_cast<double>(g_.n[k]) / g_.inv_h[k];
    return d - per * std::round(d / per);
  }
  double quadratic_state(const double* x, const std::vector<double>& weights) const {
    double s = 0.0;
    for (std::size_t k = 0; k < D && k < weights.size(); ++k) {
      const double ref = k < p_.x_ref.size() ? p_.x_ref[k] : 0.0;
      const double d = wrapped(k, x[k] - ref);
      s += weights[k] * d * d;
    }
    return s;
  }
  double target_distance(const double* x) const {
    double s = 0.0;
    for (std::size_t k = 0; k < p_.target_center.size() && k < D; ++k) {
      const double d = wrapped(k, x[k] - p_.target_center[k]);
      s += d * d;
    }
    return std::sqrt(s) - p_.target_radius;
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
      const double pen = state_penalty(p_, x.data(), D);
      if (p_.kind == ProblemKind::kMinimumTime) {
        fixed_[i] = target_distance(x.data()) <= 0.0;
        fixed += fixed_[i];
        node_beta_[i] = std::exp(-h_ * (1.0 + pen));
      } else {
        node_cost_[i] = quadratic_state(x.data(), p_.q) + pen;
      }
      if (p_.kind == ProblemKind::kFiniteHorizon) {
        terminal_[i] = quadratic_state(x.data(), p_.q_terminal);
        if (p_.terminal_distance_weight != 0.0)
          terminal_[i] += p_.terminal_distance_weight * std::max(target_distance(x.data()), 0.0);
      }
    }
    fixed_total_ = comm_.sum(fixed);
    for (const auto& u : controls_) {
      double s = 0.0;
      for (std::size_t k = 0; k < C && k < p_.r.size(); ++k) {
        const double d = u[k] - (k < p_.u_ref.size() ? p_.u_ref[k] : 0.0);
        s += p_.r[k] * d * d;
      }
      control_cost_.push_back(s);
    }
  }

  M model_;
  const Grid& grid_;
  Problem p_;
  SolverOptions o_;
  SlabComm& comm_;
  GridAxes<D> g_;
  SlabLayout l_;
  std::size_t sweeps_ = 0;  // sweeps done, for messages
  std::vector<std::array<double, C>> controls_;
  long base_ = 0, n0_ = 0;
  double h_ = 0.0, beta_ = 1.0, fixed_total_ = 0.0;
  std::size_t steps_ = 0;
  std::vector<double> coords_, node_cost_, node_beta_, control_cost_, terminal_;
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
