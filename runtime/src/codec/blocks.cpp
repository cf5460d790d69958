// What the blocked decoders (TILED, BLOCKQ, ZFP) share (blocks.h).
#include "codec/blocks.h"

#include <cmath>

namespace hjtab::runtime::detail {

bool tail_zero(const std::uint32_t* a, std::uint32_t from, std::uint32_t size) {
  for (std::uint32_t k = from; k < size; ++k)
    if (a[k] != 0) return false;
  return true;
}

const char* parse_blocks(const hjt_table* t, ValueArray& va, std::uint32_t ndim,
                         std::uint32_t count, const std::uint32_t* block) {
  if (ndim != t->ndim) return "header ndim differs from the grid";
  if (!tail_zero(block, ndim, HJT_MAX_DIMS)) return "block edge of an axis beyond ndim is not 0";
  std::uint64_t n = 1, vals = 1;
  for (std::uint32_t k = 0; k < ndim; ++k) {
    if (block[k] < 1 || block[k] > t->axes[k].n) return "block edge outside 1..n of its axis";
    va.block[k] = block[k];
    va.block_grid[k] = (t->axes[k].n + block[k] - 1) / block[k];
    if (!mul(n, va.block_grid[k], n)) return "block count overflows 64 bits";
    vals *= block[k];  // <= 2^24 * 2^32: no overflow
    if (vals > kMaxTileValues) return "block larger than 2^24 nodes";
  }
  if (n != count) return "block count does not match the grid and block edges";
  std::uint64_t stride = 1;
  for (std::uint32_t k = ndim; k-- > 0;) {
    va.block_stride[k] = stride;
    stride *= va.block_grid[k];
  }
  va.block_count = n;
  va.block_values = vals;
  // Exact for i < 2^32 / block (the error term i * (magic * block - 2^32) / 2^32 stays below 1).
  for (std::uint32_t k = 0; k < ndim; ++k)
    va.block_magic[k] =
        std::uint64_t{t->axes[k].n} * block[k] < (1ULL << 32) ? (1ULL << 32) / block[k] + 1 : 0;
  return nullptr;
}

const char* parse_tiled_header(const hjt_table* t, ValueArray& va, hjt_tiled_header& h) {
  if (va.length < sizeof h) return "payload shorter than its header";
  std::memcpy(&h, va.data, sizeof h);
  if (const char* e = parse_blocks(t, va, h.ndim, h.tile_count, h.tile)) return e;
  if (!(std::isfinite(h.step) && h.step >= 0)) return "step/tolerance not finite and >= 0";
  va.step = h.step;
  return nullptr;
}

const char* check_offsets64(const ValueArray& va, std::uint64_t count) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  // count < 2^32 (a u32 header field): the table's size cannot overflow.
  const std::uint64_t first = sizeof(hjt_tiled_header) + (count + 1) * 8;
  if (va.length < first) return "payload shorter than its block index";
  std::uint64_t prev = first;
  for (std::uint64_t i = 0; i <= count; ++i) {
    const std::uint64_t o = read_u64(p + sizeof(hjt_tiled_header) + i * 8);
    if (o < prev || o > va.length) return "block index not increasing or outside the payload";
    prev = o;
  }
  if (prev != va.length) return "last block offset is not the payload length";
  return nullptr;
}

bool all_finite(const unsigned char* p, std::uint64_t count) {
  for (std::uint64_t i = 0; i < count; ++i) {
    double v;
    std::memcpy(&v, p + i * 8, sizeof v);
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// Nodes of block b: origin and extents (edge blocks clipped to the grid).
void block_box(const hjt_table* t, const ValueArray& va, std::uint64_t b, std::uint32_t* origin,
               std::uint32_t* ext) {
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const std::uint32_t bk =
        static_cast<std::uint32_t>((b / va.block_stride[k]) % va.block_grid[k]);
    origin[k] = bk * va.block[k];
    const std::uint32_t left = t->axes[k].n - origin[k];
    ext[k] = left < va.block[k] ? left : va.block[k];
  }
}

std::uint64_t block_offset(const hjt_table* t, const ValueArray& va, std::uint64_t b) {
  std::uint32_t origin[HJT_MAX_DIMS], ext[HJT_MAX_DIMS];
  block_box(t, va, b, origin, ext);
  std::uint64_t o = 0;
  for (std::uint32_t k = 0; k < t->ndim; ++k) o += origin[k] * t->strides[k];
  return o;
}

}  // namespace hjtab::runtime::detail
