// The cached codecs' values: a tile's decoded nodes through an LRU cache, a cell in one lookup.
#include "codec/tile_cache.h"

#include <cmath>

#include "codec/codec_table.h"

// Defined only by the test-support target (hjtab::runtime_testing, which counts every cache's
// misses for benchmarks); the onboard library keeps no such state and, without it, calls nothing.
extern "C" __attribute__((weak)) void hjt_testing_tile_decoded(void);

namespace hjtab::runtime::detail {

double cached_node(const hjt_table* t, hjt_cache* cache, std::uint32_t situation,
                   const std::uint32_t* g) {
  const ValueArray& va = t->values[situation];
  std::uint64_t b = 0, local = 0;
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const std::uint32_t bk = g[k] / va.block[k];
    b += bk * va.block_stride[k];
    local = local * va.block[k] + (g[k] - bk * va.block[k]);
  }
  return tile_data(t, cache, situation, b)[local];
}

bool tiled_cell(const hjt_table* t, hjt_cache* cache, std::uint32_t situation,
                const std::uint32_t* i0, const std::uint32_t* i1, const double* w, double* value) {
  const ValueArray& va = t->values[situation];
  const std::uint32_t d = t->ndim;
  std::uint64_t b = 0, lo[HJT_MAX_DIMS], hi[HJT_MAX_DIMS], stride = 1;
  std::uint64_t tb0[HJT_MAX_DIMS], tb1[HJT_MAX_DIMS];  // tile-grid offsets of each end, per axis
  bool straddle = false;
  for (std::uint32_t k = d; k-- > 0;) {
    const std::uint64_t m = va.block_magic[k];
    const std::uint32_t b0 =
        m ? static_cast<std::uint32_t>((i0[k] * m) >> 32) : i0[k] / va.block[k];
    const std::uint32_t b1 =
        m ? static_cast<std::uint32_t>((i1[k] * m) >> 32) : i1[k] / va.block[k];
    straddle |= b0 != b1;
    tb0[k] = b0 * va.block_stride[k];
    tb1[k] = b1 * va.block_stride[k];
    b += tb0[k];
    lo[k] = (i0[k] - b0 * va.block[k]) * stride;
    hi[k] = (i1[k] - b1 * va.block[k]) * stride;
    stride *= va.block[k];
  }
  if (straddle) {  // corners in up to 2^d tiles: one lookup each (the last tile is tried first)
    double sum = 0.0;
    for (std::uint32_t c = 0; c < (1u << d); ++c) {
      std::uint64_t tile = 0, index = 0;
      double weight = 1.0;
      for (std::uint32_t k = 0; k < d; ++k) {
        const bool upper = (c >> k) & 1u;
        tile += upper ? tb1[k] : tb0[k];
        index += upper ? hi[k] : lo[k];
        weight *= upper ? w[k] : 1.0 - w[k];
      }
      sum += weight * tile_data(t, cache, situation, tile)[index];
    }
    *value = sum;
    return true;
  }
  const double* v = tile_data(t, cache, situation, b);
  if (d == 3) {  // the common case unrolled: lerp along the last axis, then the others
    const double w0 = w[0], w1 = w[1], w2 = w[2];
    auto lerp = [](double a, double c, double x) { return a + x * (c - a); };
    const std::uint64_t a00 = lo[0] + lo[1], a01 = lo[0] + hi[1], a10 = hi[0] + lo[1],
                        a11 = hi[0] + hi[1];
    const double c00 = lerp(v[a00 + lo[2]], v[a00 + hi[2]], w2),
                 c01 = lerp(v[a01 + lo[2]], v[a01 + hi[2]], w2);
    const double c10 = lerp(v[a10 + lo[2]], v[a10 + hi[2]], w2),
                 c11 = lerp(v[a11 + lo[2]], v[a11 + hi[2]], w2);
    *value = lerp(lerp(c00, c01, w1), lerp(c10, c11, w1), w0);
    return true;
  }
  double sum = 0.0;
  for (std::uint32_t c = 0; c < (1u << d); ++c) {
    std::uint64_t index = 0;
    double weight = 1.0;
    for (std::uint32_t k = 0; k < d; ++k) {
      const bool upper = (c >> k) & 1u;
      index += upper ? hi[k] : lo[k];
      weight *= upper ? w[k] : 1.0 - w[k];
    }
    sum += weight * v[index];
  }
  *value = sum;
  return true;
}

const double* tile_data(const hjt_table* t, hjt_cache* cache, std::uint32_t situation,
                        std::uint64_t b) {
  const ValueArray& va = t->values[situation];
  const std::uint64_t number = cache->tile_base[situation] + b;
  if (const std::uint32_t s1 = cache->slot_of[number]) {
    const std::uint32_t s = s1 - 1;
    if (s != cache->last) cache->last = s, cache->stamps[s] = ++cache->clock;
    ++cache->hits;
    return cache->data + s * cache->slot_values;
  }
  std::uint32_t victim = 0;  // a miss: the least recently used slot
  for (std::uint32_t s = 1; s < cache->slots; ++s)
    if (cache->stamps[s] < cache->stamps[victim]) victim = s;
  if (cache->keys[victim]) cache->slot_of[cache->keys[victim] - 1] = 0;
  std::int64_t str[HJT_MAX_DIMS];
  std::int64_t stride = 1;
  for (std::uint32_t k = t->ndim; k-- > 0;) {
    str[k] = stride;
    stride *= va.block[k];
  }
  double* slot = cache->data + victim * cache->slot_values;
  if (!va.ops->decode_block(t, va, b, cache, slot, str))
    for (std::uint64_t i = 0; i < cache->slot_values; ++i) slot[i] = NAN;  // never on a valid file
  if (hjt_testing_tile_decoded) hjt_testing_tile_decoded();  // a test build's counter
  cache->keys[victim] = number + 1;
  cache->slot_of[number] = victim + 1;
  cache->stamps[victim] = ++cache->clock;
  cache->last = victim;
  ++cache->decodes;
  return slot;
}

}  // namespace hjtab::runtime::detail
