// The ZFP row: checked at open always; decoded (through the cache, zfp_blocks.cpp) only by a
// runtime built with HJTAB_RUNTIME_ZFP, else archival (hjt_value answers HJT_ERR_CODEC).
#include "codec/blocks.h"
#include "codec/codec_table.h"
#include "codec/tile_cache.h"

namespace hjtab::runtime::detail {
namespace {

const char* check_zfp(const hjt_table* t, ValueArray& va, std::uint64_t*) {
  hjt_tiled_header h;  // hjt_zfp_header has the same layout
  if (const char* e = parse_tiled_header(t, va, h)) return e;
  if (h.wrap_axes != 0 || h.flags != 0 || h.reserved != 0) return "hjt_zfp_header.reserved is not 0";
  if (kRuntimeZfp && h.ndim > 4) return "zfp handles 1 to 4 axes";
  return check_offsets64(va, va.block_count);
}

bool zfp_block(const hjt_table* t, const ValueArray& va, std::uint64_t b, hjt_cache* cache,
               double* out, const std::int64_t* ostr) {
  return decode_zfp_block(t, va, b, cache->zfp, out, ostr);
}

// A tool call (hjt_decode_values), so it may allocate its libzfp state.
hjt_status zfp_all(const hjt_table* t, const ValueArray& va, double* out) {
  if (!kRuntimeZfp) return HJT_ERR_CODEC;
  std::int64_t gstr[HJT_MAX_DIMS];
  for (std::uint32_t k = 0; k < t->ndim; ++k) gstr[k] = static_cast<std::int64_t>(t->strides[k]);
  ZfpContext* z = zfp_context_create(t);
  if (!z) return HJT_ERR_NO_MEMORY;
  bool ok = true;
  for (std::uint64_t b = 0; b < va.block_count && ok; ++b)
    ok = decode_zfp_block(t, va, b, z, out + block_offset(t, va, b), gstr);
  zfp_context_destroy(z);
  return ok ? HJT_OK : HJT_ERR_CODEC;
}

}  // namespace

const CodecOps kCodecZfp = {.id = HJT_CODEC_ZFP, .name = "zfp", .compressed = true,
                            .decodes = kRuntimeZfp, .cached = kRuntimeZfp, .patch = false,
                            .check = check_zfp, .load = nullptr, .decode_all = zfp_all,
                            .node = kRuntimeZfp ? cached_node : nullptr, .cell = nullptr,
                            .decode_block = zfp_block};

}  // namespace hjtab::runtime::detail
