// Layered TILED brick decoding (docs/format.md, "Layered"). The batched decoder walks
// brick_order's rows in the same order; a row's nodes depend only on earlier passes, so their
// predictions fill vector lanes first and the residuals follow in one serial loop.
#include "codec/brick_decode.h"

#include "hjtab/coding/range_decoder.h"
#include "codec/tiled_rows.h"

namespace hjtab::runtime::detail {
namespace {

using namespace rows;

// Entries 0..m of the row buffers from a stencil whose four neighbours all exist, in lanes.
template <int P, class V, class M>
[[gnu::always_inline]] inline void fill_sources_lanes(const BrickStencil& s, std::uint32_t m,
                                                      double inv, RowBuffers& __restrict r) {
  fill_lanes<P, V, M>(
      m, inv, r, 0,
      [&](std::uint32_t j, V& a, V& b, V& a3, V& b3) __attribute__((always_inline)) {
        a = lanes<V>(s.p[0] + j * s.step[0], s.step[0], 0);
        b = lanes<V>(s.p[1] + j * s.step[1], s.step[1], 0);
        a3 = lanes<V>(s.p[2] + j * s.step[2], s.step[2], 0);
        b3 = lanes<V>(s.p[3] + j * s.step[3], s.step[3], 0);
      },
      [&](std::uint32_t j, double& a, double& b, double& a3, double& b3)
          __attribute__((always_inline)) {
            a = s.p[0][j * s.step[0]], b = s.p[1][j * s.step[1]];
            a3 = s.p[2][j * s.step[2]], b3 = s.p[3][j * s.step[3]];
          });
}

template <int P>
void fill_sources_sse(const BrickStencil& s, std::uint32_t m, double inv, RowBuffers& r) {
  fill_sources_lanes<P, V2, M2>(s, m, inv, r);
}
#ifdef HJT_TILED_AVX2
template <int P>
__attribute__((target("avx2"))) void fill_sources_avx2(const BrickStencil& s, std::uint32_t m,
                                                       double inv, RowBuffers& r) {
  fill_sources_lanes<P, V4, M4>(s, m, inv, r);
}
#endif

// Entries 0..m of the row buffers for nodes 0..m of a row stencil (any neighbours).
template <int P>
void fill_sources(const BrickStencil& s, std::uint32_t m, double inv, RowBuffers& r) {
  if (s.has[1] && s.has[2] && s.has[3]) {
#ifdef HJT_TILED_AVX2
    if (g_tiled_avx2) return fill_sources_avx2<P>(s, m, inv, r);
#endif
    return fill_sources_sse<P>(s, m, inv, r);
  }
  for (std::uint32_t j = 0; j < m; ++j) {
    bool has;
    r.pred[j] = brick_predict<P>(s, j, r.diff[j], has);
    r.zi[j] = 2 * context_class(r.diff[j], has, inv);
  }
}

inline constexpr std::uint32_t kEdgePlans = 8;  // edge nodes: 1 at the start, <= 2 at the end

template <int P>
void decode_batched(const unsigned char* p, const unsigned char* end, const BrickGeometry& g,
                    double step, double* out, const std::int64_t* str,
                    const ResidualModel* prior) {
  fill_coarse_nodes(g, out, str);
  double steps[kModelLevels];
  for (double& s : steps) s = step;  // one level: each pass's residuals have the same step
  RowResiduals res(p, end, steps, prior);
  RowBuffers buf;
  const double inv = 1.0 / step;
  std::uint32_t start[HJT_MAX_DIMS], stride[HJT_MAX_DIMS], idx[HJT_MAX_DIMS];
  const std::uint32_t last = g.ndim - 1, el = g.ext[last];
  // The pass along the last axis: nodes j < interior_lo or >= interior_hi are edge nodes, at most
  // kEdgePlans / 2 on each side; their neighbours' places are the same on every row.
  const std::uint32_t total_last = el / 2;
  const std::uint32_t interior_lo = total_last < 1 ? total_last : 1;
  std::uint32_t interior_hi = el > 4 ? (el - 4 + 1) / 2 : 0;  // 1 + 2j + 3 < el
  interior_hi = interior_hi < interior_lo ? interior_lo : interior_hi;
  NeighbourPlaces plans[kEdgePlans];  // edge nodes of the pass along the last axis
  for (std::uint32_t e = 0; e < kEdgePlans; ++e) {
    // plans [0, kEdgePlans / 2): j = e; the rest: j = total_last - (kEdgePlans - e)
    const std::int64_t j = e < kEdgePlans / 2 ? e : std::int64_t{total_last} - (kEdgePlans - e);
    if (j < 0 || j >= total_last) continue;
    plans[e] = neighbour_places(g, last, static_cast<std::uint32_t>(1 + 2 * j));
  }
  for (std::uint32_t k = 0; k < g.ndim; ++k) {
    pass_lattice(g.ndim, 1, k, start, stride);
    const std::int64_t inner = std::int64_t{stride[last]} * str[last];
    const int pass = static_cast<int>(k);
    for_each_row(g.ndim, g.ext, str, start, stride, idx, [&](std::int64_t off) {
      if (k != last) {  // one stencil for the row (its nodes: last index 0, 2, ...)
        BrickStencil s =
            row_stencil(g, k, idx, neighbour_places(g, k, idx[k]), out, off, str, inner);
        const std::uint32_t total = (el + 1) / 2;
        for (std::uint32_t j0 = 0; j0 < total; j0 += kRowChunk) {
          const std::uint32_t m = total - j0 < kRowChunk ? total - j0 : kRowChunk;
          fill_sources<P>(s, m, inv, buf);
          res.decode_row(buf, m, out + off + j0 * inner, inner, pass);
          for (int q = 0; q < 4; ++q) s.p[q] += m * s.step[q];
        }
        return;
      }
      // along the last axis: nodes i = 1 + 2j; interior ones (3 <= i, i + 3 < el) read the row,
      // edge ones the plan (their neighbours' places repeat on every row of the brick)
      const std::int64_t row = off - str[last];
      const bool coarse = coarse_beyond(idx, last);
      const double* crow = coarse ? coarse_row_start(g, idx) : nullptr;
      auto edge = [&](const NeighbourPlaces& e, std::uint32_t slot) {
        const BrickStencil s = last_axis_stencil(e, coarse, crow, out, row, str, last);
        bool has;
        buf.pred[slot] = brick_predict<P>(s, 0, buf.diff[slot], has);
        buf.zi[slot] = 2 * context_class(buf.diff[slot], has, inv);
      };
      for (std::uint32_t j0 = 0; j0 < total_last; j0 += kRowChunk) {
        const std::uint32_t j1 = total_last - j0 < kRowChunk ? total_last : j0 + kRowChunk;
        const std::uint32_t a = interior_lo > j0 ? (interior_lo < j1 ? interior_lo : j1) : j0;
        const std::uint32_t b = interior_hi > a ? (interior_hi < j1 ? interior_hi : j1) : a;
        for (std::uint32_t j = j0; j < a; ++j) edge(plans[j], j - j0);
        if (b > a) {
          const double* x = out + off + a * inner;
          if (str[last] == 1)
            fill_full<P, 2, 1>(x, 1, 2, b - a, inv, buf, a - j0);
          else
            fill_full<P, 0, 0>(x, str[last], inner, b - a, inv, buf, a - j0);
        }
        for (std::uint32_t j = b; j < j1; ++j) edge(plans[kEdgePlans - (total_last - j)], j - j0);
        res.decode_row(buf, j1 - j0, out + off + j0 * inner, inner, pass);
      }
    });
  }
}

}  // namespace

void decode_brick_stream_reference(const unsigned char* p, const unsigned char* end,
                                   unsigned predictor, const BrickGeometry& g, double step,
                                   double* out, const std::int64_t* ostr,
                                   const ResidualModel* prior) {
  RangeDecoder rd(p, end);
  ResidualModel model;
  if (prior)
    model = *prior;
  else
    model.reset();
  fill_coarse_nodes(g, out, ostr);
  const double inv = 1.0 / step;
  ResidualContext ctx{0, 0, 0, 0};
  brick_order(g, predictor < kPredictors ? static_cast<int>(predictor) : kPredLinear, out, ostr,
              [&](std::int64_t, double pred, int pass, double diff, bool has) {
                return decode_node(rd, model, ctx, pred, pass, diff, has, step, inv);
              });
}

void decode_brick_stream(const unsigned char* p, const unsigned char* end, unsigned predictor,
                         const BrickGeometry& g, double step, double* out,
                         const std::int64_t* ostr, const ResidualModel* prior) {
  switch (predictor) {
    case kPredCubic:
      return decode_batched<kPredCubic>(p, end, g, step, out, ostr, prior);
    case kPredEno:
      return decode_batched<kPredEno>(p, end, g, step, out, ostr, prior);
    default:
      return decode_batched<kPredLinear>(p, end, g, step, out, ostr, prior);
  }
}

}  // namespace hjtab::runtime::detail
