// The semi-Lagrangian node updates and sweeps (detail::SlSolver): foot table, per-node feet and
// kernels, Jacobi and Gauss-Seidel sweeps, policy evaluation. The game (disturbance) updates are
// in sl_solver_game.hpp, the order-2 (limited cubic) ones in sl_solver_order2.hpp.
#pragma once
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hjtab/hjb/cubic_kernel.hpp"
#include "hjtab/hjb/foot_table.hpp"
#include "hjtab/hjb/grid_kernel.hpp"
#include "hjtab/hjb/linear_solve.hpp"
#include "hjtab/hjb/model.hpp"
#include "hjtab/hjb/problem.hpp"
#include "hjtab/hjb/sl_node_terms.hpp"
#include "hjtab/hjb/target_crossing.hpp"
#include "hjtab/nan_aware.hpp"
#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb {
namespace detail {

// A model's disturbance dimension (model.hpp): kDisturbanceDim, 0 when absent (no game).
template <class M>
constexpr std::size_t game_dim() {
  if constexpr (requires { M::kDisturbanceDim; })
    return M::kDisturbanceDim;
  else
    return 0;
}

// No node is NaN: the value a "first NaN node" min-reduction starts from.
inline constexpr std::size_t kNoNode = std::numeric_limits<std::size_t>::max();

// The refusal of a sweep that produced NaN at `node` (a NaN would read as "no change", so the
// sweep would look converged): names the sweep, the node and its coordinates.
[[noreturn]] inline void refuse_nan_sweep(const Grid& grid, std::size_t sweep, std::size_t node) {
  std::vector<double> x(grid.ndim());
  grid.node_coordinates(node, x);
  std::string at = "[";
  for (std::size_t k = 0; k < x.size(); ++k) at += (k ? ", " : "") + std::to_string(x[k]);
  throw Error(ErrorCode::kNumerical,
              "semi-Lagrangian sweep " + std::to_string(sweep) + ": the value at node " +
                  std::to_string(node) + " (x = " + at +
                  "]) is NaN; the model's dynamics, costs or penalties give NaN there");
}

template <Model M>
class SlSolver : SlNodeTerms<M> {
  using Base = SlNodeTerms<M>;
  using Base::control_cost_, Base::controls_, Base::h_, Base::beta_, Base::steps_, Base::model_,
      Base::o_, Base::p_;
  using Base::foot, Base::quadratic_state, Base::target_distance, Base::wrapped;

 public:
  static constexpr std::size_t D = M::kStateDim;
  static constexpr std::size_t C = M::kControlDim;
  static constexpr std::size_t K = GridKernel<D>::kCorners;
  // A game: the update is min over controls of max over disturbance samples (the upper value).
  static constexpr std::size_t Dd = game_dim<M>();
  static constexpr bool kGame = Dd > 0;

  SlSolver(const M& model, const Grid& grid, const Problem& p, const SolverOptions& o)
      : Base(model, grid, p, o), grid_(grid), kernel_(grid), cubic_(grid), n_(grid.size()) {
    check_order();
    this->sample_controls();
    sample_disturbances();
    na_ = controls_.size() * nd_;
    this->choose_step(grid);
    precompute_nodes();
  }

  std::size_t size() const { return n_; }
  double dt() const { return h_; }
  std::size_t steps() const { return steps_; }
  std::size_t control_count() const { return controls_.size(); }
  std::size_t disturbance_count() const { return kGame ? nd_ : 0; }

  std::vector<double> initial_values() const {
    std::vector<double> v(n_, 0.0);
    if (p_.kind == ProblemKind::kMinimumTime)
      for (std::size_t i = 0; i < n_; ++i) v[i] = fixed_[i] ? (order2_ ? ghost_[i] : 0.0) : 1.0;
    if (p_.kind == ProblemKind::kFiniteHorizon) v = terminal_;
    return v;
  }

  // One Jacobi Bellman sweep vin -> vout; records the argmin when policy != nullptr. Returns the
  // sup-norm change. The result is independent of the thread count (no reduction on values).
  // Throws hjtab::Error naming the first node whose new value is NaN (sweep number `count`).
  double sweep(const std::vector<double>& vin, std::vector<double>& vout, std::vector<int>* policy,
               std::size_t count = 0) {
    const long n = static_cast<long>(n_);
    double change = 0.0;
    std::size_t first_nan = kNoNode;
    const double* v = vin.data();
#pragma omp parallel for schedule(static) reduction(max : change) reduction(min : first_nan)
    for (long li = 0; li < n; ++li) {
      const std::size_t i = static_cast<std::size_t>(li);
      if (fixed_[i]) {
        vout[i] = vin[i];
        if (policy) (*policy)[i] = -1;
        continue;
      }
      int arg = 0;
      const double best = update(i, v, policy ? &arg : nullptr);
      vout[i] = best;
      if (policy) (*policy)[i] = arg;
      if (std::isnan(best)) first_nan = std::min(first_nan, i);
      change = std::max(change, step_change(best, vin[i]));
    }
    updates_ += static_cast<double>(n_ - fixed_count_) * static_cast<double>(na_);
    if (first_nan != kNoNode) refuse_nan_sweep(grid_, count, first_nan);
    return change;
  }

  // Whether gauss_seidel_sweep can run: it needs the foot table's reach along axis 0 (order 2:
  // the speed bound's reach plus the cubic stencil's, see reach0()).
  bool gauss_seidel_ready() const {
    return order2_ || (table_.enabled() && translation_axes(model_)[0]);
  }

  // Order 2 keeps the target's extension (ghost_) in its nodes while iterating; the table stores
  // 0 there, as order 1 does.
  void restore_target(std::vector<double>& v) const {
    if (order2_ && p_.kind == ProblemKind::kMinimumTime)
      for (std::size_t i = 0; i < n_; ++i)
        if (fixed_[i]) v[i] = 0.0;
  }

  // One in-place Gauss-Seidel sweep of v (needs gauss_seidel_ready()); bits 0, 1, 2 of `k` reverse
  // axis 0, axis 1 and the axes after it, so consecutive sweeps cycle through 8 orderings. Slabs
  // of axis 0 form blocks at least a foot's reach wide; even blocks update in parallel, then odd
  // ones, each in a fixed order, so a block never reads a block being written and the result does
  // not depend on the thread count.
  double gauss_seidel_sweep(std::vector<double>& values, std::size_t k) {
    const std::size_t n0 = grid_.axis(0).n, slab = grid_.stride(0);
    const std::size_t n1 = D > 1 ? grid_.axis(1).n : 1, row = D > 1 ? grid_.stride(1) : 1;
    const std::size_t reach = reach0();
    std::size_t blocks = std::min<std::size_t>(kGaussSeidelBlocks, n0 / reach) & ~std::size_t{1};
    if (blocks < 2) blocks = 1;
    const bool down0 = k & 1u, down1 = (k >> 1) & 1u, down2 = (k >> 2) & 1u;
    double* v = values.data();
    double change = 0.0;
    std::size_t first_nan = kNoNode;
    for (std::size_t color = 0; color < std::min<std::size_t>(blocks, 2); ++color) {
      const long count = static_cast<long>((blocks - color + 1) / 2);
#pragma omp parallel for schedule(static, 1) reduction(max : change) reduction(min : first_nan)
      for (long lb = 0; lb < count; ++lb) {
        const std::size_t b = color + 2 * static_cast<std::size_t>(lb);
        const std::size_t a0 = n0 * b / blocks, a1 = n0 * (b + 1) / blocks;
        for (std::size_t s0 = 0; s0 < a1 - a0; ++s0) {
          const std::size_t i0 = (down0 ? a1 - 1 - s0 : a0 + s0) * slab;
          for (std::size_t s1 = 0; s1 < n1; ++s1) {
            const std::size_t i1 = i0 + (down1 ? n1 - 1 - s1 : s1) * row;
            for (std::size_t r = 0; r < row; ++r) {
              const std::size_t i = i1 + (down2 ? row - 1 - r : r);
              if (fixed_[i]) continue;
              const double best = order2_ ? update2(i, v, nullptr) : update_in_place(i, v);
              if (std::isnan(best)) first_nan = std::min(first_nan, i);
              change = std::max(change, step_change(best, v[i]));
              v[i] = best;
            }
          }
        }
      }
    }
    updates_ += static_cast<double>(n_ - fixed_count_) * static_cast<double>(na_);
    if (first_nan != kNoNode) refuse_nan_sweep(grid_, k + 1, first_nan);
    return change;
  }

  // Solves (I - beta P_pi) V = c_pi for `policy`; x is the guess and the result.
  std::string evaluate_policy(const std::vector<int>& policy, std::vector<double>& x) {
    if constexpr (kGame) refuse_game_policy_iteration();  // the constructor refuses it first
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
      rhs[i] = node_cost(i) + control_cost(j);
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
  // Gauss-Seidel blocks along axis 0: fixed, so the result never depends on the thread count;
  // 4 of each colour keep 2 to 4 threads busy (measured: 2, 4 or 8 blocks take the same sweeps).
  static constexpr std::size_t kGaussSeidelBlocks = 8;
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  bool clamp() const { return p_.out_of_domain == OutOfDomain::kClamp; }
  // Cells along axis 0 a node's update reads at most: the foot table's reach, or for order 2 the
  // foot's largest move along axis 0 (from disp_, else h K) in cells plus the cubic stencil's 2.
  std::size_t reach0() const {
    if (order2_) {
      double move = h_ * model_.speed_bound();
      if (!disp_.empty()) {
        move = 0.0;
        for (std::size_t e = 0; e < disp_.size(); e += D) move = std::max(move, std::abs(disp_[e]));
      }
      return static_cast<std::size_t>(std::ceil(move / grid_.axis(0).spacing() - 1e-9)) + 2;
    }
    return static_cast<std::size_t>(
        std::max<std::int64_t>({table_.reach_hi(0), -table_.reach_lo(0), 1}));
  }
  // |new - old|, 0 when both are the same infinity (inf - inf is NaN, but nothing changed).
  static double step_change(double now, double before) {
    return now == before ? 0.0 : std::abs(now - before);
  }
  double discount(std::size_t i) const {
    if (p_.kind == ProblemKind::kMinimumTime) return node_beta_[i];
    return p_.kind == ProblemKind::kDiscounted ? beta_ : 1.0;
  }
  // Stage cost h l(x_i, u_j) = node_cost(i) + control_cost(j) (1 - beta(x) for minimum time).
  double node_cost(std::size_t i) const {
    if (p_.kind == ProblemKind::kMinimumTime) return 1.0 - node_beta_[i];
    return h_ * node_cost_[i];
  }
  double control_cost(std::size_t j) const {
    return p_.kind == ProblemKind::kMinimumTime ? 0.0 : h_ * control_cost_[j];
  }

  // min_j [c(i, j) + beta(i) I[v](y_ij)] and its argmin (when arg != nullptr): the foot table
  // where node i has a layer, the per-node foot and kernel otherwise.
  double update(std::size_t i, const double* v, int* arg) const {
    if (order2_) return update2(i, v, arg);
    if constexpr (kGame) return update_game(i, v, arg);
    const double b = discount(i);
    const bool exit = p_.out_of_domain == OutOfDomain::kExitCost;
    const std::size_t nc = controls_.size();
    const double* cc = step_control_cost_.data();
    double best = kInf;
    const std::int32_t l = table_.enabled() ? table_.layer_of(i) : -1;
    if (l >= 0 && !arg) {
      const detail::FootEntry<D>* e = table_.layer(l);
      auto q = [&](std::size_t j) {
        return cc[j] + b * (e[j].exit ? p_.exit_cost : FootTable<D>::interpolate(v, i, e[j]));
      };
      best = min_over(nc, q);
    } else if (l >= 0) {
      const detail::FootEntry<D>* e = table_.layer(l);
      for (std::size_t j = 0; j < nc; ++j) {
        const double val = e[j].exit ? p_.exit_cost : FootTable<D>::interpolate(v, i, e[j]);
        const double q = cc[j] + b * val;
        if (q < best || std::isnan(q)) best = q, *arg = static_cast<int>(j);  // a NaN sticks
      }
    } else {
      // Near the ends of a translation axis: the table's foot where its corners fit the grid.
      const detail::FootEntry<D>* e = l < -1 ? table_.layer(FootTable<D>::edge_layer(l)) : nullptr;
      typename FootTable<D>::Window win{};
      if (e) win = table_.window(i);
      const double* x = &coords_[i * D];
      for (std::size_t j = 0; j < nc; ++j) {
        double val;
        if (e && FootTable<D>::fits(e[j], win)) {
          val = e[j].exit ? p_.exit_cost : FootTable<D>::interpolate(v, i, e[j]);
        } else {
          double y[D];
          foot(x, controls_[j].data(), y);
          if (!kernel_.interpolate(v, y, !exit, val)) val = p_.exit_cost;
        }
        const double q = cc[j] + b * val;
        if (q < best || std::isnan(q)) {  // a NaN control's value sticks (std::min drops it)
          best = q;
          if (arg) *arg = static_cast<int>(j);
        }
      }
    }
    return node_cost(i) + best;
  }

  // The Gauss-Seidel update: as update(), but each control's equation is solved for the node's own
  // value (weight s of itself among the corners): v_i = (c + beta (I - s v_i)) / (1 - beta s).
  // The minimum of these fixed points is the fixed point of the minimum (increasing affine maps
  // with slopes < 1), so the discrete solution is unchanged and self-loops converge at once.
  double update_in_place(std::size_t i, const double* v) const {
    if constexpr (kGame) return update_in_place_game(i, v);
    const double b = discount(i), a = node_cost(i), vi = v[i];
    const bool exit = p_.out_of_domain == OutOfDomain::kExitCost;
    const std::size_t nc = controls_.size();
    const double* cc = step_control_cost_.data();
    const std::int32_t l = table_.enabled() ? table_.layer_of(i) : -1;
    if (l >= 0) {
      const detail::FootEntry<D>* e = table_.layer(l);
      auto val = [&](std::size_t j) {
        return e[j].exit ? p_.exit_cost : FootTable<D>::interpolate(v, i, e[j]);
      };
      if (b == beta0_)  // the common discount: 1 / (1 - beta s) is precomputed
        return min_over(nc, [&](std::size_t j) {
          return (a + cc[j] + b * (val(j) - e[j].self * vi)) * e[j].inv_den;
        });
      return min_over(nc, [&](std::size_t j) {
        return (a + cc[j] + b * (val(j) - e[j].self * vi)) / (1.0 - b * e[j].self);
      });
    }
    const detail::FootEntry<D>* e = l < -1 ? table_.layer(FootTable<D>::edge_layer(l)) : nullptr;
    typename FootTable<D>::Window win{};
    if (e) win = table_.window(i);
    const double* x = &coords_[i * D];
    double best = kInf;
    for (std::size_t j = 0; j < nc; ++j) {
      if (e && FootTable<D>::fits(e[j], win)) {
        const double val = e[j].exit ? p_.exit_cost : FootTable<D>::interpolate(v, i, e[j]);
        best =
            nan_aware_min(best, (a + cc[j] + b * (val - e[j].self * vi)) / (1.0 - b * e[j].self));
        continue;
      }
      double y[D];
      foot(x, controls_[j].data(), y);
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
      best = nan_aware_min(best, (a + cc[j] + b * rest) / (1.0 - b * self));
    }
    return best;
  }

  // min_j q(j) in four independent chains, so the compares do not serialise the loop; NaN when
  // any q(j) is NaN (std::min would drop it), flagged on the side to keep the chains branch-free.
  template <class Q>
  static double min_over(std::size_t nc, Q&& q) {
    double m0 = kInf, m1 = kInf, m2 = kInf, m3 = kInf;
    bool nan = false;
    auto take = [&nan](double& m, double x) {
      nan |= std::isnan(x);
      m = std::min(m, x);
    };
    std::size_t j = 0;
    for (; j + 4 <= nc; j += 4) {
      take(m0, q(j));
      take(m1, q(j + 1));
      take(m2, q(j + 2));
      take(m3, q(j + 3));
    }
    for (; j < nc; ++j) take(m0, q(j));
    if (nan) return std::numeric_limits<double>::quiet_NaN();
    return std::min(std::min(m0, m1), std::min(m2, m3));
  }
  // max_k q(k), NaN when any q(k) is NaN: a game's inner max over the disturbance samples.
  template <class Q>
  static double max_over(std::size_t nd, Q&& q) {
    double m = -kInf;
    bool nan = false;
    for (std::size_t k = 0; k < nd; ++k) {
      const double x = q(k);
      nan |= std::isnan(x);
      m = std::max(m, x);
    }
    return nan ? std::numeric_limits<double>::quiet_NaN() : m;
  }

  // A game's disturbance samples (as controls: ends included, so the box's vertices are among
  // them); a model without disturbances refuses disturbance_samples. Policy iteration is refused
  // for games: evaluating a control policy would be a max problem, not a linear solve.
  void sample_disturbances();
  [[noreturn]] static void refuse_game_policy_iteration();

  // A game's update (order 1): min_j [c(i, j) + beta(i) max_k I[v](y_ijk)] over the controls j
  // and disturbances k (action j nd + k of the foot table), the argmin control in arg.
  double update_game(std::size_t i, const double* v, int* arg) const;

  // A game's Gauss-Seidel update: min_j max_k of each (control, disturbance) equation solved for
  // the node's own value; the max of increasing affine maps with slopes < 1 has the max of their
  // fixed points as its fixed point (as the min has the min), so the discrete solution is that of
  // update_game.
  double update_in_place_game(std::size_t i, const double* v) const;

  void check_order();

  // The order-2 update: min_j over the Heun foot y_j of the limited cubic value, the stage cost
  // by the trapezoid rule; a minimum-time foot inside the target costs its exact entry time.
  // Kept out of update() and its per-action body inlined, as before games: update() stays small
  // enough to inline into the order-1 sweeps.
  [[gnu::noinline]] double update2(std::size_t i, const double* v, int* arg) const;

  // Order 2: where f ignores the translation axes, a foot's displacement depends only on the
  // other states (a "layer"); disp_ holds it per (layer, control), so the hot loop skips the
  // dynamics. Not built above 64 MB.
  void precompute_displacements();
  // The layer of node i: its index on the grid of the non-translation axes.
  std::size_t disp_layer(std::size_t i) const;

  // Order 2, minimum time: each target node's Kruzkov value of T = -t, t its shortest time to
  // leave the target backwards along a straight step of some control (0 where none leaves); in a
  // game, min over controls of the max over disturbances (the value's structure).
  void precompute_ghosts();

  // f(x, u, d) of a game, f(x, u) otherwise (d unused).
  void dynamics(const double* x, const double* u, const double* d, double* dx) const;
  const double* disturbance(std::size_t k) const;
  // The foot of action a: control a (a game: control a / nd_ against disturbance a % nd_).
  void action_foot(const double* x, std::size_t a, double* y) const;

  // foot() of a game: f(x, u, d) at both stages (a separate function, so foot() is unchanged).
  void game_foot(const double* x, const double* u, const double* d, double* y) const;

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
      const SlNode t = this->node_terms(x.data());
      if (order2_) node_pen_.push_back(t.penalty);
      fixed_[i] = t.fixed;
      fixed_count_ += fixed_[i];
      node_beta_[i] = t.beta;
      node_cost_[i] = t.cost;
      terminal_[i] = t.terminal;
    }
    this->compute_control_costs();
    for (std::size_t j = 0; j < controls_.size(); ++j)
      step_control_cost_.push_back(control_cost(j));
    has_penalty_ = !p_.circles.empty() || !p_.boxes.empty() || !p_.constraints.empty();
    if (order2_ && p_.kind == ProblemKind::kMinimumTime) precompute_ghosts();
    if (order2_) precompute_displacements();
    if (!order2_)  // the table holds multilinear weights, which order 2 does not use
      table_.build(grid_, translation_axes(model_), na_, clamp(),
                   [&](const double* z, std::size_t a, double* y) { action_foot(z, a, y); });
    beta0_ = p_.kind == ProblemKind::kMinimumTime ? std::exp(-h_) : discount(0);
    table_.set_discount(beta0_);
  }

  const Grid& grid_;
  GridKernel<D> kernel_;
  CubicKernel<D> cubic_;
  std::size_t n_;
  std::vector<std::array<double, Dd>> dist_;  // a game's disturbance samples
  std::size_t nd_ = 1, na_ = 0;               // disturbances (1 without), actions nc x nd_
  double beta0_ = 1.0;
  std::vector<double> coords_, node_cost_, node_beta_, step_control_cost_, terminal_;
  detail::FootTable<D> table_;
  std::vector<unsigned char> fixed_;
  std::size_t fixed_count_ = 0;
  double updates_ = 0.0;
  bool order2_ = false, has_penalty_ = false;
  std::vector<double> node_pen_, ghost_;  // order 2: penalty per node, target extension
  std::vector<double> disp_;              // order 2: foot displacements per (layer, action)
};

}  // namespace detail
}  // namespace hjtab::hjb

#include "hjtab/hjb/sl_solver_game.hpp"
#include "hjtab/hjb/sl_solver_order2.hpp"
