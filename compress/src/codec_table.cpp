// The encoder side's codec table (codec_table.hpp): the list of rows and its lookups.
#include "codec_table.hpp"

namespace hjtab::compress::detail {
namespace {

const CodecRow* const kRows[] = {&kTiledRow, &kBlockqRow, &kZfpRow, &kTtRow, &kLosslessRow};

}  // namespace

std::span<const CodecRow* const> codec_rows() { return kRows; }

const CodecRow* row_of(Codec codec) {
  for (const CodecRow* r : kRows)
    if (r->codec == codec) return r;
  return nullptr;
}

const CodecRow* row_of_id(std::uint32_t id) {
  for (const CodecRow* r : kRows)
    if (r->id == id) return r;
  return nullptr;
}

}  // namespace hjtab::compress::detail
