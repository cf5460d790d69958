// Decoding of one layered TILED brick (HJT_TILED_LAYERED): its coarse nodes copied from the
// decoded coarse layer, the rest range-decoded in brick_order (batched, and the reference).
#pragma once
#include <cstdint>

#include "hjtab/coding/brick_order.h"

namespace hjtab::coding {
struct ResidualModel;  // hjtab/coding/range_decoder.h
}  // namespace hjtab::coding

namespace hjtab::runtime::detail {

using namespace hjtab::coding;  // the code shared with the encoder (hjtab::coding)

// Decodes the brick stream [p, end) of brick g, coded with `predictor` (its index entry's low
// bits; kPredictors and above read as linear), into out[sum idx_k * ostr_k] (local indices).
// step: the header's quantisation step; prior: the model every brick starts from
// (HJT_TILED_PRIOR), null for even odds. The runtime's path.
void decode_brick_stream(const unsigned char* p, const unsigned char* end, unsigned predictor,
                         const BrickGeometry& g, double step, double* out,
                         const std::int64_t* ostr, const ResidualModel* prior);

// The same through brick_order, one callback per node as the encoder: what the batched decoder
// is tested against.
void decode_brick_stream_reference(const unsigned char* p, const unsigned char* end,
                                   unsigned predictor, const BrickGeometry& g, double step,
                                   double* out, const std::int64_t* ostr,
                                   const ResidualModel* prior);

}  // namespace hjtab::runtime::detail
