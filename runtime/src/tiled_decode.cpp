// TILED tile decoding. The batched decoder walks interp_order's rows in the same order, but
// predicts a whole row (its nodes depend only on nodes of earlier rows or passes) in vector
// lanes, then range-decodes the row's residuals in one tight serial loop.
#include "tiled_decode.h"

#include <cmath>
#include <cstring>

#include "hjtab/hjt_layout.h"
#include "interp_order.h"
#include "range_decoder.h"

namespace hjtab::detail {
namespace {

constexpr std::uint32_t kRowChunk = 128;  // nodes of a row predicted at once (stack buffers)
constexpr std::int64_t kNoStencil = 2 * (kClasses - 1);  // zero-flag context of a stencil-less node

// Lanes of float64 (GCC vector extensions, no library): two in SSE2 / NEON registers, four
// in AVX2 ones (fill_full_avx2). Element-wise the very IEEE operations of the scalar code, in
// the same order, so each lane equals predict<> bit for bit.
typedef double V2 __attribute__((vector_size(16)));
typedef std::int64_t M2 __attribute__((vector_size(16)));
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"  // V4 lives only inside always-inline code
#endif
typedef double V4 __attribute__((vector_size(32)));
typedef std::int64_t M4 __attribute__((vector_size(32)));

template <class V>
constexpr int kLanes = static_cast<int>(sizeof(V) / sizeof(double));

template <class V>
[[gnu::always_inline]] inline V splat(double x) {
  V v;
  for (int l = 0; l < kLanes<V>; ++l) v[l] = x;
  return v;
}
// The lanes x[l * inner + o].
template <class V>
[[gnu::always_inline]] inline V lanes(const double* x, std::int64_t inner, std::int64_t o) {
  V v;
  for (int l = 0; l < kLanes<V>; ++l) v[l] = x[l * inner + o];
  return v;
}
template <class V, class M>
[[gnu::always_inline]] inline V vabs(V x) {
  return reinterpret_cast<V>(reinterpret_cast<M>(x) & 0x7fffffffffffffffLL);  // = std::fabs
}
template <class V, class M>
[[gnu::always_inline]] inline V select(M m, V x, V y) {
  return reinterpret_cast<V>((reinterpret_cast<M>(x) & m) | (reinterpret_cast<M>(y) & ~m));
}

// predict<P>(a, b, a3, b3, true, true, true, diff, has) on the lanes.
template <int P, class V, class M>
[[gnu::always_inline]] inline V predict_full(V a, V b, V a3, V b3, V& diff) {
  V pred = splat<V>(0.5) * (a + b);
  const V dl = a3 - splat<V>(2.0) * a + b, dr = a - splat<V>(2.0) * b + b3;
  diff = -(dl + dr) * splat<V>(0.0625);
  if (P == kPredCubic) {
    pred += diff;
  } else if (P == kPredEno) {
    const V adl = vabs<V, M>(dl), adr = vabs<V, M>(dr);
    const M smooth = (adl + adr <= splat<V>(0.0)) |
                     ((adl < splat<V>(2.0) * adr) & (adr < splat<V>(2.0) * adl));
    pred += select<V, M>(smooth, diff, splat<V>(-0.125) * select<V, M>(adl < adr, dl, dr));
  }
  return pred;
}

// 2 * context_class(diff, true, inv) on the lanes: the classes are the binary exponent's bins
// [2^-4, 2^-2, 1, 4], so comparisons with those powers of 2 give the same class; a NaN fails
// every comparison and lands in class 4 as its all-ones exponent does.
template <class V, class M>
[[gnu::always_inline]] inline M zero_context(V diff, double inv) {
  const V r = vabs<V, M>(diff * splat<V>(inv));
  const M s = ~(r < splat<V>(0.0625)) + ~(r < splat<V>(0.25)) + ~(r < splat<V>(1.0)) +
              ~(r < splat<V>(4.0));
  return -(s + s);  // each true comparison is -1
}

// Row buffers: prediction, zero-flag context (2 * class), diff (its sign picks the sign context).
struct RowBuffers {
  double pred[kRowChunk];
  std::int64_t zi[kRowChunk];
  double diff[kRowChunk];
};

// interp_order's per-node stencil (edges, wrap seams), written to entry j of the row buffers.
template <int P>
inline void fill_node(const double* x, const Stencil& t, double inv, RowBuffers& r,
                      std::uint32_t j) {
  const double a = x[t.oa];
  const double b = t.hasb ? x[t.ob] : 0.0;
  const double a3 = t.left ? x[t.oa3] : 0.0;
  const double b3 = t.hasb && t.right ? x[t.ob3] : 0.0;
  bool has;
  r.pred[j] = predict<P>(a, b, a3, b3, t.hasb, t.left, t.right, r.diff[j], has);
  r.zi[j] = 2 * context_class(r.diff[j], has, inv);
}

// Entries j0.. j0+m of the row buffers for nodes x[j * inner] (j < m) with the full stencil at
// +-d, +-3d; kInner / kD > 0 fix the row stride / the stencil offset at compile time.
template <int P, int kInner, int kD, class V, class M>
[[gnu::always_inline]] inline void fill_full_lanes(const double* __restrict x, std::int64_t d_rt,
                                                   std::int64_t inner_rt, std::uint32_t m,
                                                   double inv, RowBuffers& __restrict r,
                                                   std::uint32_t j0) {
  const std::int64_t inner = kInner > 0 ? kInner : inner_rt, d = kD > 0 ? kD : d_rt;
  constexpr std::uint32_t kL = kLanes<V>;
  std::uint32_t j = 0;
  for (;; j += kL) {
    if (j + kL > m) {
      if (j == m || m < kL) break;
      j = m - kL;  // the last group overlaps the previous one: same inputs, same results
    }
    const double* y = x + j * inner;
    const V a = lanes<V>(y, inner, -d), b = lanes<V>(y, inner, d);
    const V a3 = lanes<V>(y, inner, -3 * d), b3 = lanes<V>(y, inner, 3 * d);
    V diff;
    const V pred = predict_full<P, V, M>(a, b, a3, b3, diff);
    const M zi = zero_context<V, M>(diff, inv);
    std::memcpy(r.pred + j0 + j, &pred, sizeof pred);
    std::memcpy(r.diff + j0 + j, &diff, sizeof diff);
    std::memcpy(r.zi + j0 + j, &zi, sizeof zi);
    if (j + kL == m) return;
  }
  for (; j < m; ++j) {  // fewer nodes than lanes
    const double* y = x + j * inner;
    bool has;
    double& diff = r.diff[j0 + j];
    r.pred[j0 + j] = predict<P>(y[-d], y[d], y[-3 * d], y[3 * d], true, true, true, diff, has);
    r.zi[j0 + j] = 2 * context_class(diff, true, inv);
  }
}

template <int P, int kInner, int kD>
void fill_full_sse(const double* x, std::int64_t d, std::int64_t inner, std::uint32_t m,
                   double inv, RowBuffers& r, std::uint32_t j0) {
  fill_full_lanes<P, kInner, kD, V2, M2>(x, d, inner, m, inv, r, j0);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define HJT_TILED_AVX2 1
template <int P, int kInner, int kD>
__attribute__((target("avx2"))) void fill_full_avx2(const double* x, std::int64_t d,
                                                    std::int64_t inner, std::uint32_t m,
                                                    double inv, RowBuffers& r, std::uint32_t j0) {
  fill_full_lanes<P, kInner, kD, V4, M4>(x, d, inner, m, inv, r, j0);
}
bool avx2_available() {
  __builtin_cpu_init();  // this may run as a constructor: the CPU model may not be read yet
  return __builtin_cpu_supports("avx2") != 0;
}
bool g_avx2 = avx2_available();
#else
bool g_avx2 = false;
#endif

template <int P, int kInner, int kD>
inline void fill_full(const double* x, std::int64_t d, std::int64_t inner, std::uint32_t m,
                      double inv, RowBuffers& r, std::uint32_t j0) {
#ifdef HJT_TILED_AVX2
  if (g_avx2) return fill_full_avx2<P, kInner, kD>(x, d, inner, m, inv, r, j0);
#endif
  fill_full_sse<P, kInner, kD>(x, d, inner, m, inv, r, j0);
}
template <int P>
class RowDecoder {
 public:
  RowDecoder(const unsigned char* p, const unsigned char* end, const double* steps,
             const double* inv, double* v, const ResidualModel* prior)
      : rd_(p, end), steps_(steps), inv_(inv), v_(v) {
    if (prior)
      model_ = *prior;
    else
      model_.reset();
  }

  void run(std::uint32_t ndim, const std::uint32_t* e, const std::int64_t* str, std::uint32_t wrap);

 private:
  // The residuals of m predicted nodes x[j * inner]: runs of zero flags (nearly every node)
  // in the coder's tight loop, a nonzero residual out of line.
  void decode_row(const RowBuffers& r, std::uint32_t m, double* x, std::int64_t inner,
                  int level) {
    std::uint16_t* zl = &model_.zero[level >= kModelLevels ? kModelLevels - 1 : level][0][0];
    std::uint32_t j = 0;
    while (j < m) {
      double* xj = x + j * inner;
      j = rd_.zero_run(zl, r.zi, j, m, prev_nz_, [&](std::uint32_t i) {
        *xj = r.pred[i] + 0.0;  // = pred + steps[level] * 0, as the encoder computes it
        xj += inner;
      });
      if (j == m) {
        prev_nz_ = 0;
        break;
      }
      *xj = nonzero(r, j, level);
      prev_nz_ = 1;
      ++j;
    }
  }

  // The rest of a residual whose zero flag was 1.
  [[gnu::noinline]] double nonzero(const RowBuffers& r, std::uint32_t j, int level) {
    const ResidualContext ctx{level, static_cast<int>(r.zi[j] >> 1), r.diff[j] > 0, 1};
    std::int64_t q;
    double raw;
    if (!decode_nonzero_select(rd_, model_, ctx, q, raw)) return raw;
    return r.pred[j] + steps_[level] * static_cast<double>(q);
  }

  RangeDecoder rd_;
  ResidualModel model_;
  std::uint32_t prev_nz_ = 0;
  const double* steps_;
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
  g_avx2 = allow && avx2_available();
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
  // The zero flag (nearly every node) inline; the rest of a nonzero residual out of line.
  interp_order(ndim, ext, ostr, m.predictor, wrap, out,
               [&](std::int64_t, double pred, int level, double diff, bool has) {
                 const int cls = context_class(diff, has, m.inv[level]);
                 const int lm = level >= kModelLevels ? kModelLevels - 1 : level;
                 if (rd.bit(model.zero[lm][cls][ctx.prev_nz]) == 0) {
                   ctx.prev_nz = 0;
                   return pred + 0.0;  // = pred + steps[level] * 0, as the encoder computes it
                 }
                 ctx = {level, cls, diff > 0, 1};
                 std::int64_t q;
                 double raw;
                 if (!decode_nonzero(rd, model, ctx, q, raw)) return raw;
                 return pred + m.steps[level] * static_cast<double>(q);
               });
}

}  // namespace hjtab::detail
