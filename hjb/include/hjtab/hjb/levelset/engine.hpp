// The level-set engine: derivative sweeps (window_sweep), Lax-Friedrichs flux and TVD Runge-Kutta
// stages over the whole grid, or (given a SlabComm) over one slab of axis 0 plus its halo; one
// per-node code for both, so the slab solve equals the one-process solve bit for bit.
#pragma once
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/hjb/distributed/slab.hpp"
#include "hjtab/hjb/levelset/problem.hpp"
#include "hjtab/hjb/levelset/stencil.hpp"
#include "hjtab/hjb/simd_dispatch.hpp"

namespace hjtab::hjb::levelset::detail {

// A kernel whose bound depends on the costate: alpha_range(x, idx, pmin, pmax, a) writes per axis
// the max of |dH/dp_d| over the box pmin <= p <= pmax (ToolboxLS's partialFunc with derivMin/Max).
template <class K, class R>
concept CostateAlpha = requires(const K& k, const R* x, const std::size_t* i, R* a) {
  k.alpha_range(x, i, x, x, a);
};

// alpha at node i of a line for a costate-dependent bound: GLF over the grid-wide range
// [grid_lo, grid_hi], LLF with p_d's range narrowed to the node's [D-, D+] for axis d, LLLF with
// all of p local.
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
inline constexpr std::size_t kStencilHalo = 3;  // WENO5 reads nodes c-2..c+3 of a window c

// All buffers are sized here, before the time loop; the loop itself allocates nothing. Without a
// comm the engine owns the whole grid (off_ = 0, first_ = 0); with one it owns the slabs
// [begin, end) of axis 0, its arrays hold window() slabs and the owned ones start at off_, and
// each stage exchanges the halo first (the only difference in the per-node code is that offset).
template <class Kernel, class R, std::size_t D>
class Engine : private ::hjtab::hjb::detail::LineDispatch<Engine<Kernel, R, D>, R> {
  friend class ::hjtab::hjb::detail::LineDispatch<Engine, R>;  // it compiles line_body per vector level

 public:
  Engine(const Kernel& kernel, const LevelSetProblem& prob, const LevelSetOptions& opt,
         hjb::SlabComm* comm = nullptr)
      : k_(kernel), opt_(opt), bc_(prob.resolved_boundary()), comm_(comm), threads_(opt.threads) {
    const Grid& g = prob.grid;
    grid_size_ = g.size();
    for (std::size_t a = 0; a < D; ++a) {
      n_[a] = g.axis(a).n;
      stride_[a] = g.stride(a);
      dx_[a] = static_cast<R>(g.axis(a).spacing());
      for (std::size_t i = 0; i < n_[a]; ++i)
        xs_[a].push_back(static_cast<R>(g.axis(a).coordinate(i)));
    }
    const bool periodic0 = bc_[0] == Boundary::kPeriodic;
    l_ = hjb::partition_slabs(n_[0], stride_[0], comm ? comm->rank() : 0, comm ? comm->size() : 1,
                              periodic0);
    if (comm && !std::is_same_v<R, double>)
      throw Error(ErrorCode::kInvalidArgument, "levelset slab: the halo exchange is in double");
    if (comm) hjb::set_halo(l_, kStencilHalo, "levelset");
    own_ = l_.owned() * l_.slab;
    first_ = l_.begin * l_.slab;
    off_ = l_.halo * l_.slab;
    for (std::size_t a = 0; a < D; ++a) {
      dl_[a].assign(own_, R(0));
      dr_[a].assign(own_, R(0));
    }
    if (threads_ <= 0) threads_ = omp_get_max_threads();
    std::size_t scratch = n_[D - 1] + 8;  // padded line and two dump entries
    for (std::size_t a = 0; a + 1 < D; ++a) scratch = std::max(scratch, 7 * stride_[a]);
    scratch_size_ = scratch;
    scratch_.assign(scratch * static_cast<std::size_t>(threads_), R(0));
    phi_.assign(l_.window() * l_.slab, R(0));
    stage_.assign(phi_.size(), R(0));
    if (opt.set == SetKind::kReachTube && opt.tube == TubeMethod::kMinOverTime)
      before_.assign(own_, R(0));
    if constexpr (kCostate) ranges_.assign(2 * D * static_cast<std::size_t>(threads_), R(0));
    // The problem holds the whole grid, or (slab_nodes > 0) exactly this rank's slabs.
    const std::size_t from = prob.slab_nodes ? 0 : first_;
    if (prob.slab_nodes && (prob.slab_first != first_ || prob.slab_nodes != own_))
      throw Error(ErrorCode::kInvalidArgument,
                  "levelset slab: the problem holds nodes " + std::to_string(prob.slab_first) +
                      " + " + std::to_string(prob.slab_nodes) + ", this rank owns " +
                      std::to_string(first_) + " + " + std::to_string(own_));
    for (std::size_t i = 0; i < own_; ++i) phi_[off_ + i] = static_cast<R>(prob.target[from + i]);
    if (!prob.obstacle.empty()) {
      neg_obstacle_.resize(own_);
      for (std::size_t i = 0; i < own_; ++i)
        neg_obstacle_[i] = static_cast<R>(-prob.obstacle[from + i]);
      apply_obstacle();
    }
    compute_alpha();
  }

  const hjb::SlabLayout& layout() const { return l_; }
  const std::array<R, D>& alpha() const { return alpha_; }
  double dt() const { return dt_; }
  int threads() const { return threads_; }
  // The whole grid's values (no comm), or this rank's window (owned part from owned_phi()).
  const std::vector<R>& phi() const { return phi_; }
  const R* owned_phi() const { return phi_.data() + off_; }
  std::size_t owned_nodes() const { return own_; }
  // Frees the derivative and stage arrays once the march is done (an owned copy then adds
  // nothing to the peak memory).
  void release_work() {
    for (std::size_t a = 0; a < D; ++a) std::vector<R>().swap(dl_[a]), std::vector<R>().swap(dr_[a]);
    std::vector<R>().swap(stage_);
    std::vector<R>().swap(scratch_);
  }

  // One full time step of length h with the configured integrator; tube: rate only decreases V
  // (restrict_update) or V is the minimum with the values before the step (min_over_time).
  void step(R h) {
    if (!before_.empty())
      std::copy(phi_.begin() + static_cast<long>(off_),
                phi_.begin() + static_cast<long>(off_ + own_), before_.begin());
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
      for (std::size_t i = 0; i < own_; ++i) phi_[off_ + i] = std::min(phi_[off_ + i], before_[i]);
    if (!neg_obstacle_.empty()) apply_obstacle();
  }

 private:
  void apply_obstacle() {
    for (std::size_t i = 0; i < own_; ++i)
      phi_[off_ + i] = std::max(phi_[off_ + i], neg_obstacle_[i]);
  }

  // idx/x of owned node `i` (global multi-index).
  void locate(std::size_t i, std::size_t* idx, R* x) const {
    std::size_t flat = first_ + i;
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
    std::size_t nan_node = grid_size_;
    for (std::size_t f = 0; f < own_; ++f) {
      locate(f, idx.data(), x.data());
      k_.alpha(x.data(), idx.data(), a.data());
      for (std::size_t d = 0; d < D; ++d) {
        // std::max would drop a NaN bound, and the CFL step would then ignore this node.
        if (std::isnan(static_cast<double>(a[d]))) {
          if (!comm_)
            throw Error(ErrorCode::kNumerical, "levelset: the model's dissipation bound |dH/dp_" +
                                                   std::to_string(d) + "| at node " +
                                                   std::to_string(f) + " is NaN");
          if (nan_node == grid_size_) nan_node = first_ + f;
        }
        alpha_[d] = std::max(alpha_[d], a[d]);
      }
    }
    if (comm_) {  // every rank learns of a NaN bound anywhere and refuses together
      const std::size_t first_nan = hjb::lowest_node(*comm_, nan_node, grid_size_);
      if (first_nan != grid_size_)
        throw Error(ErrorCode::kNumerical,
                    "levelset: the model's dissipation bound |dH/dp| at node " +
                        std::to_string(first_nan) + " is NaN");
      for (std::size_t d = 0; d < D; ++d)
        alpha_[d] = static_cast<R>(comm_->max(static_cast<double>(alpha_[d])));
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

  // Row pointers for nodes c-2..c+3 of axis a in block `base` of the owned part (row length L);
  // axis 0 of a slab addresses the window's slabs by their global index c. Ghost rows go to
  // scratch slots 0..5.
  void rows(const R* win, std::size_t a, std::size_t base, std::ptrdiff_t c, std::size_t L,
            R* scratch, const R** r) const {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(n_[a]);
    auto at = [&](std::ptrdiff_t j) -> const R* {
      if (a == 0 && comm_) return win + l_.local(static_cast<std::size_t>(j)) * L;
      return win + off_ + base + static_cast<std::size_t>(j) * L;
    };
    for (int m = 0; m < 6; ++m) {
      std::ptrdiff_t j = c - 2 + m;
      if (j >= 0 && j < n) {
        r[m] = at(j);
      } else if (bc_[a] == Boundary::kPeriodic) {
        r[m] = at(((j % n) + n) % n);
      } else {
        const bool low = j < 0;
        const R* e0 = at(low ? 0 : n - 1);
        const R* e1 = at(low ? 1 : n - 2);
        const int g = static_cast<int>(low ? -j : j - (n - 1));
        R* out = scratch + static_cast<std::size_t>(m) * L;
        for (std::size_t q = 0; q < L; ++q) out[q] = ghost(e0[q], e1[q], g, bc_[a]);
        r[m] = out;
      }
    }
  }

  // D-/D+ of every axis. A window between nodes c and c+1 yields D- at c+1 and D+ at c, so each
  // axis sweeps n+1 windows (axis 0: those of the owned slabs, c = begin-1 .. end-1); the two
  // edge windows write their missing half to a dump row.
  void derivatives(const R* win, R* scratch) {
    if constexpr (D >= 2) {
      const std::size_t L = stride_[0], b = l_.begin, e = l_.end, items = e - b + 1;
      R* dump = scratch + 6 * L;
      // No barrier between axes: each writes its own arrays from the same input.
#pragma omp for schedule(static) nowait
      for (std::size_t it = 0; it < items; ++it) {
        const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(b + it) - 1;
        const R* r[6];
        rows(win, 0, 0, c, L, scratch, r);
        R* left = c + 1 < static_cast<std::ptrdiff_t>(e) ? dl_[0].data() + it * L : dump;
        R* right = c >= static_cast<std::ptrdiff_t>(b) ? dr_[0].data() + (it - 1) * L : dump;
        window_sweep<R>(opt_.scheme, r, left, right, L, dx_[0]);
      }
    }
    for (std::size_t a = 1; a + 1 < D; ++a) {
      const std::size_t L = stride_[a], n = n_[a], block = n * L, items = own_ / block * (n + 1);
      R* dump = scratch + 6 * L;
#pragma omp for schedule(static) nowait
      for (std::size_t it = 0; it < items; ++it) {
        const std::size_t o = it / (n + 1);
        const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(it % (n + 1)) - 1;
        const R* r[6];
        rows(win, a, o * block, c, L, scratch, r);
        R* left = c + 1 < static_cast<std::ptrdiff_t>(n)
                      ? dl_[a].data() + o * block + static_cast<std::size_t>(c + 1) * L
                      : dump;
        R* right = c >= 0 ? dr_[a].data() + o * block + static_cast<std::size_t>(c) * L : dump;
        window_sweep<R>(opt_.scheme, r, left, right, L, dx_[a]);
      }
    }
    // Last axis: contiguous lines copied into a padded buffer (node j at buf[j + 3]).
    const std::size_t n = n_[D - 1], lines = own_ / n;
    R* buf = scratch;
    R* dump = scratch + n + 6;
    const R* in = win + off_;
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

  // Flux, tube clip and Runge-Kutta combination along one line of the last axis (in, base, out
  // point at the owned part); the switches are template parameters and the derivative rows are
  // hoisted, so the inner loop has no branches.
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
          costate_alpha_at(k_, opt_.dissipation, lo_, hi_, x.data(), idx.data(), pl, pr, i,
                           a.data());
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

  // The grid-wide range of D- and D+ per axis (GLF, LLF); called by every thread of the team.
  void costate_range() {
    R* mine = ranges_.data() + 2 * D * static_cast<std::size_t>(omp_get_thread_num());
    for (std::size_t d = 0; d < D; ++d) {
      mine[d] = std::numeric_limits<R>::infinity();
      mine[D + d] = -std::numeric_limits<R>::infinity();
    }
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < own_; ++i)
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
  // The slab's range: its owned nodes', reduced over the ranks (outside a parallel region).
  void slab_costate_range() {
    for (std::size_t d = 0; d < D; ++d) {
      R lo = std::numeric_limits<R>::infinity(), hi = -lo;
      for (std::size_t i = 0; i < own_; ++i) {
        lo = std::min(lo, std::min(dl_[d][i], dr_[d][i]));
        hi = std::max(hi, std::max(dl_[d][i], dr_[d][i]));
      }
      lo_[d] = static_cast<R>(-comm_->max(-static_cast<double>(lo)));
      hi_[d] = static_cast<R>(comm_->max(static_cast<double>(hi)));
    }
  }

  // out = wa * base + wb * (in + h * rate(in)) on the owned nodes; in == out or base == out is
  // allowed. A slab first fills the halo of `in`.
  void stage(R* in, const R* base, R* out, R wa, R wb, R h) {
    if constexpr (std::is_same_v<R, double>)
      if (comm_) comm_->exchange(in, l_);
    const bool tube = opt_.set == SetKind::kReachTube && opt_.tube == TubeMethod::kRestrictUpdate;
    const bool local = opt_.dissipation != Dissipation::kGlobalMax;
    const bool range = kCostate && local && opt_.dissipation != Dissipation::kLocalLocal;
    const bool split = range && comm_;  // a slab reduces the range over the ranks between passes
    if constexpr (kCostate)
      if (split) {
#pragma omp parallel num_threads(threads_) if (own_ >= kParallelMinNodes)
        derivatives(in, scratch_.data() +
                            static_cast<std::size_t>(omp_get_thread_num()) * scratch_size_);
        slab_costate_range();
      }
    const R* own_in = in + off_;
    const R* own_base = base + off_;
    R* own_out = out + off_;
#pragma omp parallel num_threads(threads_) if (own_ >= kParallelMinNodes)
    {
      R* scratch = scratch_.data() + static_cast<std::size_t>(omp_get_thread_num()) * scratch_size_;
      if (!split) {
        derivatives(in, scratch);
        if constexpr (kCostate)
          if (range) costate_range();
      }
      const std::size_t lines = own_ / n_[D - 1];
#pragma omp for schedule(static)
      for (std::size_t l = 0; l < lines; ++l) {
        if (local) {
          if (tube)
            this->template line<true, true>(l, own_in, own_base, own_out, wa, wb, h);
          else
            this->template line<true, false>(l, own_in, own_base, own_out, wa, wb, h);
        } else {
          if (tube)
            this->template line<false, true>(l, own_in, own_base, own_out, wa, wb, h);
          else
            this->template line<false, false>(l, own_in, own_base, own_out, wa, wb, h);
        }
      }
    }
  }

  static constexpr bool kCostate = CostateAlpha<Kernel, R>;
  Kernel k_;
  LevelSetOptions opt_;
  std::vector<Boundary> bc_;
  hjb::SlabComm* comm_ = nullptr;  // null: the whole grid in this process
  hjb::SlabLayout l_;
  int threads_ = 1;
  std::size_t own_ = 0, first_ = 0, off_ = 0, scratch_size_ = 0, grid_size_ = 0;
  std::array<std::size_t, D> n_{}, stride_{};
  std::array<R, D> dx_{}, alpha_{}, lo_{}, hi_{};  // lo_/hi_: the stage's costate range
  std::array<std::vector<R>, D> xs_, dl_, dr_;
  std::vector<R> phi_, stage_, scratch_, neg_obstacle_, before_, ranges_;
  double dt_ = 0.0;
};

}  // namespace hjtab::hjb::levelset::detail
