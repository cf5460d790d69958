// The runtime's codec table: one row per HJT_CODEC_* it knows, which open, the queries, the tile
// cache, the controller's scan and hjt_codec_name consult instead of switching over ids. A new
// codec: its id in hjt_layout.h, its decoder file defining its row, one line in codec_table.cpp.
#pragma once
#include <cstdint>

#include "table/table_internal.h"

namespace hjtab::runtime::detail {

struct CodecOps {
  std::uint32_t id;  // HJT_CODEC_*
  const char* name;  // as `hjtab info` prints it
  bool compressed;   // a compressed VALUES codec: open checks it through `check`
  bool decodes;      // hjt_value answers on it (else HJT_ERR_CODEC)
  bool cached;       // its blocks are decoded into a tile cache (decode_block)
  bool patch;        // the controller's patch scan reads it (node, or its own fast path)
  // Checks a payload against the grid, filling the parsed fields of va, no allocation; nullptr
  // when consistent, else a static message. *open_bytes: what `load` allocates. Null: opaque.
  const char* (*check)(const hjt_table* t, ValueArray& va, std::uint64_t* open_bytes);
  // Allocates and decodes what open keeps (false when an allocation fails). Null: nothing.
  bool (*load)(const hjt_table* t, ValueArray& va);
  // Every node, row-major (the shape was checked). Null: HJT_ERR_CODEC.
  hjt_status (*decode_all)(const hjt_table* t, const ValueArray& va, double* out);
  // The value of node g (multi-index); `cache` serves cached codecs. Null when !decodes.
  double (*node)(const hjt_table* t, hjt_cache* cache, std::uint32_t situation, const std::uint32_t* g);
  // Multilinear value of cell i0/i1 (weights w) without a decode (TT). Null: corner by corner.
  double (*cell)(const hjt_table* t, const ValueArray& va, const std::uint32_t* i0,
                 const std::uint32_t* i1, const double* w);
  // Cached codecs: decodes block b into out (strides ostr); false when it cannot (out is NaN).
  bool (*decode_block)(const hjt_table* t, const ValueArray& va, std::uint64_t b, hjt_cache* cache,
                       double* out, const std::int64_t* ostr);
};

// The row of a codec id, null for an id the runtime does not know.
const CodecOps* codec_ops(std::uint32_t id);

// The rows, each defined in its decoder's file.
extern const CodecOps kCodecNone, kCodecRawF64, kCodecRawF32, kCodecTiled, kCodecBlockq, kCodecTt,
    kCodecZfp, kCodecZstd;

// Codecs whose blocks are decoded into a cache: TILED, and ZFP when the runtime decodes it.
inline bool cached_codec(std::uint32_t codec) {
  const CodecOps* o = codec_ops(codec);
  return o && o->cached;
}

}  // namespace hjtab::runtime::detail
