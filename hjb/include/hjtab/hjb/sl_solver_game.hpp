// detail::SlSolver's game members: disturbance samples, the min-max updates (Jacobi and
// Gauss-Seidel) and the feet of (control, disturbance) actions.
#pragma once
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "hjtab/hjb/sl_solver.hpp"

namespace hjtab::hjb::detail {

template <Model M>
inline void SlSolver<M>::sample_disturbances() {
  if constexpr (!kGame) {
    if (!o_.disturbance_samples.empty())
      throw Error(ErrorCode::kInvalidArgument, "disturbance_samples given for model " +
                                                   std::string(M::kName) +
                                                   ", which has no disturbance");
  } else {
    const auto lo = model_.disturbance_lower(), hi = model_.disturbance_upper();
    std::vector<std::size_t> counts = o_.disturbance_samples;
    if (counts.empty()) counts.assign(Dd, SolverOptions::kDefaultDisturbanceSamples);
    if (counts.size() != Dd)
      throw Error(ErrorCode::kInvalidArgument, "disturbance_samples has " +
                                                   std::to_string(counts.size()) +
                                                   " entries, expected " + std::to_string(Dd) +
                                                   " for model " + std::string(M::kName));
    for (std::size_t k = 0; k < Dd; ++k)
      if (counts[k] == 0)
        throw Error(ErrorCode::kInvalidArgument,
                    "disturbance_samples[" + std::to_string(k) + "] is 0: expected >= 1");
    for (auto& s : control_samples({lo.begin(), lo.end()}, {hi.begin(), hi.end()}, counts)) {
      std::array<double, Dd> d{};
      std::copy(s.begin(), s.end(), d.begin());
      dist_.push_back(d);
    }
    nd_ = dist_.size();
    if (p_.kind != ProblemKind::kFiniteHorizon && o_.scheme == Scheme::kPolicyIteration)
      refuse_game_policy_iteration();
  }
}

template <Model M>
inline void SlSolver<M>::refuse_game_policy_iteration() {
  throw Error(ErrorCode::kInvalidArgument,
              "policy iteration: model " + std::string(M::kName) + " is a game (" +
                  std::to_string(Dd) +
                  " disturbances); evaluating a control policy against the worst disturbance "
                  "is a max problem, not a linear solve; use scheme = value_iteration");
}

template <Model M>
inline double SlSolver<M>::update_game(std::size_t i, const double* v, int* arg) const {
  const double b = discount(i);
  const std::size_t nc = controls_.size(), nd = nd_;
  const double* cc = step_control_cost_.data();
  double best = kInf;
  auto inner = [&](std::size_t j, auto&& val) {
    const double q = cc[j] + b * max_over(nd, [&](std::size_t k) { return val(j * nd + k); });
    if (q < best || std::isnan(q)) {  // a NaN control's value sticks
      best = q;
      if (arg) *arg = static_cast<int>(j);
    }
  };
  const std::int32_t l = table_.enabled() ? table_.layer_of(i) : -1;
  if (l >= 0) {
    const detail::FootEntry<D>* e = table_.layer(l);
    auto val = [&](std::size_t a) {
      return e[a].exit ? p_.exit_cost : FootTable<D>::interpolate(v, i, e[a]);
    };
    for (std::size_t j = 0; j < nc; ++j) inner(j, val);
  } else {
    const bool exit = p_.out_of_domain == OutOfDomain::kExitCost;
    const detail::FootEntry<D>* e = l < -1 ? table_.layer(FootTable<D>::edge_layer(l)) : nullptr;
    typename FootTable<D>::Window win{};
    if (e) win = table_.window(i);
    const double* x = &coords_[i * D];
    auto val = [&](std::size_t a) {
      if (e && FootTable<D>::fits(e[a], win))
        return e[a].exit ? p_.exit_cost : FootTable<D>::interpolate(v, i, e[a]);
      double y[D], r;
      action_foot(x, a, y);
      if (!kernel_.interpolate(v, y, !exit, r)) r = p_.exit_cost;
      return r;
    };
    for (std::size_t j = 0; j < nc; ++j) inner(j, val);
  }
  return node_cost(i) + best;
}

template <Model M>
inline double SlSolver<M>::update_in_place_game(std::size_t i, const double* v) const {
  const double b = discount(i), c0 = node_cost(i), vi = v[i];
  const bool exit = p_.out_of_domain == OutOfDomain::kExitCost;
  const std::size_t nc = controls_.size(), nd = nd_;
  const double* cc = step_control_cost_.data();
  const std::int32_t l = table_.enabled() ? table_.layer_of(i) : -1;
  const detail::FootEntry<D>* e = l >= 0   ? table_.layer(l)
                                  : l < -1 ? table_.layer(FootTable<D>::edge_layer(l))
                                           : nullptr;
  typename FootTable<D>::Window win{};
  if (l < -1) win = table_.window(i);
  if (l >= 0 && b == beta0_)  // interior nodes of the common discount: no fit test, no division
    return min_over(nc, [&](std::size_t j) {
      return max_over(nd, [&](std::size_t k) {
        const detail::FootEntry<D>& f = e[j * nd + k];
        const double val = f.exit ? p_.exit_cost : FootTable<D>::interpolate(v, i, f);
        return (c0 + cc[j] + b * (val - f.self * vi)) * f.inv_den;
      });
    });
  const double* x = &coords_[i * D];
  auto solved = [&](std::size_t j, std::size_t a) {
    if (e && (l >= 0 || FootTable<D>::fits(e[a], win))) {
      const double val = e[a].exit ? p_.exit_cost : FootTable<D>::interpolate(v, i, e[a]);
      const double num = c0 + cc[j] + b * (val - e[a].self * vi);
      return b == beta0_ ? num * e[a].inv_den : num / (1.0 - b * e[a].self);
    }
    double y[D];
    action_foot(x, a, y);
    std::array<std::size_t, K> idx;
    std::array<double, K> w;
    double rest = p_.exit_cost, self = 0.0;
    if (kernel_.corners(y, !exit, idx.data(), w.data())) {
      rest = 0.0;
      for (std::size_t c = 0; c < K; ++c) {
        if (idx[c] == i)
          self += w[c];
        else
          rest += w[c] * v[idx[c]];
      }
    }
    return (c0 + cc[j] + b * rest) / (1.0 - b * self);
  };
  return min_over(nc, [&](std::size_t j) {
    return max_over(nd, [&](std::size_t k) { return solved(j, j * nd + k); });
  });
}

template <Model M>
inline void SlSolver<M>::dynamics(const double* x, const double* u, const double* d,
                                  double* dx) const {
  if constexpr (kGame)
    model_.dynamics(x, u, d, dx);
  else
    model_.dynamics(x, u, dx);
}

template <Model M>
inline const double* SlSolver<M>::disturbance(std::size_t k) const {
  if constexpr (kGame)
    return dist_[k].data();
  else
    return nullptr;
}

template <Model M>
inline void SlSolver<M>::action_foot(const double* x, std::size_t a, double* y) const {
  if constexpr (kGame)
    game_foot(x, controls_[a / nd_].data(), dist_[a % nd_].data(), y);
  else
    foot(x, controls_[a].data(), y);
}

template <Model M>
inline void SlSolver<M>::game_foot(const double* x, const double* u, const double* d,
                                   double* y) const {
  double k1[D];
  model_.dynamics(x, u, d, k1);
  if (o_.foot == FootScheme::kEuler) {
    for (std::size_t k = 0; k < D; ++k) y[k] = x[k] + h_ * k1[k];
    return;
  }
  double z[D], k2[D];
  for (std::size_t k = 0; k < D; ++k) z[k] = x[k] + h_ * k1[k];
  model_.dynamics(z, u, d, k2);
  for (std::size_t k = 0; k < D; ++k) y[k] = x[k] + 0.5 * h_ * (k1[k] + k2[k]);
}

}  // namespace hjtab::hjb::detail
