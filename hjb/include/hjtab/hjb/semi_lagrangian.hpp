// Semi-Lagrangian (Falcone-Ferretti) solver templated over the model: value iteration (Jacobi,
// OpenMP over nodes) and Howard policy iteration, Euler or Heun feet, multilinear interpolation.
#pragma once
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "hjtab/hjb/grid_kernel.hpp"
#include "hjtab/hjb/linear_solve.hpp"
#include "hjtab/hjb/model.hpp"
#include "hjtab/hjb/problem.hpp"
#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb {

// Samples of the control box: n_k points per dimension including both ends (n_k = 1: the
// midpoint); a dimension spanning a full turn (2 pi) omits its upper end, equal to the lower.
std::vector<std::vector<double>> control_samples(const std::vector<double>& lo,
                                                 const std::vector<double>& hi,
                                                 const std::vector<std::size_t>& n);

// Penalty of state x (obstacles, constraints) as documented on Problem.
double state_penalty(const Problem& p, const double* x, std::size_t dim);

// Minimum-time values: T = -log(1 - v) from the Kruzkov transform, `cap` where v reaches 1.
double kruzkov_to_time(double v, double cap);

// The value function of `problem` for `model` on `grid`. For minimum time the returned values
// are Kruzkov v = 1 - exp(-T) (convert with kruzkov_to_time); otherwise the cost itself.
template <Model M>
std::vector<double> solve_semi_lagrangian(const M& model, const Grid& grid, const Problem& problem,
                                          const SolverOptions& options, SolveSummary& summary,
                                          const SolveObserver& observer = {});

namespace detail {

template <Model M>
class SlSolver {
 public:
  static constexpr std::size_t D = M::kStateDim;
  static constexpr std::size_t C = M::kControlDim;
  static constexpr std::size_t K = GridKernel<D>::kCorners;

  SlSolver(const M& model, const Grid& grid, const Problem& p, const SolverOptions& o)
      : model_(model), grid_(grid), kernel_(grid), p_(p), o_(o), n_(grid.size()) {
    const auto lo = model.control_lower(), hi = model.control_upper();
    std::vector<std::size_t> counts = o.control_samples;
    if (counts.empty()) counts.assign(C, 5);
    if (counts.size() != C)
      throw Error(ErrorCode::kInvalidArgument,
                  "control_samples has " + std::to_string(counts.size()) + " entries, expected " +
                      std::to_string(C));
    auto samples = control_samples({lo.begin(), lo.end()}, {hi.begin(), hi.end()}, counts);
    for (auto& s : samples) {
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
    precompute_nodes();
  }

  std::size_t size() const { return n_; }
  double dt() const { return h_; }
  std::size_t steps() const { return steps_; }
  std::size_t control_count() const { return controls_.size(); }

  std::vector<double> initial_values() const {
    std::vector<double> v(n_, 0.0);
    if (p_.kind == ProblemKind::kMinimumTime)
      for (std::size_t i = 0; i < n_; ++i) v[i] = fixed_[i] ? 0.0 : 1.0;
    if (p_.kind == ProblemKind::kFiniteHorizon) v = terminal_;
    return v;
  }

  // One Bellman sweep vin -> vout; records the argmin when policy != nullptr. Returns the
  // sup-norm change. The result is independent of the thread count (no reduction on values).
  double sweep(const std::vector<double>& vin, std::vector<double>& vout, std::vector<int>* policy) {
    const long n = static_cast<long>(n_);
    double change = 0.0;
    const double* v = vin.data();
#pragma omp parallel for schedule(static) reduction(max : change)
    for (long li = 0; li < n; ++li) {
      const std::size_t i = static_cast<std::size_t>(li);
      if (fixed_[i]) {
        vout[i] = vin[i];
        if (policy) (*policy)[i] = -1;
        continue;
      }
      const double* x = &coords_[i * D];
      double best = std::numeric_limits<double>::infinity();
      int arg = 0;
      for (std::size_t j = 0; j < controls_.size(); ++j) {
        double y[D];
        foot(x, controls_[j].data(), y);
        double val;
        if (!kernel_.interpolate(v, y, clamp(), val)) val = p_.exit_cost;
        const double q = cost(i, j) + discount(i) * val;
        if (q < best) {
          best = q;
          arg = static_cast<int>(j);
        }
      }
      vout[i] = best;
      if (policy) (*policy)[i] = arg;
      change = std::max(change, std::abs(best - vin[i]));
    }
    updates_ += static_cast<double>(n_ - fixed_count_) * static_cast<double>(controls_.size());
    return change;
  }

  // Solves (I - beta P_pi) V = c_pi for `policy`; x is the guess and the result.
  std::string evaluate_policy(const std::vector<int>& policy, std::vector<double>& x) {
    const std::size_t w = K + 1;
    std::vector<int> rows(n_ * w), cols(n_ * w);
    std::vector<double> vals(n_ * w, 0.0), rhs(n_);
    const long n = static_cast<long>(n_);
#pragma omp parallel for schedule(static)
    for (long li = 0; li < n; ++li) {
      const std::size_t i = static_cast<std::size_t>(li);
      int* r = &rows[i * w];
      int* c = &cols[i * w];
      double* a = &vals[i * w];
      for (std::size_t e = 0; e < w; ++e) r[e] = c[e] = static_cast<int>(i);
      a[0] = 1.0;
      if (fixed_[i]) {
        rhs[i] = x[i];
        continue;
      }
      const std::size_t j = static_cast<std::size_t>(policy[i]);
      double y[D];
      foot(&coords_[i * D], controls_[j].data(), y);
      std::array<std::size_t, K> idx;
      std::array<double, K> wt;
      const double b = discount(i);
      rhs[i] = cost(i, j);
      if (!kernel_.corners(y, clamp(), idx.data(), wt.data())) {
        rhs[i] += b * p_.exit_cost;
        continue;
      }
      for (std::size_t e = 0; e < K; ++e) {
        c[e + 1] = static_cast<int>(idx[e]);
        a[e + 1] = -b * wt[e];
      }
    }
    return solve_policy_system(n_, rows, cols, vals, rhs, x, o_);
  }

  double updates() const { return updates_; }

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

  double wrapped(std::size_t k, double d) const {
    if (!kernel_.periodic(k)) return d;
    const double per = kernel_.period(k);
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
    coords_.resize(n_ * D);
    fixed_.assign(n_, 0);
    node_cost_.assign(n_, 0.0);
    node_beta_.assign(n_, 1.0);
    terminal_.assign(n_, 0.0);
    std::array<double, D> x;
    for (std::size_t i = 0; i < n_; ++i) {
      grid_.node_coordinates(i, x);
      std::copy(x.begin(), x.end(), &coords_[i * D]);
      const double pen = state_penalty(p_, x.data(), D);
      if (p_.kind == ProblemKind::kMinimumTime) {
        fixed_[i] = target_distance(x.data()) <= 0.0;
        fixed_count_ += fixed_[i];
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
  GridKernel<D> kernel_;
  Problem p_;
  SolverOptions o_;
  std::size_t n_;
  std::vector<std::array<double, C>> controls_;
  double h_ = 0.0, beta_ = 1.0;
  std::size_t steps_ = 0;
  std::vector<double> coords_, node_cost_, node_beta_, control_cost_, terminal_;
  std::vector<unsigned char> fixed_;
  std::size_t fixed_count_ = 0;
  double updates_ = 0.0;
};

}  // namespace detail

template <Model M>
std::vector<double> solve_semi_lagrangian(const M& model, const Grid& grid, const Problem& problem,
                                          const SolverOptions& options, SolveSummary& summary,
                                          const SolveObserver& observer) {
  const auto start = std::chrono::steady_clock::now();
  detail::SlSolver<M> s(model, grid, problem, options);
  summary = SolveSummary{};
  summary.dt = s.dt();
  summary.controls = s.control_count();
  summary.nodes = s.size();
  std::vector<double> v = s.initial_values(), next(v.size());
  auto record = [&](double change) {
    summary.residuals.push_back(change);
    ++summary.iterations;
    observer(summary.iterations, change);
  };
  if (problem.kind == ProblemKind::kFiniteHorizon) {
    summary.scheme = "backward_march";
    for (std::size_t k = 0; k < s.steps(); ++k) {
      record(s.sweep(v, next, nullptr));
      v.swap(next);
    }
    summary.termination = "horizon";
  } else if (options.scheme == Scheme::kValueIteration) {
    summary.scheme = "value_iteration";
    summary.termination = "max_iterations";
    while (summary.iterations < options.max_iterations) {
      const double change = s.sweep(v, next, nullptr);
      v.swap(next);
      record(change);
      if (change < options.tolerance) {
        summary.termination = "converged";
        break;
      }
    }
  } else {
    summary.scheme = "policy_iteration";
    summary.termination = "max_iterations";
    for (std::size_t k = 0; k < options.warm_sweeps && k < options.max_iterations; ++k) {
      record(s.sweep(v, next, nullptr));
      v.swap(next);
    }
    std::vector<int> policy(v.size(), 0), previous;
    while (summary.iterations < options.max_iterations) {
      const double change = s.sweep(v, next, &policy);
      v.swap(next);
      record(change);
      if (change < options.tolerance) {
        summary.termination = "converged";
        break;
      }
      if (policy == previous) {
        summary.termination = "policy_stable";
        break;
      }
      summary.linear_solvers.push_back(s.evaluate_policy(policy, v));
      ++summary.linear_solves;
      previous.swap(policy);
      policy.assign(v.size(), 0);
    }
  }
  summary.node_control_updates = s.updates();
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return v;
}

}  // namespace hjtab::hjb
