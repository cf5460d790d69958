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

namespace hjtab::levelset {

// The decomposed counterpart of solve_levelset (double precision): the same derivative sweeps
// (window_sweep), flux, Runge-Kutta stages and step lengths as detail::Engine, on the owned
// slabs. Every rank gets its owned slabs' final values (and time to reach) and the summary
// (whole-grid numbers reduced); no rank holds the whole grid.
template <class Model>
LevelSetResult solve_levelset_slab(const Model& model, const LevelSetProblem& prob,
                                   const LevelSetOptions& opt, hjb::SlabComm& comm,
                                   hjb::SlabLayout* layout_out = nullptr);

namespace detail {

inline constexpr std::size_t kStencilHalo = 3;  // WENO5 reads nodes c-2..c+3 of a window c

template <class Kernel, std::size_t D>
class SlabEngine : private ::hjtab::detail::LineDispatch<SlabEngine<Kernel, D>, double> {
  friend class ::hjtab::detail::LineDispatch<SlabEngine, double>;  // compiles line_body per level

 public:
  using R = double;

  SlabEngine(const Kernel& kernel, const LevelSetProblem& prob, const LevelSetOptions& opt,
             hjb::SlabComm& comm)
      : k_(kernel), opt_(opt), bc_(prob.resolved_boundary()), comm_(comm) {
    static_assert(D >= 2, "a slab decomposition needs a second axis");
    const Grid& g = prob.grid;
    for (std::size_t a = 0; a < D; ++a) {
      n_[a] = g.axis(a).n;
      stride_[a] = g.stride(a);
      dx_[a] = g.axis(a).spacing();
      for (std::size_t i = 0; i < n_[a]; ++i) xs_[a].push_back(g.axis(a).coordinate(i));
    }
    l_ = hjb::partition_slabs(n_[0], stride_[0], comm.rank(), comm.size(),
                              bc_[0] == Boundary::kPeriodic);
    hjb::set_halo(l_, kStencilHalo, "levelset");
    own_ = l_.owned() * l_.slab;
    grid_size_ = g.size();
    first_ = l_.begin * l_.slab;
    off_ = l_.halo * l_.slab;
    for (std::size_t a = 0; a < D; ++a) {
      dl_[a].assign(own_, R(0));
      dr_[a].assign(own_, R(0));
    }
    threads_ = opt.threads > 0 ? opt.threads : omp_get_max_threads();
    std::size_t scratch = std::max(n_[D - 1] + 8, 7 * l_.slab);
    for (std::size_t a = 1; a + 1 < D; ++a) scratch = std::max(scratch, 7 * stride_[a]);
    scratch_size_ = scratch;
    scratch_.assign(scratch * static_cast<std::size_t>(threads_), R(0));
    phi_.assign(l_.window() * l_.slab, R(0));
    stage_.assign(phi_.size(), R(0));
    if (opt.set == SetKind::kReachTube && opt.tube == TubeMethod::kMinOverTime)
      before_.assign(own_, R(0));
    // The problem holds the whole grid, or (slab_nodes > 0) exactly this rank's slabs.
    const std::size_t from = prob.slab_nodes ? 0 : first_;
    if (prob.slab_nodes && (prob.slab_first != first_ || prob.slab_nodes != own_))
      throw Error(ErrorCode::kInvalidArgument,
                  "levelset slab: the problem holds nodes " + std::to_string(prob.slab_first) +
                      " + " + std::to_string(prob.slab_nodes) + ", this rank owns " +
                      std::to_string(first_) + " + " + std::to_string(own_));
    for (std::size_t i = 0; i < own_; ++i) phi_[off_ + i] = prob.target[from + i];
    if (!prob.obstacle.empty()) {
      neg_obstacle_.resize(own_);
      for (std::size_t i = 0; i < own_; ++i) neg_obstacle_[i] = -prob.obstacle[from + i];
      apply_obstacle();
    }
    compute_alpha();
  }

  const hjb::SlabLayout& layout() const { return l_; }
  const std::array<R, D>& alpha() const { return alpha_; }
  double dt() const { return dt_; }
  int threads() const { return threads_; }
  const R* owned_phi() const { return phi_.data() + off_; }
  std::size_t owned_nodes() const { return own_; }
  // Frees the derivative and stage arrays once the march is done (the owned copy then adds
  // nothing to the peak memory).
  void release_work() {
    for (std::size_t a = 0; a < D; ++a) std::vector<R>().swap(dl_[a]), std::vector<R>().swap(dr_[a]);
    std::vector<R>().swap(stage_);
    std::vector<R>().swap(scratch_);
  }

  void step(R h) {
    if (!before_.empty()) std::copy(phi_.begin() + off_, phi_.begin() + off_ + own_, before_.begin());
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
    if (!before_.empty())  // helperOC minVOverTime, as detail::Engine::step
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

  void compute_alpha() {
    alpha_.fill(R(0));
    std::array<std::size_t, D> idx{};
    std::array<R, D> x{}, a{};
    std::size_t nan_node = grid_size_;
    for (std::size_t f = 0; f < own_; ++f) {
      locate(f, idx.data(), x.data());
      k_.alpha(x.data(), idx.data(), a.data());
      for (std::size_t d = 0; d < D; ++d) {
        if (std::isnan(a[d]) && nan_node == grid_size_) nan_node = first_ + f;
        alpha_[d] = std::max(alpha_[d], a[d]);
      }
    }
    // std::max drops a NaN bound; every rank learns of one anywhere and refuses together.
    const std::size_t first_nan = hjb::lowest_node(comm_, nan_node, grid_size_);
    if (first_nan != grid_size_)
      throw Error(ErrorCode::kNumerical,
                  "levelset: the model's dissipation bound |dH/dp| at node " +
                      std::to_string(first_nan) + " is NaN");
    for (std::size_t d = 0; d < D; ++d) alpha_[d] = comm_.max(alpha_[d]);
    double worst = 0.0;  // ToolboxLS's step bound: the axes' grid maxima summed (detail::Engine)
    for (std::size_t d = 0; d < D; ++d) worst += static_cast<double>(alpha_[d] / dx_[d]);
    dt_ = worst > 0.0 ? opt_.cfl / worst : opt_.final_time;
  }

  R ghost(R e0, R e1, int g, Boundary b) const {
    const R slope = b == Boundary::kExtrapolateAway
                        ? std::abs(e0 - e1) * (e0 > 0 ? R(1) : (e0 < 0 ? R(-1) : R(0)))
                        : e0 - e1;
    return e0 + static_cast<R>(g) * slope;
  }

  // Rows c-2..c+3 of axis a (global c on axis 0, from the window; within the slab otherwise).
  void rows(const R* win, std::size_t a, std::size_t base, std::ptrdiff_t c, std::size_t L,
            R* scratch, const R** r) const {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(n_[a]);
    // Axis 0 addresses window slabs; the other axes the owned part, base = block start.
    auto at = [&](std::ptrdiff_t j) -> const R* {
      if (a == 0) return win + l_.local(static_cast<std::size_t>(j)) * L;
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

  void derivatives(const R* win, R* scratch) {
    {  // Axis 0: windows c = begin-1 .. end-1 give D- and D+ of every owned slab.
      const std::size_t L = l_.slab, b = l_.begin, e = l_.end;
      R* dump = scratch + 6 * L;
      const std::size_t items = e - b + 1;
#pragma omp for schedule(static) nowait
      for (std::size_t it = 0; it < items; ++it) {
        const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(b + it) - 1;
        const R* r[6];
        rows(win, 0, 0, c, L, scratch, r);
        R* left = c + 1 < static_cast<std::ptrdiff_t>(e) ? dl_[0].data() + (it)*L : dump;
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
    const std::size_t n = n_[D - 1], lines = own_ / n;
    R* buf = scratch;
    R* dump = scratch + n + 6;
    const R* in = win + off_;
#pragma omp for schedule(static)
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
      for (int m = 0; m < 6; ++m) r[m] = buf + 1 + m;
      window_sweep<R>(opt_.scheme, r, dl + 1, dr, n - 1, dx_[D - 1]);
      for (int m = 0; m < 6; ++m) r[m] = buf + m;
      window_sweep<R>(opt_.scheme, r, dl, dump, 1, dx_[D - 1]);
      for (int m = 0; m < 6; ++m) r[m] = buf + n + m;
      window_sweep<R>(opt_.scheme, r, dump + 1, dr + n - 1, 1, dx_[D - 1]);
    }
  }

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
      const std::size_t q = off_ + f0 + i;
      out[q] = wa * base[q] + wb * (in[q] + h * rate);
    }
  }


  // As detail::Engine::costate_alpha.
  void costate_alpha(const R* x, const std::size_t* idx, const std::array<const R*, D>& pl,
                     const std::array<const R*, D>& pr, std::size_t i, R* a) const {
    costate_alpha_at(k_, opt_.dissipation, lo_, hi_, x, idx, pl, pr, i, a);
  }

  // The whole grid's range of D- and D+ per axis, reduced over the ranks (GLF, LLF).
  void costate_range() {
    for (std::size_t d = 0; d < D; ++d) {
      R lo = std::numeric_limits<R>::infinity(), hi = -lo;
      for (std::size_t i = 0; i < own_; ++i) {
        lo = std::min(lo, std::min(dl_[d][i], dr_[d][i]));
        hi = std::max(hi, std::max(dl_[d][i], dr_[d][i]));
      }
      lo_[d] = -comm_.max(-lo);
      hi_[d] = comm_.max(hi);
    }
  }

  void stage(R* in, const R* base, R* out, R wa, R wb, R h) {
    comm_.exchange(in, l_);
    const bool tube = opt_.set == SetKind::kReachTube && opt_.tube == TubeMethod::kRestrictUpdate;
    const bool local = opt_.dissipation != Dissipation::kGlobalMax;
    const bool range = kCostate && local && opt_.dissipation != Dissipation::kLocalLocal;
    if (range) {  // the range is reduced over the ranks between the two passes
#pragma omp parallel num_threads(threads_) if (own_ >= kParallelMinNodes)
      derivatives(in, scratch_.data() + static_cast<std::size_t>(omp_get_thread_num()) * scratch_size_);
      costate_range();
    }
#pragma omp parallel num_threads(threads_) if (own_ >= kParallelMinNodes)
    {
      R* scratch = scratch_.data() + static_cast<std::size_t>(omp_get_thread_num()) * scratch_size_;
      if (!range) derivatives(in, scratch);
      const std::size_t lines = own_ / n_[D - 1];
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
  hjb::SlabComm& comm_;
  hjb::SlabLayout l_;
  int threads_ = 1;
  std::size_t own_ = 0, first_ = 0, off_ = 0, scratch_size_ = 0, grid_size_ = 0;
  std::array<std::size_t, D> n_{}, stride_{};
  std::array<R, D> dx_{}, alpha_{}, lo_{}, hi_{};  // lo_/hi_: the stage's costate range
  std::array<std::vector<R>, D> xs_, dl_, dr_;
  std::vector<R> phi_, stage_, scratch_, neg_obstacle_, before_;
  double dt_ = 0.0;
};

}  // namespace detail

template <class Model>
LevelSetResult solve_levelset_slab(const Model& model, const LevelSetProblem& prob,
                                   const LevelSetOptions& opt, hjb::SlabComm& comm,
                                   hjb::SlabLayout* layout_out) {
  opt.validate();
  prob.validate();
  if (opt.precision != Precision::kDouble)
    throw Error(ErrorCode::kInvalidArgument,
                "--decompose: the level-set solver decomposes in double precision only; "
                "leave precision at \"double\"");
  constexpr std::size_t D = Model::kDim;
  using Kernel = decltype(model.template kernel<double>(prob.grid));
  detail::SlabEngine<Kernel, D> engine(model.template kernel<double>(prob.grid), prob, opt, comm);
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

}  // namespace hjtab::levelset
