// libFuzzer target: a bare compressed VALUES payload through hjt_decode_payload (the runtime's
// codec parsers and decoders: TILED plain and layered, BLOCKQ, TT), past the .hjt checksums that
// stop fuzz_hjt's mutations at the container. Input: a codec byte (0 TILED, 1 BLOCKQ, 2 TT), a
// ndim byte (1-3), ndim node counts (one byte each, 1-64), then the payload.
#include <cstdint>
#include <cstring>
#include <vector>

#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::uint32_t codecs[3] = {HJT_CODEC_TILED, HJT_CODEC_BLOCKQ, HJT_CODEC_TT};
  const std::uint32_t codec = codecs[data[0] % 3];
  const std::uint32_t ndim = data[1] % 3 + 1;
  if (size < 2 + ndim) return 0;
  std::uint32_t shape[3];
  std::uint64_t nodes = 1;
  for (std::uint32_t k = 0; k < ndim; ++k) {
    shape[k] = data[2 + k] % 64 + 1;
    nodes *= shape[k];
  }
  const std::size_t at = 2 + ndim, length = size - at;
  std::vector<double> payload(length / 8 + 1);  // 8-aligned, as a mapped section is
  if (length) std::memcpy(payload.data(), data + at, length);
  std::vector<double> out(nodes);
  hjt_decode_payload(codec, payload.data(), length, ndim, shape, out.data());
  return 0;
}
