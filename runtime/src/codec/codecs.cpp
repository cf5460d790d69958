// The compressed VALUES codecs at open and in full decodes, through the codec table: each
// codec's checks, open-time state and decoders are in its own file (tiled.cpp, blockq.cpp, ...).
#include <cstdlib>

#include "codec/blocks.h"
#include "codec/codec_table.h"

namespace hjtab::runtime::detail {

const char* check_compressed(const hjt_table* t, ValueArray& va, std::uint64_t* open_bytes) {
  std::uint64_t bytes = 0;
  va.ops = codec_ops(va.codec);
  const char* e = "unknown codec";
  if (va.ops && va.ops->compressed) e = va.ops->check ? va.ops->check(t, va, &bytes) : nullptr;
  if (open_bytes) *open_bytes = e ? 0 : bytes;
  return e;
}

bool load_compressed(const hjt_table* t, ValueArray& va) {
  if (!va.ops || !va.ops->load) return true;
  const bool ok = va.ops->load(t, va);
  if (!ok) free_compressed(va);
  return ok;
}

const char* parse_compressed(const hjt_table* t, ValueArray& va) {
  if (const char* e = check_compressed(t, va, nullptr)) return e;
  return load_compressed(t, va) ? nullptr : "cannot allocate the decoder's state";
}

void free_compressed(ValueArray& va) {
  std::free(va.prior);
  std::free(va.coarse);
  std::free(va.brick_offsets);
  va.prior = nullptr;
  va.coarse = nullptr;
  va.brick_offsets = nullptr;
}

double node_value(const hjt_table* t, hjt_cache* cache, std::uint32_t situation,
                  const std::uint32_t* g) {
  return t->values[situation].ops->node(t, cache, situation, g);
}

hjt_status decode_all(const hjt_table* t, const ValueArray& va, double* out) {
  // A hand-made table (hjt_decode_payload) may carry a shape whose node count wrapped.
  std::uint64_t nodes = 1;
  for (std::uint32_t k = 0; k < t->ndim; ++k)
    if (!mul(nodes, t->axes[k].n, nodes)) return HJT_ERR_ARGUMENT;
  if (nodes != t->node_count) return HJT_ERR_ARGUMENT;
  const CodecOps* ops = va.ops ? va.ops : codec_ops(va.codec);
  if (!ops || !ops->decode_all) return HJT_ERR_CODEC;
  return ops->decode_all(t, va, out);
}

}  // namespace hjtab::runtime::detail
