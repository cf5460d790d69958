// The encoder side's codec table: one row per codec, which codec.cpp (encode, verify, decode,
// auto, names) consults instead of switching over codecs. A new codec: its id in the runtime's
// hjt_layout.h, its encoder file defining its row, one line in codec_table.cpp (and its decoder
// in runtime/src/codec/ when the vehicle decodes it).
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "hjtab/compress/codec.hpp"

namespace hjtab::compress::detail {

struct CodecRow {
  Codec codec;
  const char* name;         // as parse_codec reads it and reports print it
  std::uint32_t id;         // HJT_CODEC_*
  bool runtime_decodable;   // the runtime decodes it: verified through hjt_decode_payload, and a
                            // candidate of `auto` (in table order)
  bool lossless;            // exact: encoded and verified at tolerance 0
  bool accuracy_target;     // its tolerance is a target, not a guarantee: tighten and retry
  // Encodes v at tolerance `tol` (o: the other options); params gets the codec's parameters.
  std::vector<unsigned char> (*encode)(const Grid& grid, std::span<const double> v,
                                       const EncodeOptions& o, double tol, nlohmann::json& params);
  // The full decode of an archival codec; null for runtime codecs (the runtime's decoder).
  std::vector<double> (*decode)(const Grid& grid, std::span<const unsigned char> payload);
};

// The rows, each defined in its encoder's file.
extern const CodecRow kTiledRow, kBlockqRow, kZfpRow, kTtRow, kLosslessRow;

std::span<const CodecRow* const> codec_rows();  // in the order names are listed and auto tries
const CodecRow* row_of(Codec codec);            // null for kAuto
const CodecRow* row_of_id(std::uint32_t id);    // null for an id without an encoder

}  // namespace hjtab::compress::detail
