// TILED encoder: independent tiles, multilevel interpolation predictor, quantisation with a step
// of 2 eps, adaptive binary range coding of the residuals (layout in docs/format.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "blocks.hpp"
#include "hjtab/compress/codec.hpp"
#include "codec_table.hpp"
#include "hjtab/error.hpp"
#include "hjtab/coding/interp_order.h"
#include "range_encoder.hpp"
#include "tiled_coder.hpp"

namespace hjtab::compress {
namespace {

using detail::Box;

constexpr std::uint32_t kDefaultEdge = 17, kWholePeriodicMax = 64;

using detail::Counts;
using detail::encode_tile;
using detail::make_prior;

// Codes the tiles of one TILED payload.
struct TileCoder {
  const Grid& grid;
  std::span<const double> v;
  const std::vector<Box>& boxes;
  const std::uint32_t* n;
  const hjt_tiled_header& h;
  double tol;

  // Tile b's values (gathered once per tile, not per trial).
  std::vector<double> values(std::size_t b) const {
    return detail::gather(grid, boxes[b], v.data());
  }
  std::vector<unsigned char> tile(std::size_t b, const std::vector<double>& orig, int mode,
                                  const detail::ResidualModel* prior,
                                  Counts* counts = nullptr) const {
    const std::uint32_t wrap = hjtab::coding::wrap_mask(h.ndim, boxes[b].ext, n, h.wrap_axes);
    return encode_tile(grid.ndim(), boxes[b], wrap, orig, tol, h.step,
                       mode % hjtab::coding::kPredictors, mode / hjtab::coding::kPredictors, prior,
                       counts);
  }
  // Every tile, each with every predictor and step scheme; the smallest stream wins (the tile's
  // mode byte records which, `modes` too).
  std::vector<std::vector<unsigned char>> all(const detail::ResidualModel* prior,
                                              std::vector<int>& modes) const {
    std::vector<std::vector<unsigned char>> streams(boxes.size());
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      const std::vector<double> orig = values(b);
      for (int mode = 0; mode < hjtab::coding::kPredictors * hjtab::coding::kStepSchemes; ++mode) {
        auto s = tile(b, orig, mode, prior);
        if (mode == 0 || s.size() < streams[b].size()) streams[b] = std::move(s), modes[b] = mode;
      }
    }
    return streams;
  }
};

// Default shape: 2^4 + 1 nodes (coarsest lattice at both tile faces, no extrapolation), and a
// whole periodic axis of <= 64 nodes: no cell straddles tiles across the heading, and with 2^j
// nodes predictions wrap around it.
std::uint32_t default_edge(const Axis& a) {
  const auto n = static_cast<std::uint32_t>(a.n);
  if (a.periodic && n <= kWholePeriodicMax) return n;
  return kDefaultEdge;
}

}  // namespace

namespace detail {

std::vector<unsigned char> encode_tile(std::size_t d, const Box& box, std::uint32_t wrap,
                                       const std::vector<double>& orig, double tol, double step,
                                       int predictor, int scheme, const ResidualModel* prior,
                                       Counts* counts, std::vector<double>* rec_out) {
  std::vector<unsigned char> out{static_cast<unsigned char>(predictor | (scheme << 2))};
  double steps[hjtab::coding::kMaxLevels], inv[hjtab::coding::kMaxLevels];
  hjtab::coding::level_steps(step, scheme, steps);
  for (int l = 0; l < hjtab::coding::kMaxLevels; ++l) inv[l] = 1.0 / steps[l];
  RangeEncoder re(out);
  ResidualModel model;
  start_model(re, model, prior, counts);
  hjtab::coding::ResidualContext ctx{0, 0, 0, 0};
  std::int64_t str[HJT_MAX_DIMS];
  std::int64_t s = 1;
  for (std::size_t k = d; k-- > 0;) {
    str[k] = s;
    s *= box.ext[k];
  }
  std::vector<double> rec(box.nodes);
  hjtab::coding::interp_order(
      static_cast<std::uint32_t>(d), box.ext, str, predictor, wrap, rec.data(),
      [&](std::int64_t off, double pred, int level, double diff, bool has) {
        ctx.level = level;
        return code_node(re, model, ctx, orig[static_cast<std::size_t>(off)], pred, diff, has,
                         steps[level], inv[level], tol);
      });
  re.finish();
  if (rec_out) *rec_out = std::move(rec);
  return out;
}

// Probabilities decided fewer than kPriorMinCount times in the whole table keep even odds:
// storing them would cost more than they save.
constexpr std::uint32_t kPriorMinCount = 32;
std::vector<unsigned char> make_prior(const Counts& counts, ResidualModel& prior) {
  prior.reset();
  std::vector<unsigned char> out;
  RangeEncoder re(out);
  std::uint16_t present[2] = {static_cast<std::uint16_t>(hjtab::coding::kProbInit),
                              static_cast<std::uint16_t>(hjtab::coding::kProbInit)};
  std::uint32_t prev = 0;
  std::uint16_t* probs = &prior.zero[0][0][0];
  for (std::size_t i = 0; i < hjtab::coding::kModelProbs; ++i) {
    const double n0 = counts[i][0], n1 = counts[i][1];
    const std::uint32_t has = n0 + n1 >= kPriorMinCount;
    re.bit(present[prev], has);
    prev = has;
    if (!has) continue;
    const double p0 = (n0 + 0.4) / (n0 + n1 + 0.8);  // probability of a 0 (the coder's `prob`)
    const double top = (1u << hjtab::coding::kPriorBits) - 1;
    const auto q = static_cast<std::uint64_t>(std::min(top, std::floor(p0 * (top + 1))));
    re.direct(q, hjtab::coding::kPriorBits);
    probs[i] = hjtab::coding::prior_probability(q);
  }
  re.finish();
  return out;
}

}  // namespace detail

double quant_step(double tol) { return 2.0 * tol * (1.0 - 1e-9); }

std::vector<unsigned char> encode_tiled(const Grid& grid, std::span<const double> v, double tol,
                                        std::span<const std::uint32_t> tile, bool prior_wanted) {
  if (!(tol > 0))
    throw Error(ErrorCode::kInvalidArgument,
                "tiled codec: tolerance must be > 0, got " + std::to_string(tol));
  if (!tile.empty() && tile.size() != 1 && tile.size() != grid.ndim())
    throw Error(ErrorCode::kInvalidArgument,
                "tiled codec: " + std::to_string(tile.size()) + " tile edges for a " +
                    std::to_string(grid.ndim()) + "-D grid, expected 1 or one per axis");
  std::uint32_t want[HJT_MAX_DIMS];
  for (std::size_t k = 0; k < grid.ndim(); ++k) {
    want[k] = tile.empty() ? default_edge(grid.axis(k)) : tile[tile.size() == 1 ? 0 : k];
    if (want[k] < 2)
      throw Error(ErrorCode::kInvalidArgument,
                  "tiled codec: tile edge must be >= 2, got " + std::to_string(want[k]));
  }
  hjt_tiled_header h{};
  h.ndim = static_cast<std::uint32_t>(grid.ndim());
  const std::vector<Box> boxes = detail::cut_boxes(grid, want, h.tile);
  std::uint32_t n[HJT_MAX_DIMS];
  for (std::size_t k = 0; k < grid.ndim(); ++k) {
    n[k] = static_cast<std::uint32_t>(grid.axis(k).n);
    if (grid.axis(k).periodic) h.wrap_axes |= 1u << k;
  }
  h.tile_count = static_cast<std::uint32_t>(boxes.size());
  h.step = quant_step(tol);
  const TileCoder coder{grid, v, boxes, n, h, tol};
  std::vector<int> modes(boxes.size());
  std::vector<std::vector<unsigned char>> streams = coder.all(nullptr, modes);
  // The same tiles again from a prior trained on the first encoding's decisions; kept when the
  // prior pays for itself (tiles then skip most of learning their contexts).
  std::vector<unsigned char> prior_bytes;
  if (prior_wanted) {
    Counts counts(hjtab::coding::kModelProbs, {0u, 0u});
    for (std::size_t b = 0; b < boxes.size(); ++b)
      coder.tile(b, coder.values(b), modes[b], nullptr, &counts);
    detail::ResidualModel prior;
    prior_bytes = make_prior(counts, prior);
    if (prior_bytes.empty()) prior_bytes.push_back(0);  // all zeros: one byte says "present"
    std::vector<std::vector<unsigned char>> with_prior = coder.all(&prior, modes);
    if (detail::total_size(with_prior) + prior_bytes.size() < detail::total_size(streams)) {
      streams = std::move(with_prior);
      h.flags = HJT_TILED_PRIOR;
    }
  }
  std::uint64_t offset = sizeof h + (boxes.size() + 1) * 8;
  if (h.flags) offset += prior_bytes.size();
  std::vector<unsigned char> out;
  out.reserve(offset + detail::total_size(streams));
  detail::put(out, h);
  for (const auto& s : streams) {
    detail::put(out, offset);
    offset += s.size();
  }
  detail::put(out, offset);
  if (h.flags) out.insert(out.end(), prior_bytes.begin(), prior_bytes.end());
  for (const auto& s : streams) out.insert(out.end(), s.begin(), s.end());
  return out;
}

// The TILED row: the layered layout where the edges allow it (or asked for), else plain tiles.
namespace detail {
namespace {

std::vector<unsigned char> tiled_row_encode(const Grid& grid, std::span<const double> v,
                                            const EncodeOptions& o, double tol,
                                            nlohmann::json& params) {
  std::vector<std::uint32_t> shape = o.tile_shape;
  if (shape.empty() && o.tile > 0) shape = {o.tile};
  using L = EncodeOptions::Layout;
  std::uint32_t edges[HJT_MAX_DIMS];
  const bool layered = o.tiled_layout == L::kLayered ||
                       (o.tiled_layout == L::kAuto && layered_bricks(grid, shape, edges));
  std::vector<unsigned char> payload =
      layered ? encode_tiled_layered(grid, v, tol, shape, o.tiled_prior)
              : encode_tiled(grid, v, tol, shape, o.tiled_prior);
  hjt_tiled_header h;
  std::memcpy(&h, payload.data(), sizeof h);
  params = {{"tile", std::vector<std::uint32_t>(h.tile, h.tile + h.ndim)},
            {"layout", layered ? "layered" : "plain"},
            {"wrap_axes", h.wrap_axes},
            {"step", h.step},
            {"prior", (h.flags & HJT_TILED_PRIOR) != 0}};
  if (layered) {
    hjt_tiled_layers l;
    std::memcpy(&l, payload.data() + sizeof h, sizeof l);
    params["coarse_bytes"] = l.coarse_length;
  }
  return payload;
}

}  // namespace

const CodecRow kTiledRow = {.codec = Codec::kTiled, .name = "tiled", .id = HJT_CODEC_TILED,
                            .runtime_decodable = true, .lossless = false, .accuracy_target = false,
                            .encode = tiled_row_encode, .decode = nullptr};

}  // namespace detail

}  // namespace hjtab::compress
