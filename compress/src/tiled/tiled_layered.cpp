// Layered TILED encoder (HJT_TILED_LAYERED): the coarse layer (all indices even) as one stream,
// then small bricks coding only their other nodes, predicted from the coarse layer across their
// faces, so a brick decodes alone at little cost in ratio (docs/compression.md, "Layered").
#include <algorithm>
#include <cmath>

#include "blocks.hpp"
#include "hjtab/coding/brick_order.h"
#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/coding/interp_order.h"
#include "tiled_coder.hpp"

namespace hjtab::compress {
namespace {

using detail::Box;
using detail::Counts;
using hjtab::coding::BrickGeometry;

// Default bricks: 8 nodes along an open axis; a periodic one whole up to 32 nodes, else in 32s.
// 8 x 8 x 32 bricks keep the unicycle table above 200x while a 20 Hz AS-MPC run decodes about
// 3.4e4 nodes (docs/compression.md).
constexpr std::uint32_t kBrickEdge = 8, kBrickPeriodic = 32;
constexpr std::uint64_t kMaxStreamNodes = 1ULL << 24;  // the runtime's largest decoded stream

std::uint32_t default_brick(const Axis& a) {
  const auto n = static_cast<std::uint32_t>(a.n);
  if (a.periodic) return n <= kBrickPeriodic ? n : kBrickPeriodic;
  return kBrickEdge;
}

// One brick's stream: the range-coded residuals of brick_order (its predictor goes in the index).
std::vector<unsigned char> encode_brick(const BrickGeometry& g, const std::vector<double>& orig,
                                        double tol, double step, int predictor,
                                        const detail::ResidualModel* prior, Counts* counts) {
  std::vector<unsigned char> out;
  detail::RangeEncoder re(out);
  detail::ResidualModel model;
  detail::start_model(re, model, prior, counts);
  std::int64_t str[HJT_MAX_DIMS];
  std::int64_t s = 1;
  for (std::uint32_t k = g.ndim; k-- > 0;) str[k] = s, s *= g.ext[k];
  std::vector<double> rec(static_cast<std::size_t>(s));
  hjtab::coding::fill_coarse_nodes(g, rec.data(), str);
  const double inv = 1.0 / step;
  hjtab::coding::ResidualContext ctx{0, 0, 0, 0};
  hjtab::coding::brick_order(g, predictor, rec.data(), str,
                             [&](std::int64_t off, double pred, int pass, double diff, bool has) {
                               ctx.level = pass;  // each pass its own contexts
                               return detail::code_node(re, model, ctx,
                                                        orig[static_cast<std::size_t>(off)], pred,
                                                        diff, has, step, inv, tol);
                             });
  re.finish();
  return out;
}

void put_leb128(std::vector<unsigned char>& out, std::uint64_t v) {
  do {
    const auto byte = static_cast<unsigned char>(v & 0x7fu);
    v >>= 7;
    out.push_back(v ? byte | 0x80u : byte);
  } while (v);
}

// The coarse layer: extents, strides and values (row-major).
struct Coarse {
  std::uint32_t ext[HJT_MAX_DIMS];
  std::uint32_t periodic = 0;  // axes along which it wraps
  std::int64_t str[HJT_MAX_DIMS];
  std::vector<double> values;
};

Coarse coarse_layer(const Grid& grid, std::span<const double> v) {
  Coarse c;
  const std::size_t d = grid.ndim();
  std::uint64_t total = 1;
  for (std::size_t k = 0; k < d; ++k) {
    const auto n = static_cast<std::uint32_t>(grid.axis(k).n);
    c.ext[k] = hjtab::coding::coarse_extent(n, grid.axis(k).periodic);
    if (hjtab::coding::layered_wraps(n, grid.axis(k).periodic)) c.periodic |= 1u << k;
    total *= c.ext[k];
  }
  std::int64_t s = 1;
  for (std::size_t k = d; k-- > 0;) c.str[k] = s, s *= c.ext[k];
  c.values.resize(total);
  for (std::uint64_t f = 0; f < total; ++f) {
    std::uint64_t rem = f, off = 0;
    for (std::size_t k = d; k-- > 0;) {
      off += 2 * (rem % c.ext[k]) * grid.stride(k);
      rem /= c.ext[k];
    }
    c.values[f] = v[off];
  }
  return c;
}

}  // namespace

bool layered_bricks(const Grid& grid, std::span<const std::uint32_t> brick, std::uint32_t* edges) {
  const std::size_t d = grid.ndim();
  if (!brick.empty() && brick.size() != 1 && brick.size() != d) return false;
  std::uint64_t coarse = 1, nodes = 1;
  for (std::size_t k = 0; k < d; ++k) {
    const auto n = static_cast<std::uint32_t>(grid.axis(k).n);
    std::uint32_t e =
        brick.empty() ? default_brick(grid.axis(k)) : brick[brick.size() == 1 ? 0 : k];
    e = std::min(e, n);
    if (e < 2 || (e % 2 != 0 && e != n)) return false;  // brick origins must be even
    edges[k] = e;
    coarse *= hjtab::coding::coarse_extent(n, grid.axis(k).periodic);
    nodes *= e;
  }
  return coarse <= kMaxStreamNodes && nodes <= kMaxStreamNodes;
}

std::vector<unsigned char> encode_tiled_layered(const Grid& grid, std::span<const double> v,
                                                double tol, std::span<const std::uint32_t> brick,
                                                bool prior_wanted) {
  if (!(tol > 0))
    throw Error(ErrorCode::kInvalidArgument,
                "tiled codec: tolerance must be > 0, got " + std::to_string(tol));
  std::uint32_t want[HJT_MAX_DIMS];
  if (!layered_bricks(grid, brick, want))
    throw Error(ErrorCode::kInvalidArgument,
                "tiled codec, layered layout: brick edges must be even (or a whole axis), one for "
                "all axes or one per axis, and a brick and the coarse layer at most 2^24 nodes");
  const std::size_t d = grid.ndim();
  hjt_tiled_header h{};
  h.ndim = static_cast<std::uint32_t>(d);
  h.flags = HJT_TILED_LAYERED;
  h.step = quant_step(tol);
  const std::vector<Box> boxes = detail::cut_boxes(grid, want, h.tile);
  h.tile_count = static_cast<std::uint32_t>(boxes.size());
  for (std::size_t k = 0; k < d; ++k)
    if (grid.axis(k).periodic) h.wrap_axes |= 1u << k;

  // The coarse layer: one interp_order stream, the best of every predictor and step scheme.
  Coarse c = coarse_layer(grid, v);
  Box cbox{};
  cbox.nodes = c.values.size();
  for (std::size_t k = 0; k < d; ++k) cbox.ext[k] = c.ext[k];
  const std::uint32_t cwrap = hjtab::coding::wrap_mask(h.ndim, c.ext, c.ext, c.periodic);
  std::vector<unsigned char> coarse_stream;
  std::vector<double> coarse_rec;
  for (int mode = 0; mode < hjtab::coding::kPredictors * hjtab::coding::kStepSchemes; ++mode) {
    std::vector<double> rec;
    auto s = detail::encode_tile(d, cbox, cwrap, c.values, tol, h.step,
                                 mode % hjtab::coding::kPredictors,
                                 mode / hjtab::coding::kPredictors, nullptr, nullptr, &rec);
    if (mode == 0 || s.size() < coarse_stream.size())
      coarse_stream = std::move(s), coarse_rec = std::move(rec);
  }

  // The bricks, predicted from the decoder's coarse values.
  BrickGeometry g{};
  g.ndim = h.ndim;
  g.coarse = coarse_rec.data();
  for (std::size_t k = 0; k < d; ++k) {
    g.n[k] = static_cast<std::uint32_t>(grid.axis(k).n);
    g.cstr[k] = c.str[k];
    if (hjtab::coding::layered_wraps(g.n[k], grid.axis(k).periodic)) g.wrap |= 1u << k;
  }
  std::vector<std::vector<double>> values(boxes.size());
  for (std::size_t b = 0; b < boxes.size(); ++b)
    values[b] = detail::gather(grid, boxes[b], v.data());
  auto geometry = [&](std::size_t b) {
    BrickGeometry gb = g;
    for (std::size_t k = 0; k < d; ++k)
      gb.origin[k] = boxes[b].origin[k], gb.ext[k] = boxes[b].ext[k];
    return gb;
  };
  struct Coded {  // every brick's shortest stream and the predictor that made it
    std::vector<std::vector<unsigned char>> streams;
    std::vector<int> predictors;
  };
  auto all = [&](const detail::ResidualModel* prior) {
    Coded r{std::vector<std::vector<unsigned char>>(boxes.size()),
            std::vector<int>(boxes.size(), 0)};
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      const BrickGeometry gb = geometry(b);
      for (int p = 0; p < hjtab::coding::kPredictors; ++p) {
        auto s = encode_brick(gb, values[b], tol, h.step, p, prior, nullptr);
        if (p == 0 || s.size() < r.streams[b].size())
          r.streams[b] = std::move(s), r.predictors[b] = p;
      }
    }
    return r;
  };
  Coded coded = all(nullptr);
  std::vector<unsigned char> prior_bytes;
  if (prior_wanted) {  // as the plain layout: a prior trained on the first encoding's decisions
    Counts counts(hjtab::coding::kModelProbs, {0u, 0u});
    for (std::size_t b = 0; b < boxes.size(); ++b)
      encode_brick(geometry(b), values[b], tol, h.step, coded.predictors[b], nullptr, &counts);
    detail::ResidualModel prior;
    std::vector<unsigned char> pb = detail::make_prior(counts, prior);
    if (pb.empty()) pb.push_back(0);
    Coded with_prior = all(&prior);
    if (detail::total_size(with_prior.streams) + pb.size() < detail::total_size(coded.streams)) {
      coded = std::move(with_prior);
      prior_bytes = std::move(pb);
      h.flags |= HJT_TILED_PRIOR;
    }
  }
  const std::vector<std::vector<unsigned char>>& streams = coded.streams;

  std::vector<unsigned char> index;
  for (std::size_t b = 0; b < streams.size(); ++b)  // length << 2 | predictor
    put_leb128(index, std::uint64_t{streams[b].size()} << 2 |
                          static_cast<unsigned>(coded.predictors[b]));
  hjt_tiled_layers layers{};
  layers.coarse_length = coarse_stream.size();
  layers.index_length = index.size();
  layers.prior_length = prior_bytes.size();
  std::vector<unsigned char> out;
  out.reserve(sizeof h + sizeof layers + coarse_stream.size() + index.size() + prior_bytes.size() +
              detail::total_size(streams));
  detail::put(out, h);
  detail::put(out, layers);
  out.insert(out.end(), coarse_stream.begin(), coarse_stream.end());
  out.insert(out.end(), index.begin(), index.end());
  out.insert(out.end(), prior_bytes.begin(), prior_bytes.end());
  for (const auto& s : streams) out.insert(out.end(), s.begin(), s.end());
  return out;
}

}  // namespace hjtab::compress
