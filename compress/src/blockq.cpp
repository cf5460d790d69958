// BLOCKQ encoder: small blocks, each quantised against its own base with step 2 eps and
// bit-packed at its own width, so any node is read in O(1) with no cache.
#include <cmath>
#include <cstring>
#include <limits>

#include "blocks.hpp"
#include "hjtab/compress/codec.hpp"
#include "codec_table.hpp"
#include "hjtab/error.hpp"

namespace hjtab::compress {

std::vector<unsigned char> encode_blockq(const Grid& grid, std::span<const double> v, double tol, std::uint32_t block) {
  if (!(tol > 0)) throw Error(ErrorCode::kInvalidArgument, "blockq codec: tolerance must be > 0, got " + std::to_string(tol));
  if (block < 1) throw Error(ErrorCode::kInvalidArgument, "blockq codec: block edge must be >= 1");
  hjt_blockq_header h{};
  h.ndim = static_cast<std::uint32_t>(grid.ndim());
  const auto boxes = detail::cut_boxes(grid, block, h.block);
  h.block_count = static_cast<std::uint32_t>(boxes.size());
  h.step = quant_step(tol);
  std::vector<unsigned char> records;
  std::vector<std::uint32_t> offsets;
  const std::uint64_t first = sizeof h + boxes.size() * 4;
  for (const auto& box : boxes) {
    const std::vector<double> x = detail::gather(grid, box, v.data());
    double lo = x[0];
    for (double e : x) lo = std::min(lo, e);
    auto base = static_cast<float>(lo);
    if (static_cast<double>(base) > lo) base = std::nextafter(base, -std::numeric_limits<float>::infinity());
    std::vector<std::uint64_t> q(x.size());
    std::uint64_t qmax = 0;
    bool raw = !std::isfinite(base);
    for (std::size_t i = 0; i < x.size() && !raw; ++i) {
      const double d = (x[i] - static_cast<double>(base)) / h.step;
      if (!(d < 7.2e16)) {  // beyond 2^56 steps
        raw = true;
        break;
      }
      q[i] = static_cast<std::uint64_t>(std::llround(d));
      const double r = static_cast<double>(base) + h.step * static_cast<double>(q[i]);
      raw = std::fabs(r - x[i]) > tol;
      qmax = std::max(qmax, q[i]);
    }
    std::uint32_t bits = 0;
    while (bits < 64 && (qmax >> bits) != 0) ++bits;
    if (bits > 56) raw = true;
    if (first + records.size() > 0xFFFFFFF0u) throw Error(ErrorCode::kUnsupported, "blockq codec: payload over 4 GiB");
    offsets.push_back(static_cast<std::uint32_t>(first + records.size()));
    detail::put(records, base);
    records.push_back(static_cast<unsigned char>(raw ? HJT_BLOCKQ_RAW_BITS : bits));
    if (raw) {
      for (double e : x) detail::put(records, e);
      continue;
    }
    std::vector<unsigned char> packed((x.size() * bits + 7) / 8 + 8, 0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::uint64_t bit = i * bits;
      std::uint64_t word;
      std::memcpy(&word, packed.data() + bit / 8, 8);
      word |= q[i] << (bit % 8);
      std::memcpy(packed.data() + bit / 8, &word, 8);
    }
    packed.resize((x.size() * bits + 7) / 8);
    records.insert(records.end(), packed.begin(), packed.end());
  }
  std::vector<unsigned char> out;
  detail::put(out, h);
  for (auto o : offsets) detail::put(out, o);
  out.insert(out.end(), records.begin(), records.end());
  out.insert(out.end(), 8, 0);  // the decoder reads whole 64-bit words
  return out;
}

namespace detail {
namespace {

std::vector<unsigned char> blockq_row_encode(const Grid& grid, std::span<const double> v,
                                             const EncodeOptions& o, double tol,
                                             nlohmann::json& params) {
  params = {{"block", o.block}, {"step", quant_step(tol)}};
  return encode_blockq(grid, v, tol, o.block);
}

}  // namespace

const CodecRow kBlockqRow = {.codec = Codec::kBlockq, .name = "blockq", .id = HJT_CODEC_BLOCKQ,
                             .runtime_decodable = true, .lossless = false, .accuracy_target = false,
                             .encode = blockq_row_encode, .decode = nullptr};

}  // namespace detail

}  // namespace hjtab::compress
