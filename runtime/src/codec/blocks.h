// What the blocked decoders (TILED, BLOCKQ, ZFP) share: reads, checked products, the block grid.
#pragma once
#include <cstdint>
#include <cstring>

#include "table/table_internal.h"

namespace hjtab::runtime::detail {

inline constexpr std::uint64_t kMaxTileValues = 1ULL << 24;  // a decoded tile must fit a cache slot

inline std::uint64_t read_u64(const unsigned char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline std::uint32_t read_u32(const unsigned char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// a * b, false when it does not fit 64 bits (every product of declared sizes goes through it).
inline bool mul(std::uint64_t a, std::uint64_t b, std::uint64_t& out) {
  return !__builtin_mul_overflow(a, b, &out);
}

// Entries k >= ndim of a header's per-axis array: unused, written as 0.
bool tail_zero(const std::uint32_t* a, std::uint32_t from, std::uint32_t size);
// Block edges, block grid, strides of va; nullptr when consistent with the grid.
const char* parse_blocks(const hjt_table* t, ValueArray& va, std::uint32_t ndim,
                         std::uint32_t count, const std::uint32_t* block);
// The header TILED and ZFP share (hjt_zfp_header has hjt_tiled_header's layout): read into h,
// its blocks parsed and its step (tolerance) checked.
const char* parse_tiled_header(const hjt_table* t, ValueArray& va, hjt_tiled_header& h);
// Offset table of count+1 uint64 entries after a 64-byte header: increasing, inside the payload.
const char* check_offsets64(const ValueArray& va, std::uint64_t count);
// count float64 values at p, all finite.
bool all_finite(const unsigned char* p, std::uint64_t count);
// The offset of block b's first node in a row-major grid (t->strides).
std::uint64_t block_offset(const hjt_table* t, const ValueArray& va, std::uint64_t b);

}  // namespace hjtab::runtime::detail
