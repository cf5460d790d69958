// LOSSLESS codec (archival): a zstd frame of the float64 values.
#include <zstd.h>

#include "codec_table.hpp"
#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::compress {

std::vector<unsigned char> encode_lossless(std::span<const double> v) {
  std::vector<unsigned char> out(ZSTD_compressBound(v.size_bytes()));
  const std::size_t n = ZSTD_compress(out.data(), out.size(), v.data(), v.size_bytes(), 9);
  if (ZSTD_isError(n)) throw Error(ErrorCode::kNumerical, std::string("lossless codec: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

std::vector<double> decode_lossless(const Grid& grid, std::span<const unsigned char> payload) {
  std::vector<double> out(grid.size());
  const std::size_t n = ZSTD_decompress(out.data(), out.size() * 8, payload.data(), payload.size());
  if (ZSTD_isError(n) || n != out.size() * 8) throw Error(ErrorCode::kFormat, "lossless payload: zstd frame does not decode to the grid");
  return out;
}

namespace detail {
namespace {

std::vector<unsigned char> lossless_row_encode(const Grid&, std::span<const double> v,
                                               const EncodeOptions&, double, nlohmann::json& params) {
  params = {{"zstd_level", 9}};
  return encode_lossless(v);
}

}  // namespace

const CodecRow kLosslessRow = {.codec = Codec::kLossless, .name = "lossless", .id = HJT_CODEC_ZSTD,
                               .runtime_decodable = false, .lossless = true,
                               .accuracy_target = false, .encode = lossless_row_encode,
                               .decode = decode_lossless};

}  // namespace detail

}  // namespace hjtab::compress
