// TILED tile decoding. The batched decoder walks interp_order's rows in the same order, but
// predicts a whole row (its nodes depend only on nodes of earlier rows or passes) in vector
// lanes, then range-decodes the row's residuals in one tight serial loop.
#include "codec/tiled_decode.h"

#include <cmath>
#include <cstring>

#include "hjtab/hjt_layout.h"
#include "hjtab/coding/interp_order.h"
#include "hjtab/coding/range_decoder.h"
#include "codec/tiled_rows.h"

namespace hjtab::runtime::detail {

#if defined(__x86_64__) && defined(__GNUC__)
namespace {
bool avx2_available() {
  __builtin_cpu_init();  // this may run as a constructor: the CPU model may not be read yet
  return __builtin_cpu_supports("avx2") != 0;
}
}  // namespace
bool g_tiled_avx2 = avx2_available();
#else
bool g_tiled_avx2 = false;
#endif

namespace {

using namespace rows;

template <int P>
class RowDecoder {
 public:
  RowDecoder(const unsigned char* p, const unsigned char* end, const double* steps,
             const double* inv, double* v, const ResidualModel* prior)
      : res_(p, end, steps, prior), inv_(inv), v_(v) {}

  void run(std::uint32_t ndim, const std::uint32_t* e, const std::int64_t* str, std::uint32_t wrap);

 private:
  void decode_row(const RowBuffers& r, std::uint32_t m, double* x, std::int64_t inner,
                  int level) {
    res_.decode_row(r, m, x, inner, level);
  }

  rows::RowResiduals res_;
  const double* inv_;
  double* v_;
  RowBuffers buf_;
};

// The traversal of interp_order_p (same rows, same order, same stencils), row by row.
template <int P>
void RowDecoder<P>::run(std::uint32_t ndim, const std::uint32_t* e, const std::int64_t* str,
                        std::uint32_t wrap) {
  int top;
  const std::uint32_t s = coarsest_stride(ndim, e, wrap, top);
  std::uint32_t start[HJT_MAX_DIMS], step[HJT_MAX_DIMS], idx[HJT_MAX_DIMS];
  const std::uint32_t last = ndim - 1;
  auto rows = [&](auto&& row) { for_each_row(ndim, e, str, start, step, idx, row); };
  for (std::uint32_t k = 0; k < ndim; ++k) start[k] = 0, step[k] = s;
  double prev = 0.0;
  const std::int64_t anchor_inner = std::int64_t{s} * str[last];
  buf_.zi[0] = kNoStencil;
  buf_.diff[0] = 0.0;
  rows([&](std::int64_t off) {
    for (std::uint32_t i = 0; i < e[last]; i += s, off += anchor_inner) {
      buf_.pred[0] = prev;
      decode_row(buf_, 1, v_ + off, 0, top + 1);
      prev = v_[off];
    }
  });
  for (std::uint32_t h = s / 2, level = top - 1; h >= 1; h /= 2, --level) {
    const int lev = static_cast<int>(level);
    const double inv = inv_[lev];
    for (std::uint32_t k = 0; k < ndim; ++k) {
      pass_lattice(ndim, h, k, start, step);
      const std::int64_t d = std::int64_t{h} * str[k];
      const bool wk = (wrap >> k) & 1u;
      const std::uint32_t ek = e[k];
      const std::int64_t inner = std::int64_t{step[last]} * str[last];
      auto stencil = [&](std::uint32_t i) { return node_stencil(i, h, ek, wk, str[k]); };
      // Entries j0.. of the buffers for m interior nodes from x (stencil offset dd).
      auto full = [&](const double* x, std::int64_t dd, std::uint32_t m, std::uint32_t j0) {
        if (inner == 2 && dd == 1)
          fill_full<P, 2, 1>(x, dd, 2, m, inv, buf_, j0);
        else if (inner == 2)
          fill_full<P, 2, 0>(x, dd, 2, m, inv, buf_, j0);
        else
          fill_full<P, 0, 0>(x, dd, inner, m, inv, buf_, j0);
      };
      if (k != last) {  // i is fixed along a row: one stencil per row
        const std::uint32_t total = (e[last] + step[last] - 1) / step[last];
        rows([&](std::int64_t off) {
          const Stencil t = stencil(idx[k]);
          const bool interior = t.oa == -d && t.ob == d && t.oa3 == -3 * d && t.ob3 == 3 * d &&
                                t.hasb && t.left && t.right;
          for (std::uint32_t j0 = 0; j0 < total; j0 += kRowChunk) {
            const std::uint32_t m = total - j0 < kRowChunk ? total - j0 : kRowChunk;
            double* x = v_ + off + j0 * inner;
            if (interior) {
              full(x, d, m, 0);
            } else {
              for (std::uint32_t j = 0; j < m; ++j) fill_node<P>(x + j * inner, t, inv, buf_, j);
            }
            decode_row(buf_, m, x, inner, lev);
          }
        });
      } else {  // the row runs along k: nodes i = h + 2hj, edge ones take their own stencil
        const std::uint32_t total = (ek - h + 2 * h - 1) / (2 * h);
        const std::uint32_t ilo = total < 1 ? total : 1;  // i = h < 3h: an edge node
        std::uint32_t ihi = ek > 4 * h ? (ek - 4 * h + 2 * h - 1) / (2 * h) : 0;  // i + 3h < ek
        ihi = ihi < ilo ? ilo : ihi > total ? total : ihi;
        rows([&](std::int64_t off) {
          for (std::uint32_t j0 = 0; j0 < total; j0 += kRowChunk) {
            const std::uint32_t j1 = total - j0 < kRowChunk ? total : j0 + kRowChunk;
            double* x = v_ + off + j0 * inner;
            const std::uint32_t a = ilo > j0 ? (ilo < j1 ? ilo : j1) : j0;
            const std::uint32_t b = ihi > a ? (ihi < j1 ? ihi : j1) : a;
            for (std::uint32_t j = j0; j < a; ++j)
              fill_node<P>(x + (j - j0) * inner, stencil(h + 2 * h * j), inv, buf_, j - j0);
            if (b > a) full(x + (a - j0) * inner, d, b - a, a - j0);
            for (std::uint32_t j = b; j < j1; ++j)
              fill_node<P>(x + (j - j0) * inner, stencil(h + 2 * h * j), inv, buf_, j - j0);
            decode_row(buf_, j1 - j0, x, inner, lev);
          }
        });
      }
    }
    if (h == 1) break;
  }
}

struct TileMode {
  int predictor;
  double steps[kMaxLevels], inv[kMaxLevels];
};

TileMode tile_mode(const unsigned char* p, const unsigned char* end, double step) {
  TileMode m;
  const unsigned mode = end > p ? p[0] : 0u;
  level_steps(step, static_cast<int>((mode >> 2) & 3u), m.steps);
  for (int l = 0; l < kMaxLevels; ++l) m.inv[l] = 1.0 / m.steps[l];
  m.predictor =
      static_cast<int>(mode & 3u) < kPredictors ? static_cast<int>(mode & 3u) : kPredLinear;
  return m;
}

template <int P>
void decode_batched(const unsigned char* p, const unsigned char* end, std::uint32_t ndim,
                    const std::uint32_t* ext, std::uint32_t wrap, const TileMode& m, double* out,
                    const std::int64_t* ostr, const ResidualModel* prior) {
  RowDecoder<P> dec(p + 1, end, m.steps, m.inv, out, prior);
  dec.run(ndim, ext, ostr, wrap);
}

}  // namespace

void tiled_decode_allow_avx2(bool allow) {
#ifdef HJT_TILED_AVX2
  g_tiled_avx2 = allow && avx2_available();
#else
  (void)allow;
#endif
}

void decode_tile_stream(const unsigned char* p, const unsigned char* end, std::uint32_t ndim,
                        const std::uint32_t* ext, std::uint32_t wrap, double step, double* out,
                        const std::int64_t* ostr, const ResidualModel* prior) {
  const TileMode m = tile_mode(p, end, step);
  switch (m.predictor) {
    case kPredCubic:
      return decode_batched<kPredCubic>(p, end, ndim, ext, wrap, m, out, ostr, prior);
    case kPredEno:
      return decode_batched<kPredEno>(p, end, ndim, ext, wrap, m, out, ostr, prior);
    default:
      return decode_batched<kPredLinear>(p, end, ndim, ext, wrap, m, out, ostr, prior);
  }
}

void decode_tile_stream_reference(const unsigned char* p, const unsigned char* end,
                                  std::uint32_t ndim, const std::uint32_t* ext, std::uint32_t wrap,
                                  double step, double* out, const std::int64_t* ostr,
                                  const ResidualModel* prior) {
  const TileMode m = tile_mode(p, end, step);
  RangeDecoder rd(p + 1, end);
  ResidualModel model;
  if (prior)
    model = *prior;
  else
    model.reset();
  ResidualContext ctx{0, 0, 0, 0};
  interp_order(ndim, ext, ostr, m.predictor, wrap, out,
               [&](std::int64_t, double pred, int level, double diff, bool has) {
                 return decode_node(rd, model, ctx, pred, level, diff, has, m.steps[level],
                                    m.inv[level]);
               });
}

}  // namespace hjtab::runtime::detail
