// Decoding of one TILED tile stream (mode byte + range-coded residuals) into a strided box:
// the row-batched decoder the runtime uses and the node-by-node reference it equals bit for bit.
#pragma once
#include <cstdint>

namespace hjtab::coding {
struct ResidualModel;  // hjtab/coding/range_decoder.h
}  // namespace hjtab::coding

namespace hjtab::runtime::detail {

using namespace hjtab::coding;  // the code shared with the encoder (hjtab::coding)

// Decodes the tile stream [p, end) (p at the mode byte; p == end: an empty stream) of a box with
// extents ext[0..ndim) into out[sum idx_k * ostr_k]. wrap: the axes wrapping inside this tile
// (wrap_mask); step: the header's quantisation step; prior: the model every tile starts from
// (HJT_TILED_PRIOR), null for even odds. The row-batched decoder (runtime path).
void decode_tile_stream(const unsigned char* p, const unsigned char* end, std::uint32_t ndim,
                        const std::uint32_t* ext, std::uint32_t wrap, double step, double* out,
                        const std::int64_t* ostr, const ResidualModel* prior = nullptr);

// The same through interp_order (one callback per node, the encoder's traversal): the reference
// the batched decoder is tested against.
void decode_tile_stream_reference(const unsigned char* p, const unsigned char* end,
                                  std::uint32_t ndim, const std::uint32_t* ext, std::uint32_t wrap,
                                  double step, double* out, const std::int64_t* ostr,
                                  const ResidualModel* prior = nullptr);

// Tests: false makes decode_tile_stream use the portable 2-lane path even where AVX2 exists.
void tiled_decode_allow_avx2(bool allow);

}  // namespace hjtab::runtime::detail
