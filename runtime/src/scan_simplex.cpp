// The simplex estimator (simplex.h) for the controller: the value at one point on any table, and
// the AS-MPC step's scan over a cloud on raw tables (d + 1 reads per point instead of 2^d).
#include <pthread.h>

#include <cfloat>
#include <cmath>

#include "locate.h"
#include "simplex.h"

namespace {

using hjtab::detail::Best;
using hjtab::detail::Form;
using hjtab::detail::Frame;
using hjtab::detail::RuntimeAxis;

// The cell of x on axis a (clamped on a non-periodic axis): lower node i0, upper i1 (wrapped), w.
inline void cell_of(const RuntimeAxis& a, double x, std::uint32_t& i0, std::uint32_t& i1, double& w) {
  if (a.periodic) {
    const double t = hjtab::detail::periodic_cells(x, a.lo, a.spacing, a.inv_spacing, a.n);
    i0 = static_cast<std::uint32_t>(t);
    if (i0 > a.n - 1) i0 = a.n - 1;
    w = t - i0;
    i1 = i0 + 1 == a.n ? 0 : i0 + 1;
    return;
  }
  if (x < a.lo) x = a.lo;
  if (x > a.hi) x = a.hi;
  const double t = (x - a.lo) * a.inv_spacing;
  i0 = static_cast<std::uint32_t>(t);
  if (i0 > a.n - 2) i0 = a.n - 2;
  i1 = i0 + 1;
  w = t - i0;
  if (w > 1.0) w = 1.0;  // x == hi with rounding
}

template <int D>
double raw_value(const hjtab::detail::ValueArray& va, std::uint64_t base, const std::uint64_t* step,
                 const double* w) {
  return va.codec == HJT_CODEC_RAW_F64
             ? hjtab::detail::kuhn_simplex<double, D>(static_cast<const double*>(va.data), base, step, w)
             : hjtab::detail::kuhn_simplex<float, D>(static_cast<const float*>(va.data), base, step, w);
}

double raw_value(const hjtab::detail::ValueArray& va, std::uint32_t d, std::uint64_t base,
                 const std::uint64_t* step, const double* w) {
  switch (d) {
    case 1: return raw_value<1>(va, base, step, w);
    case 2: return raw_value<2>(va, base, step, w);
    case 3: return raw_value<3>(va, base, step, w);
    case 4: return raw_value<4>(va, base, step, w);
    case 5: return raw_value<5>(va, base, step, w);
    case 6: return raw_value<6>(va, base, step, w);
    case 7: return raw_value<7>(va, base, step, w);
    default: return raw_value<8>(va, base, step, w);  // HJT_MAX_DIMS
  }
}

// The same simplex through the codec, node by node (d + 1 node decodes, not a cell blend each).
double codec_value(const hjt_table* t, std::uint32_t s, const std::uint32_t* i0,
                   const std::uint32_t* i1, const double* w) {
  const std::uint32_t d = t->ndim;
  std::uint32_t rank[HJT_MAX_DIMS], axis[HJT_MAX_DIMS] = {}, g[HJT_MAX_DIMS] = {};
  double sw[HJT_MAX_DIMS] = {};
  hjtab::detail::kuhn_ranks<HJT_MAX_DIMS>(w, rank);  // entries d.. are -1: ranked last, unused
  for (std::uint32_t k = 0; k < d; ++k) sw[rank[k]] = w[k], axis[rank[k]] = k, g[k] = i0[k];
  const bool cached = hjtab::detail::cached_codec(t->values[s].codec);
  hjt_cache* cache = cached ? t->cache : nullptr;
  if (cached) pthread_mutex_lock(&cache->lock);  // as hjt_value: the shared cache is guarded
  double sum = (1.0 - sw[0]) * hjtab::detail::node_value(t, cache, s, g);
  for (std::uint32_t i = 0; i < d; ++i) {
    g[axis[i]] = i1[axis[i]];
    sum += (i + 1 < d ? sw[i] - sw[i + 1] : sw[i]) * hjtab::detail::node_value(t, cache, s, g);
  }
  if (cached) pthread_mutex_unlock(&cache->lock);
  return sum;
}

// One table axis of the scan in index units: t_j = a + b e1[j] + c e2[j] is the fractional node
// index of cloud point j.
struct IndexAxis {
  double a, b, c;
  const double* e1;
  const double* e2;
  double n, top, spacing;  // top: n - 1 (the last node of a non-periodic axis)
  std::uint64_t stride;
  std::int32_t last_cell;  // n - 2 (non-periodic) or n - 1 (periodic)
  bool periodic;
};

IndexAxis index_axis(const Form& f, const RuntimeAxis& ra, std::uint64_t stride) {
  IndexAxis r;
  r.a = (f.a - ra.lo) * ra.inv_spacing;
  r.b = f.b * ra.inv_spacing;
  r.c = f.c * ra.inv_spacing;
  r.e1 = f.e1;
  r.e2 = f.e2;
  r.n = ra.n;
  r.top = ra.n - 1.0;
  r.spacing = ra.spacing;
  r.stride = stride;
  r.periodic = ra.periodic;
  r.last_cell = static_cast<std::int32_t>(ra.periodic ? ra.n - 1 : ra.n - 2);
  if (r.periodic)  // once per step: the base wraps to [0, n), finite for any finite state
    r.a = hjtab::detail::periodic_cells(f.a, ra.lo, ra.spacing, ra.inv_spacing, ra.n);
  return r;
}

constexpr std::uint32_t kBlock = 64;

template <typename T, int D>
Best scan(const hjt_controller* c, const Frame& f, const double* cost, const T* values) {
  const double vw = c->options.value_weight, cw = c->options.cost_weight;
  const double slope = c->table->outside_slope;
  const std::uint32_t P = c->cloud.h.point_count;
  const bool obstacles = c->obstacle_count > 0 && f.planar;
  IndexAxis F[D];
  for (int k = 0; k < D; ++k) F[k] = index_axis(f.table[k], c->table->axes[k], c->table->strides[k]);
  Best best;
  double t[D][kBlock];
  for (std::uint32_t j0 = 0; j0 < P; j0 += kBlock) {
    const std::uint32_t len = P - j0 < kBlock ? P - j0 : kBlock;
    for (int k = 0; k < D; ++k) {  // the block's transform first: vectorises
      const double a = F[k].a, b = F[k].b, cc = F[k].c;
      const double* e1 = F[k].e1 + j0;
      const double* e2 = F[k].e2 + j0;
      for (std::uint32_t i = 0; i < len; ++i) t[k][i] = a + b * e1[i] + cc * e2[i];
    }
    for (std::uint32_t i = 0; i < len; ++i) {
      std::uint64_t base = 0, step[D];
      double w[D], e[D], out2 = 0.0;
      for (int k = 0; k < D; ++k) {
        double x = t[k][i];
        std::int32_t cell;
        if (F[k].periodic) {
          if (x < 0) x += F[k].n;
          if (x >= F[k].n) x -= F[k].n;
          if (!(x >= 0 && x < F[k].n)) x -= F[k].n * std::floor(x / F[k].n);  // rare: long horizons
          if (!(x >= 0 && x < F[k].n)) x = 0.0;  // |state| so large that the wrap lost all digits
          cell = static_cast<std::int32_t>(x);
          if (cell > F[k].last_cell) cell = F[k].last_cell;
          w[k] = x - cell;
          e[k] = 0.0;
          // The upper node of the last cell is node 0: the step back wraps (unsigned sum).
          step[k] = cell == F[k].last_cell ? std::uint64_t{0} - cell * F[k].stride : F[k].stride;
        } else {
          const double xc = x < 0 ? 0 : (x > F[k].top ? F[k].top : x);
          e[k] = (x - xc) * F[k].spacing;
          out2 += e[k] * e[k];
          cell = static_cast<std::int32_t>(xc);
          if (cell > F[k].last_cell) cell = F[k].last_cell;
          w[k] = xc - cell;
          step[k] = F[k].stride;
        }
        base += static_cast<std::uint64_t>(cell) * F[k].stride;
      }
      double v = hjtab::detail::kuhn_simplex<T, D>(values, base, step, w);
      if (out2 > 0)  // rescaled where the squares overflow (points beyond ~1e154)
        v += slope * (out2 <= DBL_MAX ? std::sqrt(out2) : hjtab::detail::scaled_norm(e, D));
      const std::uint32_t j = j0 + i;
      double score = cw * cost[j] + vw * v;
      if (obstacles)
        score += hjtab::detail::penalties(c, f.ox.a + f.ox.b * f.ox.e1[j] + f.ox.c * f.ox.e2[j],
                                          f.oy.a + f.oy.b * f.oy.e1[j] + f.oy.c * f.oy.e2[j]);
      if (score < best.value) best.value = score, best.index = j;
    }
  }
  return best;
}

template <typename T>
bool dispatch(const hjt_controller* c, const Frame& f, const double* cost, const T* v, Best& best) {
  switch (c->table_ndim) {
    case 1: best = scan<T, 1>(c, f, cost, v); return true;
    case 2: best = scan<T, 2>(c, f, cost, v); return true;
    case 3: best = scan<T, 3>(c, f, cost, v); return true;
    case 4: best = scan<T, 4>(c, f, cost, v); return true;
    case 5: best = scan<T, 5>(c, f, cost, v); return true;
    case 6: best = scan<T, 6>(c, f, cost, v); return true;
  }
  return false;
}

}  // namespace

namespace hjtab::detail {

double simplex_value(const hjt_controller* c, std::uint32_t s, const double* q) {
  const hjt_table* t = c->table;
  const std::uint32_t d = t->ndim;
  std::uint32_t i0[HJT_MAX_DIMS], i1[HJT_MAX_DIMS];
  std::uint64_t base = 0, step[HJT_MAX_DIMS];
  double w[HJT_MAX_DIMS];
  for (std::uint32_t k = 0; k < HJT_MAX_DIMS; ++k) w[k] = -1.0;  // unused axes rank last
  for (std::uint32_t k = 0; k < d; ++k) {
    cell_of(t->axes[k], q[k], i0[k], i1[k], w[k]);
    base += i0[k] * t->strides[k];
    step[k] = i1[k] * t->strides[k] - i0[k] * t->strides[k];  // wraps on a periodic axis
  }
  const ValueArray& va = t->values[s];
  if (va.codec == HJT_CODEC_RAW_F64 || va.codec == HJT_CODEC_RAW_F32)
    return raw_value(va, d, base, step, w);
  return codec_value(t, s, i0, i1, w);
}

bool simplex_scan(const hjt_controller* c, const Frame& f, const double* cost, Best& best) {
  if (!c->raw || c->blend_count != 1 || c->options.interpolation != HJT_INTERP_SIMPLEX) return false;
  const ValueArray& va = c->table->values[c->blend_situation[0]];
  return va.codec == HJT_CODEC_RAW_F64
             ? dispatch(c, f, cost, static_cast<const double*>(va.data), best)
             : dispatch(c, f, cost, static_cast<const float*>(va.data), best);
}

}  // namespace hjtab::detail
