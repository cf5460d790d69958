// The TT decoder's row: tensor-train cores, a cell interpolated without decompression.
#include <cmath>
#include <cstring>

#include "codec/blocks.h"
#include "codec/codec_table.h"

namespace hjtab::runtime::detail {
namespace {

const char* check_tt(const hjt_table* t, ValueArray& va, std::uint64_t*) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  hjt_tt_header h;
  if (va.length < sizeof h) return "payload shorter than its header";
  std::memcpy(&h, p, sizeof h);
  if (h.reserved != 0 || h.reserved2 != 0) return "hjt_tt_header.reserved is not 0";
  if (h.ndim != t->ndim) return "header ndim differs from the grid";
  if (!tail_zero(h.rank, h.ndim + 1, HJT_MAX_DIMS + 1)) return "rank beyond ndim is not 0";
  if (h.rank[0] != 1 || h.rank[h.ndim] != 1) return "boundary ranks are not 1";
  std::uint64_t off = sizeof h;
  for (std::uint32_t k = 0; k <= h.ndim; ++k) {
    if (h.rank[k] < 1 || h.rank[k] > HJT_TT_MAX_RANK) return "rank outside 1..HJT_TT_MAX_RANK";
    va.rank[k] = h.rank[k];
  }
  for (std::uint32_t k = 0; k < h.ndim; ++k) {
    va.cores[k] = p + off;
    std::uint64_t core = 0;
    if (!mul(std::uint64_t{t->axes[k].n} * h.rank[k], std::uint64_t{h.rank[k + 1]} * 8, core) ||
        core > va.length - off)
      return "payload length differs from the cores' size";
    off += core;
  }
  if (off != va.length) return "payload length differs from the cores' size";
  if (!all_finite(p + sizeof h, (va.length - sizeof h) / 8))
    return "a core holds a value that is not finite";
  // |V| <= prod_k max_i (largest column sum of |G_k[i]|), also for interpolated values (convex
  // combinations) and every partial product: that bound must stay far below DBL_MAX.
  double log2_bound = 0.0;
  for (std::uint32_t k = 0; k < h.ndim; ++k) {
    double worst = 0.0;
    const std::uint32_t ra = h.rank[k], rb = h.rank[k + 1];
    for (std::uint32_t i = 0; i < t->axes[k].n; ++i)
      for (std::uint32_t b = 0; b < rb; ++b) {
        double sum = 0.0;  // scaled by 2^-16: 256 terms of at most DBL_MAX cannot overflow
        for (std::uint32_t a = 0; a < ra; ++a) {
          double g;
          std::memcpy(&g, va.cores[k] + ((std::uint64_t{i} * ra + a) * rb + b) * 8, sizeof g);
          sum += std::fabs(g) * 0x1p-16;
        }
        if (sum > worst) worst = sum;
      }
    if (worst == 0.0) return nullptr;  // every value is 0
    log2_bound += std::log2(worst) + 16;
  }
  if (log2_bound > 1000) return "the cores' product can overflow float64 (bound above 2^1000)";
  return nullptr;
}

double tt_node(const hjt_table* t, hjt_cache*, std::uint32_t situation, const std::uint32_t* g) {
  const double w[HJT_MAX_DIMS] = {};
  return tt_interpolate(t, t->values[situation], g, g, w);
}

hjt_status tt_all(const hjt_table* t, const ValueArray& va, double* out) {
  std::uint32_t g[HJT_MAX_DIMS] = {};
  const double zero[HJT_MAX_DIMS] = {};
  for (std::uint64_t i = 0; i < t->node_count; ++i) {
    out[i] = tt_interpolate(t, va, g, g, zero);
    for (std::uint32_t k = t->ndim; k-- > 0;)
      if (++g[k] < t->axes[k].n)
        break;
      else
        g[k] = 0;
  }
  return HJT_OK;
}

}  // namespace

double tt_interpolate(const hjt_table* t, const ValueArray& va, const std::uint32_t* i0,
                      const std::uint32_t* i1, const double* w) {
  double x[HJT_TT_MAX_RANK], y[HJT_TT_MAX_RANK];
  x[0] = 1.0;
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const std::uint32_t ra = va.rank[k], rb = va.rank[k + 1];
    const auto* g0 = reinterpret_cast<const double*>(va.cores[k]) + std::uint64_t{i0[k]} * ra * rb;
    const auto* g1 = reinterpret_cast<const double*>(va.cores[k]) + std::uint64_t{i1[k]} * ra * rb;
    const double wk = w[k], vk = 1.0 - w[k];
    for (std::uint32_t b = 0; b < rb; ++b) y[b] = 0.0;
    for (std::uint32_t a = 0; a < ra; ++a) {
      const double xa0 = x[a] * vk, xa1 = x[a] * wk;
      const double* r0 = g0 + std::uint64_t{a} * rb;
      const double* r1 = g1 + std::uint64_t{a} * rb;
      for (std::uint32_t b = 0; b < rb; ++b) y[b] += xa0 * r0[b] + xa1 * r1[b];
    }
    for (std::uint32_t b = 0; b < rb; ++b) x[b] = y[b];
  }
  return x[0];
}

const CodecOps kCodecTt = {.id = HJT_CODEC_TT, .name = "tt", .compressed = true, .decodes = true,
                           .cached = false, .patch = true, .check = check_tt, .load = nullptr,
                           .decode_all = tt_all, .node = tt_node, .cell = tt_interpolate,
                           .decode_block = nullptr};

}  // namespace hjtab::runtime::detail
