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
#include "hjtab/hjb/levelset/problem.hpp"
#include "hjtab/hjb/levelset/stencil.hpp"
#include "hjtab/hjb/simd_dispatch.hpp"

namespace hjtab::levelset {
namespace detail {

int stages_of(Integrator integrator);
std::vector<double> march_times(const LevelSetOptions& opt);  // kept times, ascending

// A kernel whose bound depends on the costate: alpha_range(x, idx, pmin, pmax, a) writes per axis
// the max of |dH/dp_d| over the box pmin <= p <= pmax (ToolboxLS's partialFunc with derivMin/Max).
template <class K, class R>
concept CostateAlpha = requires(const K& k, const R* x, const std::size_t* i, R* a) {
  k.alpha_range(x, i, x, x, a);
};

// alpha at node i of a line for a costate-dependent bound (the engine and its slab version share
// it): GLF over the grid-wide range [grid_lo, grid_hi], LLF with p_d's range narrowed to the
// node's [D-, D+] for axis d, LLLF with all of p local.
template <class K, class R, std::size_t D>
void costate_alpha_at(const K& k, Dissipation mode, const std::array<R, D>& grid_lo,
                      const std::array<R, D>& grid_hi, const R* x, const std::size_t* idx,
                      const std::array<const R*, D>& pl, const std::array<const R*, D>& pr,
                      std::size_t i, R* a) {
  std::array<R, D> lo = grid_lo, hi = grid_hi, t{};
  if (mode == Dissipation::kGlobal) return k.alpha_range(x, idx, lo.data(), hi.data(), a);
  for (std::size_t d = 0; d < D; ++d) {
    if (mode == Dissipation::kLocal) lo = grid_lo, hi = grid_hi;
    lo[d] = std::min(pl[d][i], pr[d][i]);
    hi[d] = std::max(pl[d][i], pr[d][i]);
    if (mode == Dissipation::kLocal) {
      k.alpha_range(x, idx, lo.data(), hi.data(), t.data());
      a[d] = t[d];
    }
  }
  if (mode == Dissipation::kLocalLocal) k.alpha_range(x, idx, lo.data(), hi.data(), a);
}

// Below this many nodes a stage is a few microseconds: a thread team would cost more than it saves.
inline constexpr std::size_t kParallelMinNodes = 16384;

// All buffers are sized here, before the time loop; the loop itself allocates nothing.
template <class Kernel, class R, std::size_t D>
class Engine : private ::hjtab::detail::LineDispatch<Engine<Kernel, R, D>, R> {
  friend class ::hjtab::detail::LineDispatch<Engine, R>;  // it compiles line_body per vector level

 public:
  Engine(const Kernel& kernel, const LevelSetProblem& prob, const LevelSetOptions& opt)
      : k_(kernel), opt_(opt), bc_(prob.resolved_boundary()), threads_(opt.threads) {
    const Grid& g = prob.grid;
    n_total_ = g.size();
    for (std::size_t a = 0; a < D; ++a) {
      n_[a] = g.axis(a).n;
      stride_[a] = g.stride(a);
      dx_[a] = static_cast<R>(g.axis(a).spacing());
      for (std::size_t i = 0; i < n_[a]; ++i)
        xs_[a].push_back(static_cast<R>(g.axis(a).coordinate(i)));
      dl_[a].assign(n_total_, R(0));
      dr_[a].assign(n_total_, R(0));
    }
    if (threads_ <= 0) threads_ = omp_get_max_threads();
    std::size_t scratch = n_[D - 1] + 8;  // padded line and two dump entries
    for (std::size_t a = 0; a + 1 < D; ++a) scratch = std::max(scratch, 7 * stride_[a]);
    scratch_size_ = scratch;
    scratch_.assign(scratch * static_cast<std::size_t>(threads_), R(0));
    phi_.resize(n_total_);
    for (std::size_t i = 0; i < n_total_; ++i) phi_[i] = static_cast<R>(prob.target[i]);
    stage_.assign(n_total_, R(0));
    if (opt.set == SetKind::kReachTube && opt.tube == TubeMethod::kMinOverTime)
      before_.assign(n_total_, R(0));
    if constexpr (kCostate) ranges_.assign(2 * D * static_cast<std::size_t>(threads_), R(0));
    if (!prob.obstacle.empty()) {
      neg_obstacle_.resize(n_total_);
      for (std::size_t i = 0; i < n_total_; ++i)
        neg_obstacle_[i] = static_cast<R>(-prob.obstacle[i]);
      apply_obstacle();
    }
    compute_alpha();
  }

  const std::array<R, D>& alpha() const { return alpha_; }
  double dt() const { return dt_; }
  int threads() const { return threads_; }
  const std::vector<R>& phi() const { return phi_; }

  // One full time step of length h with the configured integrator; tube: rate only decreases V
  // (restrict_update) or V is the minimum with the values before the step (min_over_time).
  void step(R h) {
    if (!before_.empty()) std::copy(phi_.begin(), phi_.end(), before_.begin());
    switch (opt_.integrator) {
      case Integrator::kEuler:
        stage(phi_.data(), phi_.data(), phi_.data(), R(0), R(1), h);
        break;
      case Integrator::kRk2:
        stage(phi_.data(), phi_.data(), stage_.data(), R(0), R(1), h);
        stage(stage_.data(), phi_.data(), phi_.data(), R(0.5), R(0.5), h);
        break;
      case Integrator::kRk3:
        stage(phi_.data(), phi_.data(), stage_.data(), R(0), R(1), h);
        stage(stage_.data(), phi_.data(), stage_.data(), R(0.75), R(0.25), h);
        stage(stage_.data(), phi_.data(), phi_.data(), R(1.0 / 3), R(2.0 / 3), h);
        break;
    }
    if (!before_.empty())
      for (std::size_t i = 0; i < n_total_; ++i) phi_[i] = std::min(phi_[i], before_[i]);
    if (!neg_obstacle_.empty()) apply_obstacle();
  }

 private:
  void apply_obstacle() {
    for (std::size_t i = 0; i < n_total_; ++i) phi_[i] = std::max(phi_[i], neg_obstacle_[i]);
  }

  // Fills idx/x for node `flat` (multi-index by strides).
  void locate(std::size_t flat, std::size_t* idx, R* x) const {
    for (std::size_t a = 0; a < D; ++a) {
      idx[a] = flat / stride_[a];
      flat -= idx[a] * stride_[a];
      x[a] = xs_[a][idx[a]];
    }
  }

  // alpha_: per axis the grid max of the model's bound (global_max's constant alpha); the CFL step
  // sums these over the axes (ToolboxLS's stepBound for every dissipation).
  void compute_alpha() {
    alpha_.fill(R(0));
    std::array<std::size_t, D> idx{};
    std::array<R, D> x{}, a{};
    for (std::size_t f = 0; f < n_total_; ++f) {
      locate(f, idx.data(), x.data());
      k_.alpha(x.data(), idx.data(), a.data());
      for (std::size_t d = 0; d < D; ++d) {
        // std::max would drop a NaN bound, and the CFL step would then ignore this node.
        if (std::isnan(static_cast<double>(a[d])))
          throw Error(ErrorCode::kNumerical, "levelset: the model's dissipation bound |dH/dp_" +
                                                 std::to_string(d) + "| at node " +
                                                 std::to_string(f) + " is NaN");
        alpha_[d] = std::max(alpha_[d], a[d]);
      }
    }
    double worst = 0.0;
    for (std::size_t d = 0; d < D; ++d)
      worst += static_cast<double>(alpha_[d]) / static_cast<double>(dx_[d]);
    dt_ = worst > 0.0 ? opt_.cfl / worst : opt_.final_time;
  }

  // Ghost value at distance g (1..3) beyond edge value e0 with inner neighbour e1.
  R ghost(R e0, R e1, int g, Boundary b) const {
    const R slope = b == Boundary::kExtrapolateAway
                        ? std::abs(e0 - e1) * (e0 > 0 ? R(1) : (e0 < 0 ? R(-1) : R(0)))
                        : e0 - e1;
    return e0 + static_cast<R>(g) * slope;
  }

  // Row pointers for nodes c-2..c+3 of axis a in block `base` (row length L); ghost rows go to
  // scratch slots 0..5.
  void rows(const R* in, std::size_t a, std::size_t base, std::ptrdiff_t c, std::size_t L,
            R* scratch, const R** r) const {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(n_[a]);
    for (int m = 0; m < 6; ++m) {
      std::ptrdiff_t j = c - 2 + m;
      if (j >= 0 && j < n) {
        r[m] = in + base + static_cast<std::size_t>(j) * L;
      } else if (bc_[a] == Boundary::kPeriodic) {
        j = ((j % n) + n) % n;
        r[m] = in + base + static_cast<std::size_t>(j) * L;
      } else {
        const bool low = j < 0;
        const R* e0 = in + base + (low ? 0 : static_cast<std::size_t>(n - 1)) * L;
        const R* e1 = in + base + (low ? 1 : static_cast<std::size_t>(n - 2)) * L;
        const int g = static_cast<int>(low ? -j : j - (n - 1));
        R* out = scratch + static_cast<std::size_t>(m) * L;
        for (std::size_t q = 0; q < L; ++q) out[q] = ghost(e0[q], e1[q], g, bc_[a]);
        r[m] = out;
      }
    }
  }

  // D-/D+ of every axis. A window between nodes c and c+1 yields D- at c+1 and D+ at c, so each
  // axis sweeps n+1 windows; the two edge windows write their missing half to a dump row.
  void derivatives(const R* in, R* scratch) {
    for (std::size_t a = 0; a + 1 < D; ++a) {
      const std::size_t L = stride_[a], n = n_[a], block = n * L,
                        items = n_total_ / block * (n + 1);
      R* dump = scratch + 6 * L;
      // No barrier between axes: each writes its own arrays from the same input.
#pragma omp for schedule(static) nowait
      for (std::size_t it = 0; it < items; ++it) {
        const std::size_t o = it / (n + 1);
        const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(it % (n + 1)) - 1;
        const R* r[6];
        rows(in, a, o * block, c, L, scratch, r);
        R* left = c + 1 < static_cast<std::ptrdiff_t>(n)
                      ? dl_[a].data() + o * block + static_cast<std::size_t>(c + 1) * L
                      : dump;
        R* right = c >= 0 ? dr_[a].data() + o * block + static_cast<std::size_t>(c) * L : dump;
        window_sweep<R>(opt_.scheme, r, left, right, L, dx_[a]);
      }
    }
    // Last axis: contiguous lines copied into a padded buffer (node j at buf[j + 3]).
    const std::size_t n = n_[D - 1], lines = n_total_ / n;
    R* buf = scratch;
    R* dump = scratch + n + 6;
#pragma omp for schedule(static)  // its barrier ends the derivative pass of all axes
    for (std::size_t l = 0; l < lines; ++l) {
      const R* line = in + l * n;
      std::copy(line, line + n, buf + 3);
      for (int g = 1; g <= 3; ++g) {
        const std::size_t lo = static_cast<std::size_t>(3 - g),
                          hi = n + 2 + static_cast<std::size_t>(g);
        if (bc_[D - 1] == Boundary::kPeriodic) {
          buf[lo] = line[(n - static_cast<std::size_t>(g) % n) % n];
          buf[hi] = line[(static_cast<std::size_t>(g) - 1) % n];
        } else {
          buf[lo] = ghost(line[0], line[1], g, bc_[D - 1]);
          buf[hi] = ghost(line[n - 1], line[n - 2], g, bc_[D - 1]);
        }
      }
      R* dl = dl_[D - 1].data() + l * n;
      R* dr = dr_[D - 1].data() + l * n;
      const R* r[6];
      for (int m = 0; m < 6; ++m) r[m] = buf + 1 + m;  // windows c = 0 .. n-2
      window_sweep<R>(opt_.scheme, r, dl + 1, dr, n - 1, dx_[D - 1]);
      for (int m = 0; m < 6; ++m) r[m] = buf + m;  // c = -1: D- at node 0
      window_sweep<R>(opt_.scheme, r, dl, dump, 1, dx_[D - 1]);
      for (int m = 0; m < 6; ++m) r[m] = buf + n + m;  // c = n-1: D+ at node n-1
      window_sweep<R>(opt_.scheme, r, dump + 1, dr + n - 1, 1, dx_[D - 1]);
    }
  }

  // Flux, tube clip and Runge-Kutta combination along one line of the last axis; the switches are
  // template parameters and the derivative rows are hoisted, so the inner loop has no branches.
  template <bool kLocal, bool kTube>
  [[gnu::always_inline]] inline void line_body(std::size_t l, const R* in, const R* base, R* out,
                                               R wa, R wb, R h) const {
    const std::size_t n = n_[D - 1], f0 = l * n;
    std::array<std::size_t, D> idx{};
    std::array<R, D> x{}, p{}, a = alpha_;
    std::array<const R*, D> pl, pr;
    for (std::size_t d = 0; d < D; ++d) {
      pl[d] = dl_[d].data() + f0;
      pr[d] = dr_[d].data() + f0;
    }
    locate(f0, idx.data(), x.data());
    const R* xl = xs_[D - 1].data();
    for (std::size_t i = 0; i < n; ++i) {
      idx[D - 1] = i;
      x[D - 1] = xl[i];
      if constexpr (kLocal) {
        if constexpr (kCostate)
          costate_alpha(x.data(), idx.data(), pl, pr, i, a.data());
        else
          k_.alpha(x.data(), idx.data(), a.data());
      }
      R diss = R(0);
      for (std::size_t d = 0; d < D; ++d) {
        const R lo = pl[d][i], hi = pr[d][i];
        p[d] = R(0.5) * (lo + hi);
        diss += a[d] * R(0.5) * (hi - lo);
      }
      R rate = k_.hamiltonian(x.data(), idx.data(), p.data()) + diss;
      if constexpr (kTube) rate = std::min(rate, R(0));
      out[f0 + i] = wa * base[f0 + i] + wb * (in[f0 + i] + h * rate);
    }
  }


  // alpha at node i of a line for a costate-dependent bound: GLF over the stage's grid-wide range,
  // LLF with p_d's range narrowed to the node's [D-, D+] for axis d, LLLF with all of p local.
  void costate_alpha(const R* x, const std::size_t* idx, const std::array<const R*, D>& pl,
                     const std::array<const R*, D>& pr, std::size_t i, R* a) const {
    costate_alpha_at(k_, opt_.dissipation, lo_, hi_, x, idx, pl, pr, i, a);
  }

  // The grid-wide range of D- and D+ per axis (GLF, LLF); called by every thread of the team.
  void costate_range() {
    R* mine = ranges_.data() + 2 * D * static_cast<std::size_t>(omp_get_thread_num());
    for (std::size_t d = 0; d < D; ++d) {
      mine[d] = std::numeric_limits<R>::infinity();
      mine[D + d] = -std::numeric_limits<R>::infinity();
    }
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n_total_; ++i)
      for (std::size_t d = 0; d < D; ++d) {
        mine[d] = std::min(mine[d], std::min(dl_[d][i], dr_[d][i]));
        mine[D + d] = std::max(mine[D + d], std::max(dl_[d][i], dr_[d][i]));
      }
#pragma omp single
    {
      const std::size_t team = static_cast<std::size_t>(omp_get_num_threads());
      for (std::size_t d = 0; d < D; ++d) {
        lo_[d] = ranges_[d];
        hi_[d] = ranges_[D + d];
        for (std::size_t t = 1; t < team; ++t) {
          lo_[d] = std::min(lo_[d], ranges_[2 * D * t + d]);
          hi_[d] = std::max(hi_[d], ranges_[2 * D * t + D + d]);
        }
      }
    }
  }

  // out = wa * base + wb * (in + h * rate(in)); in == out or base == out is allowed.
  void stage(const R* in, const R* base, R* out, R wa, R wb, R h) {
    const bool tube = opt_.set == SetKind::kReachTube && opt_.tube == TubeMethod::kRestrictUpdate;
    const bool local = opt_.dissipation != Dissipation::kGlobalMax;
    const bool range = kCostate && local && opt_.dissipation != Dissipation::kLocalLocal;
#pragma omp parallel num_threads(threads_) if (n_total_ >= kParallelMinNodes)
    {
      R* scratch = scratch_.data() + static_cast<std::size_t>(omp_get_thread_num()) * scratch_size_;
      derivatives(in, scratch);
      if constexpr (kCostate)
        if (range) costate_range();
      const std::size_t n = n_[D - 1], lines = n_total_ / n;
#pragma omp for schedule(static)
      for (std::size_t l = 0; l < lines; ++l) {
        if (local) {
          if (tube)
            this->template line<true, true>(l, in, base, out, wa, wb, h);
          else
            this->template line<true, false>(l, in, base, out, wa, wb, h);
        } else {
          if (tube)
            this->template line<false, true>(l, in, base, out, wa, wb, h);
          else
            this->template line<false, false>(l, in, base, out, wa, wb, h);
        }
      }
    }
  }

  static constexpr bool kCostate = CostateAlpha<Kernel, R>;
  Kernel k_;
  LevelSetOptions opt_;
  std::vector<Boundary> bc_;
  int threads_ = 1;
  std::size_t n_total_ = 0, scratch_size_ = 0;
  std::array<std::size_t, D> n_{}, stride_{};
  std::array<R, D> dx_{}, alpha_{}, lo_{}, hi_{};  // lo_/hi_: the stage's costate range
  std::array<std::vector<R>, D> xs_, dl_, dr_;
  std::vector<R> phi_, stage_, scratch_, neg_obstacle_, before_, ranges_;
  double dt_ = 0.0;
};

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

}  // namespace hjtab::levelset
