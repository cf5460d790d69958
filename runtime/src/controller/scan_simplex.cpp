// The simplex estimator (simplex.h) for the controller: the value at one point on any table, and
// the AS-MPC step's scan over a cloud on raw tables (d + 1 reads per point instead of 2^d).
#include <pthread.h>

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "codec/codec_table.h"
#include "table/locate.h"
#include "controller/simplex.h"

namespace {

using hjtab::runtime::detail::Best;
using hjtab::runtime::detail::Form;
using hjtab::runtime::detail::Frame;
using hjtab::runtime::detail::RuntimeAxis;

// The cell of x on axis a (clamped on a non-periodic axis): lower node i0, upper i1 (wrapped), w.
inline void cell_of(const RuntimeAxis& a, double x, std::uint32_t& i0, std::uint32_t& i1, double& w) {
  if (a.periodic) {
    const double t = hjtab::runtime::detail::periodic_cells(x, a.lo, a.spacing, a.inv_spacing, a.n);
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
double raw_value(const hjtab::runtime::detail::ValueArray& va, std::uint64_t base, const std::uint64_t* step,
                 const double* w) {
  return va.codec == HJT_CODEC_RAW_F64
             ? hjtab::runtime::detail::kuhn_simplex<double, D>(static_cast<const double*>(va.data), base, step, w)
             : hjtab::runtime::detail::kuhn_simplex<float, D>(static_cast<const float*>(va.data), base, step, w);
}

double raw_value(const hjtab::runtime::detail::ValueArray& va, std::uint32_t d, std::uint64_t base,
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
  hjtab::runtime::detail::kuhn_ranks<HJT_MAX_DIMS>(w, rank);  // entries d.. are -1: ranked last, unused
  for (std::uint32_t k = 0; k < d; ++k) sw[rank[k]] = w[k], axis[rank[k]] = k, g[k] = i0[k];
  const bool cached = hjtab::runtime::detail::cached_codec(t->values[s].codec);
  hjt_cache* cache = cached ? t->cache : nullptr;
  if (cached) pthread_mutex_lock(&cache->lock);  // as hjt_value: the shared cache is guarded
  double sum = (1.0 - sw[0]) * hjtab::runtime::detail::node_value(t, cache, s, g);
  for (std::uint32_t i = 0; i < d; ++i) {
    g[axis[i]] = i1[axis[i]];
    sum += (i + 1 < d ? sw[i] - sw[i + 1] : sw[i]) * hjtab::runtime::detail::node_value(t, cache, s, g);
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
    r.a = hjtab::runtime::detail::periodic_cells(f.a, ra.lo, ra.spacing, ra.inv_spacing, ra.n);
  return r;
}

constexpr std::uint32_t kBlock = 64;

// The scan in blocks, axis by axis over a block (structure of arrays: the transform, the cell,
// the fraction and the rank of every axis vectorise; node indices are exact in doubles below
// 2^53), then per point the simplex's d + 1 reads in rank order.
template <typename T, int D>
Best scan(const hjt_controller* c, const Frame& f, const double* cost, const T* values) {
  const double vw = c->options.value_weight, cw = c->options.cost_weight;
  const double slope = c->table->outside_slope;
  const std::uint32_t P = c->cloud.h.point_count;
  const bool obstacles = c->obstacle_count > 0 && f.planar;
  IndexAxis F[D];
  bool any_bounded = false;
  for (int k = 0; k < D; ++k) {
    F[k] = index_axis(f.table[k], c->table->axes[k], c->table->strides[k]);
    any_bounded = any_bounded || !F[k].periodic;
  }
  Best best;
  alignas(64) double x[kBlock], base[kBlock], out2[kBlock];
  alignas(64) double w[D][kBlock], step[D][kBlock], rank[D][kBlock], e[D][kBlock];
  for (std::uint32_t j0 = 0; j0 < P; j0 += kBlock) {
    const std::uint32_t len = P - j0 < kBlock ? P - j0 : kBlock;
    for (std::uint32_t i = 0; i < len; ++i) base[i] = 0.0, out2[i] = 0.0;
    for (int k = 0; k < D; ++k) {
      const IndexAxis& A = F[k];
      const double a = A.a, b = A.b, cc = A.c, n = A.n, top = A.top, h = A.spacing;
      const double last = A.last_cell, stride = static_cast<double>(A.stride);
      const double* e1 = A.e1 + j0;
      const double* e2 = A.e2 + j0;
      for (std::uint32_t i = 0; i < len; ++i) x[i] = a + b * e1[i] + cc * e2[i];
      // Selections between computed values only (no arithmetic under a condition), so the
      // loops if-convert and vectorise.
      if (A.periodic) {
        int rare = 0;
        for (std::uint32_t i = 0; i < len; ++i) {
          double y = x[i] + (x[i] < 0 ? n : 0.0);
          y -= y >= n ? n : 0.0;
          rare += (y >= 0) & (y < n) ? 0 : 1;
          x[i] = y;
        }
        for (std::uint32_t i = 0; rare && i < len; ++i) {  // long horizons, huge states
          if (!(x[i] >= 0 && x[i] < n)) x[i] -= n * std::floor(x[i] / n);
          if (!(x[i] >= 0 && x[i] < n)) x[i] = 0.0;  // the wrap lost all digits
        }
        for (std::uint32_t i = 0; i < len; ++i) {
          const double cell = std::min(static_cast<double>(static_cast<std::int32_t>(x[i])), last);
          const double back = -cell * stride;  // the last cell's upper node is node 0
          w[k][i] = x[i] - cell;
          step[k][i] = cell == last ? back : stride;
          base[i] += cell * stride;
          e[k][i] = 0.0;
        }
      } else {
        for (std::uint32_t i = 0; i < len; ++i) {
          const double xc = std::min(std::max(0.0, x[i]), top);  // NaN -> 0
          const double ek = (x[i] - xc) * h;
          e[k][i] = ek;
          out2[i] += ek * ek;
          const double cell = std::min(static_cast<double>(static_cast<std::int32_t>(xc)), last);
          w[k][i] = xc - cell;
          step[k][i] = stride;
          base[i] += cell * stride;
        }
      }
    }
    // rank[k]: the place of axis k in decreasing order of w (equal fractions: lower axis first).
    for (int k = 0; k < D; ++k)
      for (std::uint32_t i = 0; i < len; ++i) rank[k][i] = 0.0;
    for (int j = 0; j < D; ++j)
      for (int k = j + 1; k < D; ++k)
        for (std::uint32_t i = 0; i < len; ++i) {
          const double later = w[j][i] >= w[k][i] ? 1.0 : 0.0;  // k after j
          rank[k][i] += later;
          rank[j][i] += 1.0 - later;
        }
    for (std::uint32_t i = 0; i < len; ++i) {
      double sw[D], sd[D];
      for (int k = 0; k < D; ++k) {
        const int r = static_cast<int>(rank[k][i]);
        sw[r] = w[k][i], sd[r] = step[k][i];
      }
      double idx = base[i];
      double v = (1.0 - sw[0]) * static_cast<double>(values[static_cast<std::int64_t>(idx)]);
      for (int m = 0; m < D; ++m) {
        idx += sd[m];
        v += (m + 1 < D ? sw[m] - sw[m + 1] : sw[m]) *
             static_cast<double>(values[static_cast<std::int64_t>(idx)]);
      }
      if (any_bounded && out2[i] > 0) {  // rescaled where the squares overflow (beyond ~1e154)
        double ei[D];
        for (int k = 0; k < D; ++k) ei[k] = e[k][i];
        v += slope * (out2[i] <= DBL_MAX ? std::sqrt(out2[i]) : hjtab::runtime::detail::scaled_norm(ei, D));
      }
      const std::uint32_t j = j0 + i;
      double score = cw * cost[j] + vw * v;
      if (obstacles)
        score += hjtab::runtime::detail::penalties(c, f.ox.a + f.ox.b * f.ox.e1[j] + f.ox.c * f.ox.e2[j],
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

namespace hjtab::runtime::detail {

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

}  // namespace hjtab::runtime::detail
