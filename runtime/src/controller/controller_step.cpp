// The AS-MPC step: transform the cloud, score every point, take the argmin. 3-D multilinear
// tables take the fast scan (scan3.cpp); others a templated raw loop or hjt_value per point.
#include <cfloat>
#include <cmath>
#include <cstring>

#include "table/locate.h"
#include "controller/scan_internal.h"
#include "controller/simplex.h"

namespace {

using hjtab::runtime::detail::Best;
using hjtab::runtime::detail::CloudView;
using hjtab::runtime::detail::coordinate_form;
using hjtab::runtime::detail::finite_state;
using hjtab::runtime::detail::Form;
using hjtab::runtime::detail::Frame;
using hjtab::runtime::detail::penalties;
using hjtab::runtime::detail::pose_axis;
using hjtab::runtime::detail::RuntimeAxis;
using hjtab::runtime::detail::transform_point;

struct AxisFast {
  double lo, hi, spacing, inv_spacing, n;
  std::uint32_t last;  // n - 1 (periodic) or n - 2 (cell index limit)
  bool periodic;
  std::uint64_t stride;
};

// Returns half the distance by which x lies outside a non-periodic axis (0 inside).
inline double locate(const AxisFast& a, double x, std::uint64_t& o0, std::uint64_t& o1, double& w) {
  if (a.periodic) {
    const double t = hjtab::runtime::detail::periodic_cells(x, a.lo, a.spacing, a.inv_spacing, a.n);
    std::uint32_t i = static_cast<std::uint32_t>(t);
    if (i > a.last) i = a.last;
    w = t - i;
    o0 = i * a.stride;
    o1 = (i == a.last ? 0 : i + 1) * a.stride;
    return 0.0;
  }
  const double half = hjtab::runtime::detail::outside_half(x, a.lo, a.hi);
  if (x < a.lo) x = a.lo;
  if (x > a.hi) x = a.hi;
  const double t = (x - a.lo) * a.inv_spacing;
  std::uint32_t i = static_cast<std::uint32_t>(t);
  if (i > a.last) i = a.last;
  w = t - i;
  if (w > 1.0) w = 1.0;
  o0 = i * a.stride;
  o1 = o0 + a.stride;
  return half;
}

void fast_axes(const hjt_table* t, AxisFast* f) {
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const RuntimeAxis& a = t->axes[k];
    f[k] = {a.lo,
            a.hi,
            a.spacing,
            a.inv_spacing,
            static_cast<double>(a.n),
            a.periodic ? a.n - 1 : a.n - 2,
            a.periodic,
            t->strides[k]};
  }
}

template <typename T, int D>
inline double multilinear(const T* v, const std::uint64_t* o0, const std::uint64_t* o1,
                          const double* w) {
  // Gather the 2^D corners (bit k = upper on axis k), then lerp axis by axis: 2^D - 1 lerps.
  double c[1 << D];
  for (int i = 0; i < (1 << D); ++i) {
    std::uint64_t idx = 0;
    for (int k = 0; k < D; ++k) idx += ((i >> k) & 1) ? o1[k] : o0[k];
    c[i] = static_cast<double>(v[idx]);
  }
  for (int k = 0; k < D; ++k)
    for (int i = 0; i < (1 << (D - k - 1)); ++i) c[i] = c[2 * i] + w[k] * (c[2 * i + 1] - c[2 * i]);
  return c[0];
}

// The same value as a weighted sum of the corners: no difference of two values that can overflow
// (values near DBL_MAX of both signs), for where the lerps above give inf or NaN.
template <typename T, int D>
double multilinear_weighted(const T* v, const std::uint64_t* o0, const std::uint64_t* o1,
                            const double* w) {
  double sum = 0.0;
  for (int i = 0; i < (1 << D); ++i) {
    std::uint64_t idx = 0;
    double weight = 1.0;
    for (int k = 0; k < D; ++k) {
      const bool up = (i >> k) & 1;
      idx += up ? o1[k] : o0[k];
      weight *= up ? w[k] : 1.0 - w[k];
    }
    sum += weight * static_cast<double>(v[idx]);
  }
  return sum;
}

double node_value(const hjt_table* t, std::uint32_t s, std::uint64_t index) {
  const hjtab::runtime::detail::ValueArray& va = t->values[s];
  return va.codec == HJT_CODEC_RAW_F64
             ? static_cast<const double*>(va.data)[index]
             : static_cast<double>(static_cast<const float*>(va.data)[index]);
}

// V at table coordinates q: situation blend, interpolation option, outside policy.
double value_generic(const hjt_controller* c, const AxisFast* ax, const double* q, bool& outside) {
  const hjt_table* t = c->table;
  const std::uint32_t d = t->ndim;
  std::uint64_t o0[HJT_MAX_DIMS], o1[HJT_MAX_DIMS];
  double w[HJT_MAX_DIMS], half[HJT_MAX_DIMS], qc[HJT_MAX_DIMS];
  outside = false;
  for (std::uint32_t k = 0; k < d; ++k) {
    half[k] = locate(ax[k], q[k], o0[k], o1[k], w[k]);
    outside = outside || half[k] > 0.0;
    qc[k] =
        ax[k].periodic ? q[k] : (q[k] < ax[k].lo ? ax[k].lo : (q[k] > ax[k].hi ? ax[k].hi : q[k]));
  }
  double v = 0.0;
  for (std::uint32_t b = 0; b < c->blend_count; ++b) {
    const std::uint32_t s = c->blend_situation[b];
    double vs;
    if (c->options.interpolation == HJT_INTERP_SIMPLEX) {
      vs = hjtab::runtime::detail::simplex_value(c, s, q);  // simplex.h: d + 1 reads
    } else if (c->raw) {
      double sum = 0.0;
      for (std::uint32_t corner = 0; corner < (1u << d); ++corner) {
        std::uint64_t idx = 0;
        double weight = 1.0;
        for (std::uint32_t k = 0; k < d; ++k) {
          const bool up = (corner >> k) & 1u;
          idx += up ? o1[k] : o0[k];
          weight *= up ? w[k] : 1.0 - w[k];
        }
        sum += weight * node_value(t, s, idx);
      }
      vs = sum;
    } else {
      vs = NAN;  // a failed query must not read as a value (the step refuses non-finite ones)
      hjt_value(t, s, qc, &vs);  // the clamped point: no outside term to take back out
    }
    v += c->blend_weight[b] * vs;
  }
  return outside ? v + t->outside_slope * (2.0 * hjtab::runtime::detail::scaled_norm(half, d)) : v;
}

// One table axis of the hot loop in index units: t_j = a + b e1[j] + c e2[j] is the fractional
// node index of cloud point j.
struct IndexForm {
  double a, b, c;
  const double* e1;
  const double* e2;
  double n, top, spacing;  // top: n - 1 (the last node of a non-periodic axis)
  std::uint64_t stride;
  std::int32_t last_cell;  // n - 2 (non-periodic) or n - 1 (periodic)
  bool periodic;
};

IndexForm index_form(const Form& f, const AxisFast& ax, const RuntimeAxis& ra) {
  IndexForm r;
  r.a = (f.a - ax.lo) * ax.inv_spacing;
  r.b = f.b * ax.inv_spacing;
  r.c = f.c * ax.inv_spacing;
  r.e1 = f.e1;
  r.e2 = f.e2;
  r.n = ax.n;
  r.top = ax.n - 1;
  r.spacing = ra.spacing;
  r.stride = ax.stride;
  r.periodic = ax.periodic;
  r.last_cell = static_cast<std::int32_t>(ax.last);
  if (r.periodic)  // once per step: the base wraps to [0, n), finite for any finite state
    r.a = hjtab::runtime::detail::periodic_cells(f.a, ax.lo, ax.spacing, ax.inv_spacing, ax.n);
  return r;
}

constexpr std::uint32_t kBlock = 64;

// The hot loop for one raw situation with multilinear interpolation, in blocks: the affine
// transform of a block first (vectorisable), then locate + lerp + score per point.
template <typename T, int D>
Best scan_fast(const hjt_controller* c, const Frame& f, const AxisFast* ax, const double* cost,
               const T* values) {
  const double vw = c->options.value_weight, cw = c->options.cost_weight;
  const double slope = c->table->outside_slope;
  const std::uint32_t P = c->cloud.h.point_count;
  const bool obstacles = c->obstacle_count > 0 && f.planar;
  IndexForm F[D];
  for (int k = 0; k < D; ++k) F[k] = index_form(f.table[k], ax[k], c->table->axes[k]);
  Best best;
  double t[D][kBlock];
  for (std::uint32_t j0 = 0; j0 < P; j0 += kBlock) {
    const std::uint32_t len = P - j0 < kBlock ? P - j0 : kBlock;
    for (int k = 0; k < D; ++k) {
      const double a = F[k].a, b = F[k].b, cc = F[k].c;
      const double* e1 = F[k].e1 + j0;
      const double* e2 = F[k].e2 + j0;
      for (std::uint32_t i = 0; i < len; ++i) t[k][i] = a + b * e1[i] + cc * e2[i];
    }
    for (std::uint32_t i = 0; i < len; ++i) {
      std::uint64_t o0[D], o1[D];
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
          o0[k] = static_cast<std::uint64_t>(cell) * F[k].stride;
          o1[k] = cell == F[k].last_cell ? 0 : o0[k] + F[k].stride;
          e[k] = 0.0;
        } else {
          const double xc = x < 0 ? 0 : (x > F[k].top ? F[k].top : x);
          e[k] = (x - xc) * F[k].spacing;
          out2 += e[k] * e[k];
          cell = static_cast<std::int32_t>(xc);
          if (cell > F[k].last_cell) cell = F[k].last_cell;
          w[k] = xc - cell;
          o0[k] = static_cast<std::uint64_t>(cell) * F[k].stride;
          o1[k] = o0[k] + F[k].stride;
        }
      }
      double v = multilinear<T, D>(values, o0, o1, w);
      if (!std::isfinite(v)) v = multilinear_weighted<T, D>(values, o0, o1, w);  // rare
      if (out2 > 0)  // rescaled where the squares overflow (points beyond ~1e154)
        v += slope * (out2 <= DBL_MAX ? std::sqrt(out2) : hjtab::runtime::detail::scaled_norm(e, D));
      const std::uint32_t j = j0 + i;
      double score = cw * cost[j] + vw * v;
      if (obstacles)
        score += penalties(c, f.ox.a + f.ox.b * f.ox.e1[j] + f.ox.c * f.ox.e2[j],
                           f.oy.a + f.oy.b * f.oy.e1[j] + f.oy.c * f.oy.e2[j]);
      if (score < best.value) best.value = score, best.index = j;
    }
  }
  return best;
}

template <typename T>
bool dispatch(const hjt_controller* c, const Frame& f, const AxisFast* ax, const double* cost,
              const T* values, Best& best) {
  switch (c->table_ndim) {
    case 1:
      best = scan_fast<T, 1>(c, f, ax, cost, values);
      return true;
    case 2:
      best = scan_fast<T, 2>(c, f, ax, cost, values);
      return true;
    case 3:
      best = scan_fast<T, 3>(c, f, ax, cost, values);
      return true;
    case 4:
      best = scan_fast<T, 4>(c, f, ax, cost, values);
      return true;
    case 5:
      best = scan_fast<T, 5>(c, f, ax, cost, values);
      return true;
    case 6:  // the AUV's (x, y, psi, u, v, r)
      best = scan_fast<T, 6>(c, f, ax, cost, values);
      return true;
  }
  return false;
}

Best scan_generic(const hjt_controller* c, const Frame& f, const AxisFast* ax, const double* cost) {
  const std::uint32_t P = c->cloud.h.point_count, d = c->table_ndim;
  const bool obstacles = c->obstacle_count > 0 && f.planar;
  Best best;
  for (std::uint32_t j = 0; j < P; ++j) {
    double q[HJT_MAX_DIMS];
    for (std::uint32_t k = 0; k < d; ++k)
      q[k] = f.table[k].a + f.table[k].b * f.table[k].e1[j] + f.table[k].c * f.table[k].e2[j];
    bool outside;
    double score = c->options.cost_weight * cost[j] +
                   c->options.value_weight * value_generic(c, ax, q, outside);
    if (obstacles)
      score += penalties(c, f.ox.a + f.ox.b * f.ox.e1[j] + f.ox.c * f.ox.e2[j],
                         f.oy.a + f.oy.b * f.oy.e1[j] + f.oy.c * f.oy.e2[j]);
    if (score < best.value) best.value = score, best.index = j;
  }
  return best;
}

// The cloud `cloud` transformed to `state`, as affine forms per table axis and planar position.
void make_frame(const hjt_controller* c, std::uint32_t cloud, const double* state, Frame& f) {
  const CloudView& v = c->cloud;
  const bool se2 = v.h.flags == HJT_CLOUD_SE2;
  const double cs = se2 ? std::cos(state[v.h.se2_axes[2]]) : 1.0;
  const double sn = se2 ? std::sin(state[v.h.se2_axes[2]]) : 0.0;
  for (std::uint32_t k = 0; k < c->table_ndim; ++k)
    f.table[k] = coordinate_form(v, cloud, state, c->table_axes[k], cs, sn);
  const int px = pose_axis(v, 0), py = pose_axis(v, 1);
  f.planar = px >= 0 && py >= 0;
  if (f.planar) {
    f.ox = coordinate_form(v, cloud, state, px, cs, sn);
    f.oy = coordinate_form(v, cloud, state, py, cs, sn);
  }
}

}  // namespace

namespace hjtab::runtime::detail {

int asmpc_fast_scores(const hjt_controller* c, const double* state, double* scores) {
  if (!c || !state || !scores || !finite_state(state, c->cloud.h.state_dim)) return kFastNone;
  const std::uint32_t cloud = pick_cloud(c->cloud, state);
  double moved[HJT_MAX_DIMS];
  Frame f;
  make_frame(c, cloud, hjtab::runtime::detail::drifted(c, state, c->cloud.h.horizon, moved), f);
  Best best;
  return fast3_scan(c, cloud, f, best, scores);
}

}  // namespace hjtab::runtime::detail

extern "C" {

hjt_status hjt_asmpc_step(const hjt_controller* c, const double* state, hjt_asmpc_out* out) {
  if (!c || !state || !out) return HJT_ERR_ARGUMENT;
  const CloudView& v = c->cloud;
  const std::uint32_t n = v.h.state_dim;
  if (!finite_state(state, n)) return HJT_ERR_ARGUMENT;
  const std::uint32_t cloud = hjtab::runtime::detail::pick_cloud(v, state);
  double moved[HJT_MAX_DIMS];
  const double* base = hjtab::runtime::detail::drifted(c, state, v.h.horizon, moved);  // the current's share
  Frame f;
  make_frame(c, cloud, base, f);
  const int px = pose_axis(v, 0), py = pose_axis(v, 1);
  AxisFast ax[HJT_MAX_DIMS];
  fast_axes(c->table, ax);
  const double* cost = v.cost(cloud);
  Best best;
  const bool fast =
      hjtab::runtime::detail::fast3_scan(c, cloud, f, best, nullptr) != hjtab::runtime::detail::kFastNone;
  bool done = fast;
  if (!done && c->raw && c->blend_count == 1 &&
      c->options.interpolation == HJT_INTERP_MULTILINEAR) {
    const hjtab::runtime::detail::ValueArray& va = c->table->values[c->blend_situation[0]];
    done = va.codec == HJT_CODEC_RAW_F64
               ? dispatch(c, f, ax, cost, static_cast<const double*>(va.data), best)
               : dispatch(c, f, ax, cost, static_cast<const float*>(va.data), best);
  }
  if (!done) done = hjtab::runtime::detail::simplex_scan(c, f, cost, best);  // raw tables, simplex
  if (!done) best = scan_generic(c, f, ax, cost);

  // Describe the chosen point (recomputed once, so the loop above keeps nothing but the argmin).
  const std::uint32_t j = best.index;
  double p[HJT_MAX_DIMS], predicted[HJT_MAX_DIMS] = {};
  for (std::uint32_t k = 0; k < n; ++k) p[k] = v.endpoints(cloud, k)[j];
  transform_point(v, base, p, predicted);
  double q[HJT_MAX_DIMS];
  for (std::uint32_t k = 0; k < c->table_ndim; ++k) q[k] = predicted[c->table_axes[k]];
  bool outside = best.outside;
  const double table_value = fast ? best.table_value : value_generic(c, ax, q, outside);
  // A state so far off the grid that no point scores finitely: refused, out left untouched.
  if (!std::isfinite(best.value) || !std::isfinite(table_value) || !finite_state(predicted, n))
    return HJT_ERR_ARGUMENT;
  std::memcpy(out->predicted, predicted, sizeof predicted);
  std::memcpy(out->start, state, n * sizeof(double));
  out->table_value = table_value;
  out->running_cost = cost[j];
  out->penalty = f.planar ? penalties(c, out->predicted[px], out->predicted[py]) : 0.0;
  out->value = best.value;
  out->point = j;
  out->cloud = cloud;
  out->control_dim = v.h.control_dim;
  out->segment_count = v.h.segment_count;
  const std::uint32_t* seq = v.sequence(cloud) + std::uint64_t{j} * v.h.segment_count;
  std::memset(out->controls, 0, sizeof out->controls);
  std::memset(out->control, 0, sizeof out->control);
  for (std::uint32_t s = 0; s < v.h.segment_count; ++s)
    for (std::uint32_t m = 0; m < v.h.control_dim; ++m)
      out->controls[s * v.h.control_dim + m] =
          v.alphabet[std::uint64_t{seq[s]} * v.h.control_dim + m];
  for (std::uint32_t m = 0; m < v.h.control_dim; ++m) out->control[m] = out->controls[m];
  out->status = outside ? HJT_OUTSIDE : HJT_OK;
  return out->status;
}

hjt_status hjt_controller_value(const hjt_controller* c, const double* state, double* value) {
  if (!c || !state || !value || !finite_state(state, c->cloud.h.state_dim)) return HJT_ERR_ARGUMENT;
  AxisFast ax[HJT_MAX_DIMS];
  fast_axes(c->table, ax);
  double q[HJT_MAX_DIMS];
  for (std::uint32_t k = 0; k < c->table_ndim; ++k) q[k] = state[c->table_axes[k]];
  bool outside = false;
  const double v = value_generic(c, ax, q, outside);
  if (!std::isfinite(v)) return HJT_ERR_ARGUMENT;  // so far off the grid that V overflows
  *value = v;
  return outside ? HJT_OUTSIDE : HJT_OK;
}

hjt_status hjt_controller_attainable(const hjt_controller* c, const double* state, double* out, uint64_t capacity) {
  if (!c || !state || !out) return HJT_ERR_ARGUMENT;
  const CloudView& v = c->cloud;
  const std::uint32_t n = v.h.state_dim;
  if (!finite_state(state, n) || capacity < std::uint64_t{v.h.point_count} * n) return HJT_ERR_ARGUMENT;
  const std::uint32_t cloud = hjtab::runtime::detail::pick_cloud(v, state);
  double p[HJT_MAX_DIMS], moved[HJT_MAX_DIMS];
  const double* base = hjtab::runtime::detail::drifted(c, state, v.h.horizon, moved);
  for (std::uint32_t j = 0; j < v.h.point_count; ++j) {
    for (std::uint32_t k = 0; k < n; ++k) p[k] = v.endpoints(cloud, k)[j];
    transform_point(v, base, p, out + std::uint64_t{j} * n);
  }
  return HJT_OK;
}

}  // extern "C"
