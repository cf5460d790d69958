// The rows of the uncompressed codecs (NONE, RAW_F64, RAW_F32) and of ZSTD, which the runtime
// opens but does not decode (archival: formats/ or compress/ read it).
#include <cstring>

#include "codec/blocks.h"
#include "codec/codec_table.h"

namespace hjtab::runtime::detail {
namespace {

template <typename T>
hjt_status raw_all(const hjt_table* t, const ValueArray& va, double* out) {
  std::uint64_t bytes = 0;
  if (!mul(t->node_count, sizeof(T), bytes) || va.length != bytes) return HJT_ERR_LAYOUT;
  if constexpr (sizeof(T) == sizeof(double)) {
    std::memcpy(out, va.data, t->node_count * 8);
  } else {
    for (std::uint64_t i = 0; i < t->node_count; ++i) out[i] = static_cast<const T*>(va.data)[i];
  }
  return HJT_OK;
}

template <typename T>
double raw_node(const hjt_table* t, hjt_cache*, std::uint32_t situation, const std::uint32_t* g) {
  std::uint64_t i = 0;
  for (std::uint32_t k = 0; k < t->ndim; ++k) i += g[k] * t->strides[k];
  return static_cast<double>(static_cast<const T*>(t->values[situation].data)[i]);
}

}  // namespace

const CodecOps kCodecNone = {.id = HJT_CODEC_NONE, .name = "none", .compressed = false,
                             .decodes = false, .cached = false, .patch = false, .check = nullptr,
                             .load = nullptr, .decode_all = nullptr, .node = nullptr,
                             .cell = nullptr, .decode_block = nullptr};  // structured sections
const CodecOps kCodecRawF64 = {.id = HJT_CODEC_RAW_F64, .name = "raw-f64", .compressed = false,
                               .decodes = true, .cached = false, .patch = true, .check = nullptr,
                               .load = nullptr, .decode_all = raw_all<double>,
                               .node = raw_node<double>, .cell = nullptr, .decode_block = nullptr};
const CodecOps kCodecRawF32 = {.id = HJT_CODEC_RAW_F32, .name = "raw-f32", .compressed = false,
                               .decodes = true, .cached = false, .patch = true, .check = nullptr,
                               .load = nullptr, .decode_all = raw_all<float>,
                               .node = raw_node<float>, .cell = nullptr, .decode_block = nullptr};
// Opaque to the runtime: opens (its checksum verified), never decoded here.
const CodecOps kCodecZstd = {.id = HJT_CODEC_ZSTD, .name = "zstd", .compressed = true,
                             .decodes = false, .cached = false, .patch = false, .check = nullptr,
                             .load = nullptr, .decode_all = nullptr, .node = nullptr,
                             .cell = nullptr, .decode_block = nullptr};

}  // namespace hjtab::runtime::detail
