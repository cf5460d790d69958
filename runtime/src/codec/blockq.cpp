// The BLOCKQ decoder's row: bit-packed quantised blocks, read node by node (no cache).
#include <cmath>
#include <cstring>

#include "codec/blocks.h"
#include "codec/codec_table.h"

namespace hjtab::runtime::detail {
namespace {

const char* check_blockq(const hjt_table* t, ValueArray& va, std::uint64_t*) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  hjt_blockq_header h;
  if (va.length < sizeof h + 8) return "payload shorter than its header";
  std::memcpy(&h, p, sizeof h);
  if (h.reserved[0] != 0 || h.reserved[1] != 0) return "hjt_blockq_header.reserved is not 0";
  if (const char* e = parse_blocks(t, va, h.ndim, h.block_count, h.block)) return e;
  if (!(std::isfinite(h.step) && h.step > 0)) return "step not finite and > 0";
  va.step = h.step;
  const std::uint64_t first = sizeof h + va.block_count * 4;  // block_count < 2^32
  if (va.length < first + 8) return "payload shorter than its block index";
  std::uint32_t ext[HJT_MAX_DIMS], origin[HJT_MAX_DIMS];
  for (std::uint64_t b = 0; b < va.block_count; ++b) {
    const std::uint64_t o = read_u32(p + sizeof h + b * 4);
    if (o < first || o + 5 > va.length - 8) return "block offset outside the payload";
    const std::uint32_t bits = p[o + 4];
    if (bits > 56 && bits != HJT_BLOCKQ_RAW_BITS) return "block bit width above 56";
    block_box(t, va, b, origin, ext);
    std::uint64_t nodes = 1;
    for (std::uint32_t k = 0; k < t->ndim; ++k) nodes *= ext[k];  // <= block_values <= 2^24
    if (o + 5 + (nodes * bits + 7) / 8 > va.length - 8) return "block data runs past the payload";
    // Values must be finite, as the C++ reader requires: base + step * (2^bits - 1) bounds them.
    if (bits == HJT_BLOCKQ_RAW_BITS) {
      if (!all_finite(p + o + 5, nodes)) return "block holds a value that is not finite";
      continue;
    }
    float base;
    std::memcpy(&base, p + o, sizeof base);
    const double top = static_cast<double>(base) + h.step * std::ldexp(1.0, static_cast<int>(bits));
    if (!std::isfinite(base) || !std::isfinite(top))
      return "block decodes to values that are not finite";
  }
  return nullptr;
}

double blockq_value(const hjt_table* t, const ValueArray& va, const std::uint32_t* g) {
  std::uint64_t b = 0, local = 0;
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const std::uint32_t bk = g[k] / va.block[k];
    b += bk * va.block_stride[k];
  }
  const auto* p = static_cast<const unsigned char*>(va.data);
  const std::uint32_t o = read_u32(p + sizeof(hjt_blockq_header) + b * 4);
  // Local row-major index inside the (possibly clipped) block.
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const std::uint32_t org = g[k] / va.block[k] * va.block[k];
    const std::uint32_t left = t->axes[k].n - org;
    const std::uint32_t ext = left < va.block[k] ? left : va.block[k];
    local = local * ext + (g[k] - org);
  }
  float base;
  std::memcpy(&base, p + o, sizeof base);
  const std::uint32_t bits = p[o + 4];
  const unsigned char* data = p + o + 5;
  if (bits == HJT_BLOCKQ_RAW_BITS) {
    double v;
    std::memcpy(&v, data + local * 8, sizeof v);
    return v;
  }
  if (bits == 0) return static_cast<double>(base);
  const std::uint64_t bit = local * bits;
  std::uint64_t word;
  std::memcpy(&word, data + bit / 8,
              sizeof word);  // the payload's 8-byte tail pad keeps this inside
  const std::uint64_t q = (word >> (bit % 8)) & ((std::uint64_t{1} << bits) - 1);
  return static_cast<double>(base) + va.step * static_cast<double>(q);
}

double blockq_node(const hjt_table* t, hjt_cache*, std::uint32_t situation, const std::uint32_t* g) {
  return blockq_value(t, t->values[situation], g);
}

hjt_status blockq_all(const hjt_table* t, const ValueArray& va, double* out) {
  std::uint32_t g[HJT_MAX_DIMS] = {};
  for (std::uint64_t i = 0; i < t->node_count; ++i) {
    out[i] = blockq_value(t, va, g);
    for (std::uint32_t k = t->ndim; k-- > 0;)
      if (++g[k] < t->axes[k].n)
        break;
      else
        g[k] = 0;
  }
  return HJT_OK;
}

}  // namespace

const CodecOps kCodecBlockq = {.id = HJT_CODEC_BLOCKQ, .name = "blockq", .compressed = true,
                               .decodes = true, .cached = false, .patch = true,
                               .check = check_blockq, .load = nullptr, .decode_all = blockq_all,
                               .node = blockq_node, .cell = nullptr, .decode_block = nullptr};

}  // namespace hjtab::runtime::detail
