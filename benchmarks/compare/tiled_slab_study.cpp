// Size study (docs/compression.md, "Limits"): TILED tiles covering the whole periodic heading whose
// finest level (h = 1) is coded in one stream per heading slab of W nodes, so that a query could
// decode the coarse stream plus only the slabs it needs. Encoder side only (no decoder exists):
// reconstructions are checked against eps as in compress/src/tiled.cpp, nodes start as NaN so a
// stencil reading an uncoded node would show up as escapes. Each slab's model starts from the
// coarse stream's adapted state; boundary planes (heading = multiples of W) go to the coarse
// stream; heading stencils stay inside [slab start, slab end]. Usage: tiled_slab_study T.hjt
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>
#include "blocks.hpp"
#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/coding/interp_order.h"
#include "tiled/range_encoder.hpp"
using namespace hjtab;
namespace D = hjtab::coding;  // the encoder/decoder shared code (runtime/shared)
namespace C = hjtab::compress::detail;
constexpr double kEsc = 1125899906842624.0;
long escapes = 0;

struct Coder {
  std::vector<unsigned char> out;
  C::RangeEncoder re{out};
  C::ResidualModel model;
  D::ResidualContext ctx{0, 0, 0, 0};
  double steps[D::kMaxLevels], inv[D::kMaxLevels], tol;
  double code(double x, double pred, int level, double diff, bool has) {
    ctx.level = level;
    ctx.cls = D::context_class(diff, has, inv[level]);
    ctx.convex = diff > 0;
    const double dq = (x - pred) * inv[level];
    if (std::fabs(dq) < kEsc) {
      const auto q = static_cast<std::int64_t>(std::llround(dq));
      const double r = pred + steps[level] * static_cast<double>(q);
      if (std::fabs(r - x) <= tol) { C::encode_residual(re, model, ctx, false, q, 0.0); return r; }
    }
    ++escapes;
    C::encode_residual(re, model, ctx, true, 0, x);
    return x;
  }
};

template <int P>
std::size_t encode_tile(const C::Box& box, const std::vector<double>& orig, double tol, double step,
                        int scheme, std::uint32_t W, std::size_t& coarse_nodes) {
  const std::uint32_t ex = box.ext[0], ey = box.ext[1], eh = box.ext[2];
  const std::int64_t sx = std::int64_t{ey} * eh, sy = eh;
  std::vector<double> rec(box.nodes, NAN);
  Coder A;
  A.tol = tol;
  D::level_steps(step, scheme, A.steps);
  for (int l = 0; l < D::kMaxLevels; ++l) A.inv[l] = 1.0 / A.steps[l];
  A.model.reset();
  std::int64_t str[3] = {sx, sy, 1};
  const std::uint32_t wrap = 4u;  // heading whole and 2^j
  coarse_nodes = 0;
  D::interp_order_p<P>(3, box.ext, str, wrap, rec.data(), [&](std::int64_t off, double pred, int level, double diff, bool has) {
    if (level == 0) return static_cast<double>(NAN);
    ++coarse_nodes;
    return A.code(orig[off], pred, level, diff, has);
  });
  auto along = [&](Coder& c, std::int64_t off, std::uint32_t i, std::uint32_t e, std::int64_t d) {
    const double a = rec[off - d];
    const bool hasb = i + 1 < e, left = i >= 3, right = i + 3 < e;
    const double b = hasb ? rec[off + d] : 0.0, a3 = left ? rec[off - 3 * d] : 0.0,
                 b3 = hasb && right ? rec[off + 3 * d] : 0.0;
    double diff; bool has;
    const double pred = D::predict<P>(a, b, a3, b3, hasb, left, right, diff, has);
    rec[off] = c.code(orig[off], pred, 0, diff, has);
  };
  // h = 1 passes along x and y for the even heading planes in hs (in order).
  auto planes_xy = [&](Coder& c, const std::vector<std::uint32_t>& hs) {
    for (std::uint32_t x = 1; x < ex; x += 2)
      for (std::uint32_t y = 0; y < ey; y += 2)
        for (auto h : hs) along(c, x * sx + y * sy + h, x, ex, sx);
    for (std::uint32_t x = 0; x < ex; ++x)
      for (std::uint32_t y = 1; y < ey; y += 2)
        for (auto h : hs) along(c, x * sx + y * sy + h, y, ey, sy);
  };
  std::vector<std::uint32_t> bound;
  for (std::uint32_t h = 0; h < eh; h += W) bound.push_back(h);
  planes_xy(A, bound);
  std::size_t total = 0;
  std::vector<Coder*> slabs;
  for (std::uint32_t s0 = 0; s0 < eh; s0 += W) {
    auto* S = new Coder;
    S->tol = tol;
    std::memcpy(S->steps, A.steps, sizeof A.steps);
    std::memcpy(S->inv, A.inv, sizeof A.inv);
    S->model = A.model;  // starts from the coarse stream's adapted state
    S->ctx = A.ctx;
    std::vector<std::uint32_t> inner;
    for (std::uint32_t h = s0 + 2; h < s0 + W; h += 2) inner.push_back(h);
    planes_xy(*S, inner);
    for (std::uint32_t x = 0; x < ex; ++x)
      for (std::uint32_t y = 0; y < ey; ++y)
        for (std::uint32_t i = s0 + 1; i < s0 + W; i += 2) {
          const std::int64_t row = x * sx + y * sy;
          auto at = [&](std::int64_t m) { return rec[row + ((std::int64_t{i} + m) % eh + eh) % eh]; };
          const bool left = i >= s0 + 3, right = i + 3 <= s0 + W;
          const double a = at(-1), b = at(1), a3 = left ? at(-3) : 0.0, b3 = right ? at(3) : 0.0;
          double diff; bool has;
          const double pred = D::predict<P>(a, b, a3, b3, true, left, right, diff, has);
          rec[row + i] = S->code(orig[row + i], pred, 0, diff, has);
        }
    S->re.finish();
    total += S->out.size() + 8;  // + its offset in the index
    slabs.push_back(S);
  }
  A.re.finish();
  total += A.out.size() + 1;
  for (auto* S : slabs) delete S;
  for (double r : rec) if (std::isnan(r)) { std::fprintf(stderr, "uncoded node!\n"); break; }
  return total;
}

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: tiled_slab_study TABLE.hjt\n"), 1;
  const TableSet set = formats::read_hjt(argv[1]);
  const Table t = set.table(0);
  double lo = 1e300, hi = -1e300;
  for (double v : t.values) lo = std::min(lo, v), hi = std::max(hi, v);
  const double tol = 1e-3 * (hi - lo), step = compress::quant_step(tol);
  for (std::uint32_t edge : {17u, 33u}) {
    std::uint32_t want[3] = {edge, edge, 64}, edges[3];
    const auto boxes = C::cut_boxes(t.grid, want, edges);
    for (std::uint32_t W : {64u, 32u, 16u, 8u}) {
      std::size_t bytes = 64 + (boxes.size() + 1) * 8, coarse = 0, nodes = 0;
      escapes = 0;
      for (const auto& box : boxes) {
        const auto orig = C::gather(t.grid, box, t.values.data());
        std::size_t best = SIZE_MAX, cn = 0;
        for (int mode = 0; mode < 12; ++mode) {
          const int p = mode % 3, sch = mode / 3;
          const std::size_t n = p == 0 ? encode_tile<0>(box, orig, tol, step, sch, W, cn)
                              : p == 1 ? encode_tile<1>(box, orig, tol, step, sch, W, cn)
                                       : encode_tile<2>(box, orig, tol, step, sch, W, cn);
          best = std::min(best, n);
        }
        bytes += best;
        coarse += cn;
        nodes += box.nodes;
      }
      const double boundary = (64.0 / W) * 0.75 / 64.0;  // x or y odd on the boundary planes
      std::printf("tiles %u,%u,64, slabs of W=%u headings: ratio %.1f (escapes %ld), coarse "
                  "stream %.3f of a tile's nodes, each slab %.3f\n",
                  edge, edge, W, 8.0 * static_cast<double>(t.values.size()) / bytes, escapes,
                  static_cast<double>(coarse) / nodes + boundary,
                  (1.0 - static_cast<double>(coarse) / nodes - boundary) * W / 64.0);
    }
  }
}
