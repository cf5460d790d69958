// The TILED decoders' row machinery: predictions of a row's nodes in vector lanes (bit for bit
// predict<>), then its residuals in one serial loop. Shared by tiled_decode.cpp (plain tiles) and
// brick_decode.cpp (layered bricks).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

#include "hjtab/coding/interp_order.h"
#include "hjtab/coding/range_decoder.h"

namespace hjtab::runtime::detail {

using namespace hjtab::coding;  // the code shared with the encoder (hjtab::coding)

// Whether the AVX2 lanes may run (set once from the CPU; tests turn it off).
extern bool g_tiled_avx2;

namespace rows {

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

// Entries j0.. j0+m of the row buffers for m nodes whose four stencil neighbours all exist, in
// lanes: load(j, a, b, a3, b3) reads the lanes of nodes j.., one(j, a, b, a3, b3) the values of
// node j alone (rows shorter than the lanes). Shared by the plain and the brick decoders.
template <int P, class V, class M, class Load, class One>
[[gnu::always_inline]] inline void fill_lanes(std::uint32_t m, double inv,
                                              RowBuffers& __restrict r, std::uint32_t j0,
                                              Load&& load, One&& one) {
  constexpr std::uint32_t kL = kLanes<V>;
  std::uint32_t j = 0;
  for (;; j += kL) {
    if (j + kL > m) {
      if (j == m || m < kL) break;
      j = m - kL;  // the last group overlaps the previous one: same inputs, same results
    }
    V a, b, a3, b3, diff;
    load(j, a, b, a3, b3);
    const V pred = predict_full<P, V, M>(a, b, a3, b3, diff);
    const M zi = zero_context<V, M>(diff, inv);
    std::memcpy(r.pred + j0 + j, &pred, sizeof pred);
    std::memcpy(r.diff + j0 + j, &diff, sizeof diff);
    std::memcpy(r.zi + j0 + j, &zi, sizeof zi);
    if (j + kL == m) return;
  }
  for (; j < m; ++j) {  // fewer nodes than lanes
    double a, b, a3, b3;
    one(j, a, b, a3, b3);
    bool has;
    double& diff = r.diff[j0 + j];
    r.pred[j0 + j] = predict<P>(a, b, a3, b3, true, true, true, diff, has);
    r.zi[j0 + j] = 2 * context_class(diff, true, inv);
  }
}

// fill_lanes for nodes x[j * inner] (j < m) with the full stencil at +-d, +-3d; kInner / kD > 0
// fix the row stride / the stencil offset at compile time.
template <int P, int kInner, int kD, class V, class M>
[[gnu::always_inline]] inline void fill_full_lanes(const double* __restrict x, std::int64_t d_rt,
                                                   std::int64_t inner_rt, std::uint32_t m,
                                                   double inv, RowBuffers& __restrict r,
                                                   std::uint32_t j0) {
  const std::int64_t inner = kInner > 0 ? kInner : inner_rt, d = kD > 0 ? kD : d_rt;
  fill_lanes<P, V, M>(
      m, inv, r, j0,
      [&](std::uint32_t j, V& a, V& b, V& a3, V& b3) __attribute__((always_inline)) {
        const double* y = x + j * inner;
        a = lanes<V>(y, inner, -d), b = lanes<V>(y, inner, d);
        a3 = lanes<V>(y, inner, -3 * d), b3 = lanes<V>(y, inner, 3 * d);
      },
      [&](std::uint32_t j, double& a, double& b, double& a3, double& b3)
          __attribute__((always_inline)) {
            const double* y = x + j * inner;
            a = y[-d], b = y[d], a3 = y[-3 * d], b3 = y[3 * d];
          });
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
#endif

template <int P, int kInner, int kD>
inline void fill_full(const double* x, std::int64_t d, std::int64_t inner, std::uint32_t m,
                      double inv, RowBuffers& r, std::uint32_t j0) {
#ifdef HJT_TILED_AVX2
  if (g_tiled_avx2) return fill_full_avx2<P, kInner, kD>(x, d, inner, m, inv, r, j0);
#endif
  fill_full_sse<P, kInner, kD>(x, d, inner, m, inv, r, j0);
}

// The range decoder and model of one stream, decoding rows of predicted nodes.
class RowResiduals {
 public:
  RowResiduals(const unsigned char* p, const unsigned char* end, const double* steps,
               const ResidualModel* prior)
      : rd_(p, end), steps_(steps) {
    if (prior)
      model_ = *prior;
    else
      model_.reset();
  }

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
};

}  // namespace rows
}  // namespace hjtab::runtime::detail
