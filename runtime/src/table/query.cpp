// Accessors and the value query: multilinear interpolation with periodic wrap and the outside policy.
#include <pthread.h>

#include <cmath>
#include <cstring>

#include "table/locate.h"
#include "codec/codec_table.h"
#include "table/table_internal.h"

namespace {

using hjtab::runtime::detail::RuntimeAxis;

// Cell of x on one axis: lower node index i0, upper i1 (wrapped), weight w of the upper node.
// Returns half the distance by which x lies outside a non-periodic axis (0 inside).
inline double locate_axis(const RuntimeAxis& a, double x, std::uint32_t& i0, std::uint32_t& i1,
                          double& w) {
  if (a.periodic) {
    const double t = hjtab::runtime::detail::periodic_cells(x, a.lo, a.spacing, a.inv_spacing, a.n);
    i0 = static_cast<std::uint32_t>(t);
    if (i0 > a.n - 1) i0 = a.n - 1;
    w = t - i0;
    i1 = i0 + 1 == a.n ? 0 : i0 + 1;
    return 0.0;
  }
  const double half = hjtab::runtime::detail::outside_half(x, a.lo, a.hi);
  if (x < a.lo) x = a.lo;
  if (x > a.hi) x = a.hi;
  const double t = (x - a.lo) * a.inv_spacing;
  std::uint32_t i = static_cast<std::uint32_t>(t);
  if (i > a.n - 2) i = a.n - 2;
  i0 = i;
  i1 = i + 1;
  w = t - i;
  if (w > 1.0) w = 1.0;  // x == hi with rounding
  return half;
}

template <typename T>
double blend(const T* v, const std::uint64_t* lo, const std::uint64_t* hi, const double* w, std::uint32_t ndim) {
  double sum = 0.0;
  const std::uint32_t corners = 1u << ndim;
  for (std::uint32_t c = 0; c < corners; ++c) {
    std::uint64_t index = 0;
    double weight = 1.0;
    for (std::uint32_t k = 0; k < ndim; ++k) {
      const bool upper = (c >> k) & 1u;
      index += upper ? hi[k] : lo[k];
      weight *= upper ? w[k] : 1.0 - w[k];
    }
    sum += weight * static_cast<double>(v[index]);
  }
  return sum;
}

}  // namespace

extern "C" {


uint32_t hjt_ndim(const hjt_table* t) { return t ? t->ndim : 0; }

hjt_status hjt_axis(const hjt_table* t, uint32_t axis, hjt_axis_info* info) {
  if (!t || !info || axis >= t->ndim) return HJT_ERR_ARGUMENT;
  const RuntimeAxis& a = t->axes[axis];
  *info = {a.name, a.unit, a.lo, a.hi, a.spacing, a.n, a.periodic ? 1 : 0};
  return HJT_OK;
}

double hjt_outside_slope(const hjt_table* t) { return t ? t->outside_slope : 0.0; }
uint32_t hjt_situation_count(const hjt_table* t) { return t ? t->situation_count : 0; }
uint32_t hjt_param_count(const hjt_table* t) { return t ? t->param_count : 0; }

const char* hjt_param_name(const hjt_table* t, uint32_t param) {
  return t && param < t->param_count ? t->param_names[param] : nullptr;
}

hjt_status hjt_situation_params(const hjt_table* t, uint32_t situation, double* params) {
  if (!t || situation >= t->situation_count || (t->param_count > 0 && !params)) return HJT_ERR_ARGUMENT;
  if (t->param_count > 0)  // memcpy with a null pointer is undefined even for 0 bytes
    std::memcpy(params, t->params + std::size_t{situation} * t->param_count, t->param_count * sizeof(double));
  return HJT_OK;
}

const char* hjt_metadata(const hjt_table* t, size_t* length) {
  if (!t) return nullptr;
  if (length) *length = t->metadata_length;
  return t->metadata;
}

uint32_t hjt_section_count(const hjt_table* t) { return t ? t->section_count : 0; }

hjt_status hjt_section(const hjt_table* t, uint32_t index, hjt_section_view* view) {
  if (!t || !view || index >= t->section_count) return HJT_ERR_ARGUMENT;
  const hjt_section_entry& s = t->sections[index];
  *view = {s.type, s.codec, s.situation, t->base + s.offset, s.length, s.decoded_length};
  return HJT_OK;
}

}  // extern "C"

namespace {

// Value through the codec: the 2^d corners one by one (TILED via `cache`), TT without decompression.
// Kept out of line so the raw path of value_impl stays as small as before compression existed.
__attribute__((noinline)) double compressed_blend(const hjt_table* t, hjt_cache* cache, std::uint32_t situation, const std::uint32_t* i0,
                        const std::uint32_t* i1, const double* w) {
  const hjtab::runtime::detail::ValueArray& va = t->values[situation];
  if (va.ops->cell) return va.ops->cell(t, va, i0, i1, w);  // TT: no decompression
  const std::uint32_t corners = 1u << t->ndim;
  if (va.ops->cached) {  // one cache lookup per tile the cell touches
    double v;
    // Its lerps a + w (c - a) overflow where c - a does (values near DBL_MAX of both signs:
    // 0 * inf at a node): then the weighted corners below, as the raw path sums them.
    if (hjtab::runtime::detail::tiled_cell(t, cache, situation, i0, i1, w, &v) && std::isfinite(v)) return v;
  }
  double sum = 0.0;
  std::uint32_t g[HJT_MAX_DIMS];
  for (std::uint32_t c = 0; c < corners; ++c) {
    double weight = 1.0;
    for (std::uint32_t k = 0; k < t->ndim; ++k) {
      const bool upper = (c >> k) & 1u;
      g[k] = upper ? i1[k] : i0[k];
      weight *= upper ? w[k] : 1.0 - w[k];
    }
    sum += weight * hjtab::runtime::detail::node_value(t, cache, situation, g);
  }
  return sum;
}

hjt_status value_impl(const hjt_table* t, hjt_cache* cache, uint32_t situation, const double* x, double* value) {
  if (!t || !x || !value || situation >= t->situation_count) return HJT_ERR_ARGUMENT;
  std::uint64_t lo[HJT_MAX_DIMS], hi[HJT_MAX_DIMS];
  std::uint32_t l0[HJT_MAX_DIMS], l1[HJT_MAX_DIMS];
  double w[HJT_MAX_DIMS];
  double half[HJT_MAX_DIMS];
  bool outside = false;
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    if (!std::isfinite(x[k])) return HJT_ERR_ARGUMENT;
    half[k] = locate_axis(t->axes[k], x[k], l0[k], l1[k], w[k]);
    outside = outside || half[k] > 0.0;
    lo[k] = l0[k] * t->strides[k];
    hi[k] = l1[k] * t->strides[k];
  }
  const hjtab::runtime::detail::ValueArray& va = t->values[situation];
  double v;
  if (va.codec == HJT_CODEC_RAW_F64) {
    v = blend(static_cast<const double*>(va.data), lo, hi, w, t->ndim);
  } else if (va.codec == HJT_CODEC_RAW_F32) {
    v = blend(static_cast<const float*>(va.data), lo, hi, w, t->ndim);
  } else if (!va.ops) {  // never on an opened table (every situation has a VALUES codec)
    return HJT_ERR_CODEC;
  } else if (va.ops->cached) {  // TILED, ZFP with HJTAB_RUNTIME_ZFP
    if (cache) {
      if (cache->table != t) return HJT_ERR_ARGUMENT;
      v = compressed_blend(t, cache, situation, l0, l1, w);
    } else {
      // Blocks (never spins) while another thread decodes into the shared cache; priority
      // inheritance bounds a real-time caller's wait by the holder's one cell (cache.cpp).
      pthread_mutex_lock(&t->cache->lock);
      v = compressed_blend(t, t->cache, situation, l0, l1, w);
      pthread_mutex_unlock(&t->cache->lock);
    }
  } else if (va.ops->decodes) {  // BLOCKQ, TT
    v = compressed_blend(t, nullptr, situation, l0, l1, w);
  } else {
    return HJT_ERR_CODEC;
  }
  // Finite nodes blend finitely (open checks raw values), so only a hostile compressed payload
  // (e.g. a TILED step near DBL_MAX) lands here: refused rather than served.
  if (!std::isfinite(v)) return HJT_ERR_LAYOUT;
  if (outside) {
    const double r = v + t->outside_slope * (2.0 * hjtab::runtime::detail::scaled_norm(half, t->ndim));
    if (!std::isfinite(r) && std::isfinite(v)) return HJT_ERR_ARGUMENT;  // too far: overflows
    *value = r;
    return HJT_OUTSIDE;
  }
  *value = v;
  return HJT_OK;
}

}  // namespace

extern "C" {

hjt_status hjt_value(const hjt_table* t, uint32_t situation, const double* x, double* value) {
  return value_impl(t, nullptr, situation, x, value);
}

hjt_status hjt_value_cached(const hjt_table* t, hjt_cache* cache, uint32_t situation, const double* x, double* value) {
  if (!cache) return HJT_ERR_ARGUMENT;
  return value_impl(t, cache, situation, x, value);
}

uint64_t hjt_node_count(const hjt_table* t) { return t ? t->node_count : 0; }

hjt_status hjt_decode_values(const hjt_table* t, uint32_t situation, double* out, uint64_t count) {
  if (!t || !out || situation >= t->situation_count || count != t->node_count) return HJT_ERR_ARGUMENT;
  const hjt_status st = hjtab::runtime::detail::decode_all(t, t->values[situation], out);
  if (st != HJT_OK) return st;
  for (std::uint64_t i = 0; i < count; ++i)  // as hjt_value: a non-finite decode is refused
    if (!std::isfinite(out[i])) return HJT_ERR_LAYOUT;
  return HJT_OK;
}

hjt_status hjt_decode_payload(uint32_t codec, const void* payload, uint64_t length, uint32_t ndim,
                              const uint32_t* shape, double* out) {
  if (!payload || !shape || !out || ndim < 1 || ndim > HJT_MAX_DIMS) return HJT_ERR_ARGUMENT;
  hjt_table t{};  // just the shape: the decoders read nothing else
  t.ndim = ndim;
  t.node_count = 1;
  for (std::uint32_t k = ndim; k-- > 0;) {
    if (shape[k] < 1) return HJT_ERR_ARGUMENT;
    t.axes[k].n = shape[k];
    t.strides[k] = t.node_count;
    t.node_count *= shape[k];
  }
  hjtab::runtime::detail::ValueArray va{};
  va.data = payload;
  va.codec = codec;
  va.ops = hjtab::runtime::detail::codec_ops(codec);
  va.length = length;
  if (codec != HJT_CODEC_RAW_F64 && codec != HJT_CODEC_RAW_F32 && hjtab::runtime::detail::parse_compressed(&t, va))
    return HJT_ERR_LAYOUT;
  const hjt_status st = hjtab::runtime::detail::decode_all(&t, va, out);
  hjtab::runtime::detail::free_compressed(va);
  return st;
}

}  // extern "C"
