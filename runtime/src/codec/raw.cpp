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

const CodecOps kCodecNone = {HJT_CODEC_NONE, "none", false, false, false, false,
                             nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
const CodecOps kCodecRawF64 = {HJT_CODEC_RAW_F64, "raw-f64", false, true, false, true, nullptr,
                               nullptr, raw_all<double>, raw_node<double>, nullptr, nullptr};
const CodecOps kCodecRawF32 = {HJT_CODEC_RAW_F32, "raw-f32", false, true, false, true, nullptr,
                               nullptr, raw_all<float>, raw_node<float>, nullptr, nullptr};
const CodecOps kCodecZstd = {HJT_CODEC_ZSTD, "zstd", true, false, false, false,
                             nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};

}  // namespace hjtab::runtime::detail
