// The opaque hjt_table: everything a query needs, resolved and validated once at open.
#pragma once
#include <pthread.h>

#include <cstddef>
#include <cstdint>

#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"

namespace hjtab::coding {
struct ResidualModel;  // hjtab/coding/range_decoder.h
}  // namespace hjtab::coding

namespace hjtab::runtime::detail {

using namespace hjtab::coding;  // the code shared with the encoder (hjtab::coding)
struct CodecOps;       // codec/codec_table.h

struct RuntimeAxis {
  double lo, hi, spacing, inv_spacing;
  std::uint32_t n;
  bool periodic;
  char name[HJT_NAME_SIZE + 1];
  char unit[HJT_UNIT_SIZE + 1];
};

// One situation's values; the compressed fields are parsed and checked once at open.
struct ValueArray {
  const void* data;
  std::uint32_t codec;  // HJT_CODEC_*
  const CodecOps* ops;  // codec's row (codec_ops(codec)), set at open
  std::uint64_t length;
  std::uint32_t block[HJT_MAX_DIMS];       // TILED/BLOCKQ/ZFP block edge per axis
  std::uint32_t block_grid[HJT_MAX_DIMS];  // blocks per axis
  std::uint64_t block_stride[HJT_MAX_DIMS];  // row-major strides of the block grid
  std::uint64_t block_count;
  std::uint64_t block_values;  // nodes in a full block
  std::uint64_t block_magic[HJT_MAX_DIMS];  // i / block[k] == (i * magic) >> 32 on this axis (0: divide)
  double step;
  std::uint32_t wrap;  // TILED: axes whose predictions wrap around (hjt_tiled_header.wrap_axes)
  std::uint32_t flags;  // TILED: hjt_tiled_header.flags (checked)
  ResidualModel* prior;  // TILED with HJT_TILED_PRIOR: decoded at open, every tile starts from it
  // TILED with HJT_TILED_LAYERED (decoded / parsed at open): the coarse layer, its extents and
  // strides, and each brick's stream offset from the payload start << 2 | its predictor
  // (block_count + 1 entries; the last: the payload's length << 2).
  double* coarse;
  std::uint32_t coarse_ext[HJT_MAX_DIMS];
  std::int64_t coarse_str[HJT_MAX_DIMS];
  std::uint64_t* brick_offsets;
  std::uint32_t rank[HJT_MAX_DIMS + 1];  // TT
  const unsigned char* cores[HJT_MAX_DIMS];  // TT cores (8-aligned float64)
};

// libzfp's decompression state for ZFP blocks (runtime built with HJTAB_RUNTIME_ZFP).
struct ZfpContext;
#ifdef HJTAB_RUNTIME_ZFP
inline constexpr bool kRuntimeZfp = true;
#else
inline constexpr bool kRuntimeZfp = false;
#endif
}  // namespace hjtab::runtime::detail

// A decoded-tile cache: `slots` tiles of `slot_values` doubles, least-recently-used replacement.
struct hjt_cache {
  const hjt_table* table;
  std::uint32_t slots;
  std::uint32_t last;          // slot of the latest hit, tried first
  std::uint64_t slot_values;
  std::uint64_t clock;
  std::uint64_t hits, decodes;
  double* data;                // slots * slot_values
  std::uint64_t* keys;         // per slot: 0 = empty, else its tile's number + 1
  std::uint64_t* stamps;
  // A tile's number: tile_base[situation] + tile (situations without a cached codec have none);
  // slot_of[number]: 0 = not cached, else its slot + 1 (a hit costs one load, whatever slots).
  std::uint64_t* tile_base;
  std::uint32_t* slot_of;
  hjtab::runtime::detail::ZfpContext* zfp;  // libzfp state for ZFP blocks (HJTAB_RUNTIME_ZFP), else null
  pthread_mutex_t lock;  // hjt_value's guard of the shared cache: priority inheritance (cache.cpp)
};

struct hjt_table {
  const unsigned char* base;
  std::size_t size;          // bytes of the container (header's file_size)
  void* mapping;             // non-null when hjt_open mapped the file
  std::size_t mapping_size;
  std::uint32_t ndim;
  double outside_slope;
  hjtab::runtime::detail::RuntimeAxis axes[HJT_MAX_DIMS];
  std::uint64_t strides[HJT_MAX_DIMS];
  std::uint64_t node_count;
  std::uint32_t situation_count;
  std::uint32_t param_count;
  char (*param_names)[HJT_NAME_SIZE + 1];  // param_count entries
  double* params;                          // situation_count * param_count
  hjtab::runtime::detail::ValueArray* values;       // situation_count entries
  hjt_section_entry* sections;             // copied, so reads are aligned
  std::uint32_t section_count;
  const char* metadata;
  std::size_t metadata_length;
  hjt_cache* cache;  // shared cache for hjt_value on TILED situations (null if none)
};

namespace hjtab::runtime::detail {

// Checks a compressed VALUES payload against the grid and fills the parsed fields of `va`, with
// no allocation and no decoding; returns nullptr when it is consistent, else a static message for
// the open report. *open_bytes (may be null): what load_compressed will allocate.
const char* check_compressed(const hjt_table* t, ValueArray& va, std::uint64_t* open_bytes);
// Allocates and decodes what open keeps of a checked payload (layered coarse layer and brick
// offsets, the TILED prior); false when an allocation fails (`va` is then freed).
bool load_compressed(const hjt_table* t, ValueArray& va);
// check_compressed then load_compressed (hjt_decode_payload).
const char* parse_compressed(const hjt_table* t, ValueArray& va);
// Frees what parse_compressed allocated for `va` (TILED prior, coarse layer, brick index); safe on
// any ValueArray.
void free_compressed(ValueArray& va);
// Decodes every node of a situation into out (row-major, node_count doubles).
hjt_status decode_all(const hjt_table* t, const ValueArray& va, double* out);
// Value of node (multi-index g) through the codec; `cache` serves TILED situations.
double node_value(const hjt_table* t, hjt_cache* cache, std::uint32_t situation, const std::uint32_t* g);
// Multilinear value of the cell i0/i1 (weights w) of a TILED situation: one cache lookup when
// the whole cell lies in one tile, one per corner when it straddles tiles (returns true; false
// is reserved for cells it cannot serve).
bool tiled_cell(const hjt_table* t, hjt_cache* cache, std::uint32_t situation, const std::uint32_t* i0,
                const std::uint32_t* i1, const double* w, double* value);
// Decoded values of tile b (row-major with the full tile edges as strides), via the cache.
const double* tile_data(const hjt_table* t, hjt_cache* cache, std::uint32_t situation, std::uint64_t b);
// Multilinear interpolation of a TT situation at cell i0/i1 with weights w (no decompression).
double tt_interpolate(const hjt_table* t, const ValueArray& va, const std::uint32_t* i0,
                      const std::uint32_t* i1, const double* w);
hjt_cache* cache_create(const hjt_table* t, std::uint32_t slots);
// The shared cache hjt_open allocates: HJT_DEFAULT_CACHE_SLOTS tiles, or as many more as fill
// kSharedCacheBytes (small layered bricks: 64 of 8x8x32 rather than 8).
inline constexpr std::uint64_t kSharedCacheBytes = 1u << 20;
std::uint32_t shared_cache_slots(const hjt_table* t);
// Nodes of block b of a blocked codec: origin and extents (edge blocks clipped to the grid).
void block_box(const hjt_table* t, const ValueArray& va, std::uint64_t b, std::uint32_t* origin,
               std::uint32_t* ext);
// ZFP (HJTAB_RUNTIME_ZFP; without it these return null / false): libzfp objects and a scratch
// buffer sized for every ZFP situation of t, and the decode of block b into out (strides ostr).
ZfpContext* zfp_context_create(const hjt_table* t);
void zfp_context_destroy(ZfpContext* z);
bool decode_zfp_block(const hjt_table* t, const ValueArray& va, std::uint64_t b, ZfpContext* z,
                      double* out, const std::int64_t* ostr);
void cache_destroy(hjt_cache* c);

}  // namespace hjtab::runtime::detail
