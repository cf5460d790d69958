// detail::SlSolver's order-2 members: the option checks, the limited cubic update with exact
// target entry, and the displacement and target-extension tables it precomputes.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hjtab/hjb/sl_solver.hpp"

namespace hjtab::hjb::detail {

template <Model M>
inline void SlSolver<M>::check_order() {
  if (o_.order != 1 && o_.order != 2)
    throw Error(ErrorCode::kInvalidArgument,
                "solver order " + std::to_string(o_.order) + ": expected 1 or 2");
  order2_ = o_.order == 2;
  if (!order2_) return;
  o_.foot = FootScheme::kHeun;
  if (D > 4)
    throw Error(ErrorCode::kInvalidArgument,
                "order 2 interpolates on 4^D-node stencils, for models of up to 4 states; " +
                    std::string(M::kName) + " has " + std::to_string(D));
  if (p_.kind != ProblemKind::kFiniteHorizon && o_.scheme == Scheme::kPolicyIteration)
    throw Error(ErrorCode::kInvalidArgument,
                "order 2: its limited cubic interpolation is not linear in the values, so "
                "policy iteration cannot solve it; use scheme = value_iteration");
}

template <Model M>
double SlSolver<M>::update2(std::size_t i, const double* v, int* arg) const {
  const bool exit = p_.out_of_domain == OutOfDomain::kExitCost;
  const bool min_time = p_.kind == ProblemKind::kMinimumTime;
  const double* x = &coords_[i * D];
  const std::size_t nc = controls_.size(), m = p_.target_center.size();
  double best = kInf;
  const double* disp = disp_.empty() ? nullptr : &disp_[disp_layer(i) * na_ * D];
  // The value of control j's action a (a = j, or j nd + k in a game).
  auto action_value = [&](std::size_t j, std::size_t a) __attribute__((always_inline)) {
    double y[D];
    if (disp)
      for (std::size_t k = 0; k < D; ++k) y[k] = x[k] + disp[a * D + k];
    else
      action_foot(x, a, y);
    double q, val;
    if (min_time && target_distance(y) <= 0.0) {
      double pc[D], qc[D];
      for (std::size_t k = 0; k < m && k < D; ++k) {
        pc[k] = wrapped(k, x[k] - p_.target_center[k]);
        qc[k] = wrapped(k, y[k] - x[k]);
      }
      const double tau = h_ * ball_entry_fraction(pc, qc, std::min(m, D), p_.target_radius);
      q = 1.0 - std::exp(-tau * (1.0 + node_pen_[i]));
    } else if (min_time) {
      const double b = has_penalty_
                           ? std::exp(-h_ * (1.0 + 0.5 * (node_pen_[i] + state_penalty(p_, y, D))))
                           : node_beta_[i];
      if (!cubic_.interpolate(v, y, !exit, val)) val = p_.exit_cost;
      q = 1.0 - b + b * val;
    } else {
      const double b = discount(i), cj = control_cost_[j];
      const bool in = cubic_.interpolate(v, y, !exit, val);
      const double ly = in ? quadratic_state(y, p_.q) + state_penalty(p_, y, D) : node_cost_[i];
      if (!in) val = p_.exit_cost;
      q = 0.5 * h_ * (node_cost_[i] + cj) + b * (0.5 * h_ * (ly + cj) + val);
    }
    return q;
  };
  for (std::size_t j = 0; j < nc; ++j) {
    double q;
    if constexpr (kGame)
      q = max_over(nd_, [&](std::size_t k) { return action_value(j, j * nd_ + k); });
    else
      q = action_value(j, j);
    if (q < best || std::isnan(q)) {  // a NaN control's value sticks
      best = q;
      if (arg) *arg = static_cast<int>(j);
    }
  }
  return best;
}

template <Model M>
inline void SlSolver<M>::precompute_displacements() {
  const auto free = translation_axes(model_);
  std::size_t layers = 1, nfree = 0;
  for (std::size_t k = 0; k < D; ++k) free[k] ? ++nfree : layers *= grid_.axis(k).n;
  const double bytes = 8.0 * D * static_cast<double>(layers * na_);
  if (nfree == 0 || bytes > 64e6) return;
  disp_.assign(layers * na_ * D, 0.0);
  std::vector<unsigned char> done(layers, 0);
  double y[D];
  for (std::size_t i = 0; i < n_; ++i) {
    const std::size_t l = disp_layer(i);
    if (done[l]) continue;
    done[l] = 1;
    const double* x = &coords_[i * D];
    for (std::size_t a = 0; a < na_; ++a) {
      action_foot(x, a, y);
      for (std::size_t k = 0; k < D; ++k) disp_[(l * na_ + a) * D + k] = y[k] - x[k];
    }
  }
}

template <Model M>
inline std::size_t SlSolver<M>::disp_layer(std::size_t i) const {
  const auto free = translation_axes(model_);
  std::size_t l = 0;
  for (std::size_t k = 0; k < D; ++k)
    if (!free[k]) l = l * grid_.axis(k).n + (i / grid_.stride(k)) % grid_.axis(k).n;
  return l;
}

template <Model M>
inline void SlSolver<M>::precompute_ghosts() {
  ghost_.assign(n_, 0.0);
  const std::size_t m = std::min(p_.target_center.size(), D);
  for (std::size_t i = 0; i < n_; ++i) {
    if (!fixed_[i]) continue;
    const double* z = &coords_[i * D];
    double pc[D], qc[D], dz[D], t = kInf;
    for (std::size_t k = 0; k < m; ++k) pc[k] = wrapped(k, z[k] - p_.target_center[k]);
    for (const auto& u : controls_) {
      double s = -kInf;
      for (std::size_t d = 0; d < nd_; ++d) {
        dynamics(z, u.data(), disturbance(d), dz);
        for (std::size_t k = 0; k < m; ++k) qc[k] = -h_ * dz[k];
        s = std::max(s, ball_exit_steps(pc, qc, m, p_.target_radius));
      }
      if (std::isfinite(s)) t = std::min(t, s * h_);
    }
    if (std::isfinite(t)) ghost_[i] = 1.0 - std::exp(t);
  }
}

}  // namespace hjtab::hjb::detail
