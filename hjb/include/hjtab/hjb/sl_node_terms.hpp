// What the semi-Lagrangian node update reads besides the values, shared by the one-process
// solver (SlSolver) and its slab version (SlabSl): control samples, time step, feet, costs and
// the per-node terms; one code, so a fix to either solver reaches both.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/hjb/grid_axes.hpp"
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

namespace detail {

// A node's precomputed terms: target membership (minimum time), running cost (other kinds),
// discount beta(x) (minimum time), terminal cost (finite horizon) and penalty.
struct SlNode {
  bool fixed = false;
  double cost = 0.0, beta = 1.0, terminal = 0.0, penalty = 0.0;
};

template <Model M>
class SlNodeTerms {
 public:
  static constexpr std::size_t D = M::kStateDim;
  static constexpr std::size_t C = M::kControlDim;

 protected:
  SlNodeTerms(const M& model, const Grid& grid, const Problem& p, const SolverOptions& o)
      : model_(model), axes_(grid), p_(p), o_(o) {}

  // controls_ from o_.control_samples (5 per dimension when empty).
  void sample_controls() {
    const auto lo = model_.control_lower(), hi = model_.control_upper();
    std::vector<std::size_t> counts = o_.control_samples;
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
  }

  // h_ (o_.dt, else cfl x smallest spacing / speed bound; a finite horizon in whole steps_) and
  // the discount per step beta_.
  void choose_step(const Grid& grid) {
    h_ = o_.dt;
    if (!(h_ > 0)) {
      double dmin = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < D; ++k) dmin = std::min(dmin, grid.axis(k).spacing());
      h_ = o_.cfl * dmin / std::max(model_.speed_bound(), 1e-12);
    }
    if (p_.kind == ProblemKind::kFiniteHorizon) {
      steps_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(p_.horizon / h_ - 1e-9)));
      h_ = p_.horizon / static_cast<double>(steps_);
    }
    beta_ = std::exp(-p_.discount_rate * h_);
  }

  // The terms of the node at x.
  SlNode node_terms(const double* x) const {
    SlNode t;
    t.penalty = state_penalty(p_, x, D);
    if (p_.kind == ProblemKind::kMinimumTime) {
      t.fixed = target_distance(x) <= 0.0;
      t.beta = std::exp(-h_ * (1.0 + t.penalty));
    } else {
      t.cost = quadratic_state(x, p_.q) + t.penalty;
    }
    if (p_.kind == ProblemKind::kFiniteHorizon) {
      t.terminal = quadratic_state(x, p_.q_terminal);
      if (p_.terminal_distance_weight != 0.0)
        t.terminal += p_.terminal_distance_weight * std::max(target_distance(x), 0.0);
    }
    return t;
  }

  // control_cost_: (u - u_ref)' diag(r) (u - u_ref) per control sample.
  void compute_control_costs() {
    for (const auto& u : controls_) {
      double s = 0.0;
      for (std::size_t k = 0; k < C && k < p_.r.size(); ++k) {
        const double d = u[k] - (k < p_.u_ref.size() ? p_.u_ref[k] : 0.0);
        s += p_.r[k] * d * d;
      }
      control_cost_.push_back(s);
    }
  }

  // The foot of x under control u: Euler or Heun over one step h_.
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

  // A difference along axis k, wrapped to half a period on a periodic axis.
  double wrapped(std::size_t k, double d) const {
    if (!axes_.periodic[k]) return d;
    const double per = static_cast<double>(axes_.n[k]) / axes_.inv_h[k];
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

  M model_;
  GridAxes<D> axes_;
  Problem p_;
  SolverOptions o_;
  std::vector<std::array<double, C>> controls_;
  std::vector<double> control_cost_;
  double h_ = 0.0, beta_ = 1.0;
  std::size_t steps_ = 0;
};

}  // namespace detail
}  // namespace hjtab::hjb
