// CLOUD section parsing: every size, index and number is checked once, before any step reads it.
#include <cmath>
#include <cstring>

#include "controller/cloud_internal.h"

namespace hjtab::runtime::detail {

namespace {
bool all_finite(const double* p, std::uint64_t n) {
  for (std::uint64_t i = 0; i < n; ++i)
    if (!std::isfinite(p[i])) return false;
  return true;
}
}  // namespace

hjt_status parse_cloud(const hjt_table* t, std::uint32_t index, CloudView* v) {
  if (!t || !v) return HJT_ERR_ARGUMENT;
  std::uint32_t seen = 0;
  hjt_section_view s{};
  bool found = false;
  for (std::uint32_t i = 0; i < hjt_section_count(t); ++i) {
    if (hjt_section(t, i, &s) != HJT_OK) return HJT_ERR_LAYOUT;
    if (s.type == HJT_SECTION_CLOUD && seen++ == index) {
      found = true;
      break;
    }
  }
  if (!found) return HJT_ERR_MISSING;
  if (s.codec != HJT_CODEC_NONE) return HJT_ERR_CODEC;
  const auto* p = static_cast<const unsigned char*>(s.data);
  if (s.length < sizeof(hjt_cloud_header)) return HJT_ERR_LAYOUT;
  std::memset(v, 0, sizeof *v);
  hjt_cloud_header& h = v->h;
  std::memcpy(&h, p, sizeof h);
  if (h.state_dim < 1 || h.state_dim > HJT_MAX_DIMS || h.control_dim < 1 ||
      h.control_dim > HJT_CLOUD_MAX_CONTROLS || h.point_count < 1 || h.point_count > (1u << 26) ||
      h.segment_count < 1 || h.segment_count > HJT_CLOUD_MAX_SEGMENTS || h.alphabet_size < 1 ||
      h.alphabet_size > (1u << 20) || h.ras_steps > 1024 || h.family_dim > HJT_CLOUD_MAX_FAMILY)
    return HJT_ERR_LAYOUT;
  if (h.reserved != 0)
    return HJT_ERR_LAYOUT;  // reserved: 0 (a later version may give it a meaning)
  // One drift for all situations or one per situation of this table.
  if (h.drift_count > 1 && h.drift_count != t->situation_count) return HJT_ERR_LAYOUT;
  if (!(std::isfinite(h.horizon) && h.horizon > 0) || !all_finite(h.reference, HJT_MAX_DIMS))
    return HJT_ERR_LAYOUT;
  if (h.flags == HJT_CLOUD_SE2) {
    for (int k = 0; k < 3; ++k)
      if (h.se2_axes[k] < 0 || h.se2_axes[k] >= static_cast<int>(h.state_dim))
        return HJT_ERR_LAYOUT;
    if (h.se2_axes[0] == h.se2_axes[1] || h.se2_axes[0] == h.se2_axes[2] ||
        h.se2_axes[1] == h.se2_axes[2])
      return HJT_ERR_LAYOUT;
  } else if (h.flags != HJT_CLOUD_TRANSLATE) {
    return HJT_ERR_LAYOUT;
  }
  std::uint64_t off = sizeof h;
  std::uint64_t count = 1;
  if (s.length < off + std::uint64_t{h.family_dim} * sizeof(hjt_cloud_family_axis))
    return HJT_ERR_LAYOUT;
  for (std::uint32_t k = 0; k < h.family_dim; ++k) {
    hjt_cloud_family_axis& a = v->family[k];
    std::memcpy(&a, p + off, sizeof a);
    off += sizeof a;
    if (a.state_index >= h.state_dim || a.n < 1 || a.n > 4096 || !std::isfinite(a.lo) ||
        !std::isfinite(a.hi) || (a.n > 1 && !(a.lo < a.hi)))
      return HJT_ERR_LAYOUT;
    if (h.flags == HJT_CLOUD_SE2)
      for (int q = 0; q < 3; ++q)
        if (static_cast<int>(a.state_index) == h.se2_axes[q]) return HJT_ERR_LAYOUT;
    count *= a.n;
  }
  if (count != h.cloud_count || count > (1u << 20)) return HJT_ERR_LAYOUT;
  for (std::uint32_t k = h.family_dim; k-- > 0;)
    v->family_stride[k] = k + 1 == h.family_dim ? 1 : v->family_stride[k + 1] * v->family[k + 1].n;
  const std::uint64_t alphabet_bytes = std::uint64_t{h.alphabet_size} * h.control_dim * 8;
  v->alphabet = reinterpret_cast<const double*>(p + off);
  off += alphabet_bytes;
  const std::uint64_t P = h.point_count;
  v->cost_offset = P * h.state_dim * 8;
  v->sequence_offset = v->cost_offset + P * 8;
  const std::uint64_t seq_bytes = (P * h.segment_count * 4 + 7) / 8 * 8;
  v->path_offset = v->sequence_offset + seq_bytes;
  v->cloud_bytes = v->path_offset + std::uint64_t{h.alphabet_size} * h.ras_steps * h.state_dim * 8;
  // The bounds above keep every product under 2^57; the total is still computed without wrapping.
  std::uint64_t clouds_bytes = 0;
  const std::uint64_t drift_bytes = std::uint64_t{h.drift_count} * h.state_dim * 8;
  if (__builtin_mul_overflow(v->cloud_bytes, std::uint64_t{h.cloud_count}, &clouds_bytes) ||
      clouds_bytes > s.length || s.length - clouds_bytes < off ||
      s.length - clouds_bytes - off != drift_bytes)
    return HJT_ERR_LAYOUT;
  v->clouds = p + off;
  v->drift = h.drift_count ? reinterpret_cast<const double*>(p + off + clouds_bytes) : nullptr;
  if (!all_finite(v->drift, drift_bytes / 8)) return HJT_ERR_LAYOUT;
  for (std::uint32_t d = 0; d < h.drift_count; ++d)
    if (!drift_allowed(*v, v->drift + std::uint64_t{d} * h.state_dim)) return HJT_ERR_LAYOUT;
  if (!all_finite(v->alphabet, alphabet_bytes / 8)) return HJT_ERR_LAYOUT;
  for (std::uint32_t c = 0; c < h.cloud_count; ++c) {
    if (!all_finite(v->endpoints(c, 0), P * (h.state_dim + 1))) return HJT_ERR_LAYOUT;
    const std::uint32_t* q = v->sequence(c);
    for (std::uint64_t i = 0; i < P * h.segment_count; ++i)
      if (q[i] >= h.alphabet_size) return HJT_ERR_LAYOUT;
    if (h.ras_steps > 0 &&
        !all_finite(v->path(c, 0, 1), std::uint64_t{h.alphabet_size} * h.ras_steps * h.state_dim))
      return HJT_ERR_LAYOUT;
  }
  return HJT_OK;
}

bool drift_allowed(const CloudView& v, const double* drift) {
  // A drift moves positions only: the SE(2) heading and the family (body) coordinates pick the
  // cloud and rotate it, so they must not move with the current.
  if (v.h.flags == HJT_CLOUD_SE2 && drift[v.h.se2_axes[2]] != 0.0) return false;
  for (std::uint32_t k = 0; k < v.h.family_dim; ++k)
    if (drift[v.family[k].state_index] != 0.0) return false;
  return true;
}

std::uint32_t pick_cloud(const CloudView& v, const double* state) {
  std::uint32_t c = 0;
  for (std::uint32_t k = 0; k < v.h.family_dim; ++k) {
    const hjt_cloud_family_axis& a = v.family[k];
    std::uint32_t i = 0;
    if (a.n > 1) {
      const double t = (state[a.state_index] - a.lo) / (a.hi - a.lo) * (a.n - 1);
      // NaN and values below the axis pick node 0, values above the last node.
      i = t > 0 ? (t >= a.n - 1 ? a.n - 1 : static_cast<std::uint32_t>(t + 0.5)) : 0;
      if (i > a.n - 1) i = a.n - 1;
    }
    c += i * v.family_stride[k];
  }
  return c;
}

}  // namespace hjtab::runtime::detail
