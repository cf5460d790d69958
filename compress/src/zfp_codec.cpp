// ZFP codec (archival: the runtime does not decode it): libzfp fixed-accuracy per block, so a
// block can be decoded alone.
#include <zfp.h>

#include <algorithm>
#include <cstring>

#include "blocks.hpp"
#include "codec_table.hpp"
#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::compress {
namespace {

zfp_field* make_field(std::size_t d, const detail::Box& box, double* data) {
  const auto e = [&](std::size_t j) { return static_cast<std::size_t>(box.ext[d - 1 - j]); };  // zfp: x fastest
  switch (d) {
    case 1: return zfp_field_1d(data, zfp_type_double, e(0));
    case 2: return zfp_field_2d(data, zfp_type_double, e(0), e(1));
    case 3: return zfp_field_3d(data, zfp_type_double, e(0), e(1), e(2));
    case 4: return zfp_field_4d(data, zfp_type_double, e(0), e(1), e(2), e(3));
  }
  throw Error(ErrorCode::kUnsupported, "zfp codec: " + std::to_string(d) + " axes, zfp handles 1 to 4");
}

// Compresses (out != nullptr) or decompresses one block in place of `data`.
std::size_t run_zfp(std::size_t d, const detail::Box& box, double* data, double tol, void* buf, std::size_t cap, bool compress) {
  zfp_field* field = make_field(d, box, data);
  zfp_stream* zfp = zfp_stream_open(nullptr);
  zfp_stream_set_accuracy(zfp, tol);
  bitstream* bs = stream_open(buf, cap);
  zfp_stream_set_bit_stream(zfp, bs);
  zfp_stream_rewind(zfp);
  const std::size_t n = compress ? zfp_compress(zfp, field) : zfp_decompress(zfp, field);
  zfp_field_free(field);
  zfp_stream_close(zfp);
  stream_close(bs);
  return n;
}

}  // namespace

std::vector<unsigned char> encode_zfp(const Grid& grid, std::span<const double> v, double tol, std::uint32_t block) {
  if (!(tol > 0)) throw Error(ErrorCode::kInvalidArgument, "zfp codec: tolerance must be > 0");
  hjt_zfp_header h{};
  h.ndim = static_cast<std::uint32_t>(grid.ndim());
  const auto boxes = detail::cut_boxes(grid, block, h.block);
  h.block_count = static_cast<std::uint32_t>(boxes.size());
  h.tolerance = tol;
  std::vector<unsigned char> data;
  std::vector<std::uint64_t> offsets;
  const std::uint64_t first = sizeof h + (boxes.size() + 1) * 8;
  for (const auto& box : boxes) {
    std::vector<double> x = detail::gather(grid, box, v.data());
    zfp_field* field = make_field(grid.ndim(), box, x.data());
    zfp_stream* probe = zfp_stream_open(nullptr);
    zfp_stream_set_accuracy(probe, tol);
    const std::size_t cap = zfp_stream_maximum_size(probe, field);
    zfp_stream_close(probe);
    zfp_field_free(field);
    std::vector<unsigned char> buf(cap);
    const std::size_t n = run_zfp(grid.ndim(), box, x.data(), tol, buf.data(), cap, true);
    if (n == 0) throw Error(ErrorCode::kNumerical, "zfp codec: zfp_compress failed");
    offsets.push_back(first + data.size());
    data.insert(data.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  }
  offsets.push_back(first + data.size());
  std::vector<unsigned char> out;
  detail::put(out, h);
  for (auto o : offsets) detail::put(out, o);
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

std::vector<double> decode_zfp(const Grid& grid, std::span<const unsigned char> payload) {
  hjt_zfp_header h;
  if (payload.size() < sizeof h) throw Error(ErrorCode::kFormat, "zfp payload shorter than its header");
  std::memcpy(&h, payload.data(), sizeof h);
  std::uint32_t edges[HJT_MAX_DIMS];
  std::uint32_t edge = 1;
  for (std::uint32_t k = 0; k < h.ndim && k < HJT_MAX_DIMS; ++k) edge = std::max(edge, h.block[k]);
  const auto boxes = detail::cut_boxes(grid, edge, edges);
  if (h.ndim != grid.ndim() || boxes.size() != h.block_count || payload.size() < sizeof h + (boxes.size() + 1) * 8)
    throw Error(ErrorCode::kFormat, "zfp payload does not match the grid");
  std::vector<double> out(grid.size());
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    std::uint64_t beg, end;
    std::memcpy(&beg, payload.data() + sizeof h + b * 8, 8);
    std::memcpy(&end, payload.data() + sizeof h + (b + 1) * 8, 8);
    if (beg > end || end > payload.size()) throw Error(ErrorCode::kFormat, "zfp block index outside the payload");
    std::vector<unsigned char> buf(payload.begin() + static_cast<std::ptrdiff_t>(beg), payload.begin() + static_cast<std::ptrdiff_t>(end));
    buf.resize(buf.size() + 64, 0);  // zfp reads whole words
    std::vector<double> x(boxes[b].nodes);
    if (run_zfp(grid.ndim(), boxes[b], x.data(), h.tolerance, buf.data(), buf.size(), false) == 0)
      throw Error(ErrorCode::kFormat, "zfp codec: zfp_decompress failed on block " + std::to_string(b));
    std::uint32_t i[HJT_MAX_DIMS] = {};
    for (std::uint64_t n = 0; n < boxes[b].nodes; ++n) {
      std::uint64_t off = boxes[b].offset;
      for (std::size_t k = 0; k < grid.ndim(); ++k) off += i[k] * grid.stride(k);
      out[off] = x[n];
      for (std::size_t k = grid.ndim(); k-- > 0;)
        if (++i[k] < boxes[b].ext[k]) break;
        else i[k] = 0;
    }
  }
  return out;
}

namespace detail {
namespace {

std::vector<unsigned char> zfp_row_encode(const Grid& grid, std::span<const double> v,
                                          const EncodeOptions& o, double accuracy,
                                          nlohmann::json& params) {
  params = {{"block", o.zfp_block}, {"accuracy", accuracy}};
  return encode_zfp(grid, v, accuracy, o.zfp_block);
}

}  // namespace

// Archival (the runtime decodes it only when built with HJTAB_RUNTIME_ZFP); zfp's accuracy is a
// target: encode() tightens it until the measured error meets the tolerance.
const CodecRow kZfpRow = {.codec = Codec::kZfp, .name = "zfp", .id = HJT_CODEC_ZFP,
                          .runtime_decodable = false, .lossless = false, .accuracy_target = true,
                          .encode = zfp_row_encode, .decode = decode_zfp};

}  // namespace detail

}  // namespace hjtab::compress
