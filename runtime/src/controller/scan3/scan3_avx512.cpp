// The 3-D scan kernel with AVX-512F, 8 points at a time: the AVX2 kernel's lane body on 512-bit
// vectors (no FMA, so every sum rounds as the scalar code). Chosen at load time where the CPU has
// it.
#include <cstring>

#include "controller/scan3/scan3_kernel.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include "controller/scan3/scan3_avx512_common.h"

namespace hjtab::runtime::detail {

namespace {

template <typename T>
HJT_AVX512 inline __m128d pair(const T* p) {
  if constexpr (sizeof(T) == 8)
    return _mm_loadu_pd(reinterpret_cast<const double*>(p));
  else
    return _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}

HJT_AVX512 inline __m512d insert(__m512d x, __m128d p, int lane) {
  const __m512 xs = _mm512_castpd_ps(x);
  const __m128 ps = _mm_castpd_ps(p);
  switch (lane) {
    case 1:
      return _mm512_castps_pd(_mm512_insertf32x4(xs, ps, 1));
    case 2:
      return _mm512_castps_pd(_mm512_insertf32x4(xs, ps, 2));
    default:
      return _mm512_castps_pd(_mm512_insertf32x4(xs, ps, 3));
  }
}

// Nodes o and o + 1 of 8 points (pointers p[0..7]) as the lower and upper corner vectors.
template <typename T>
HJT_AVX512 inline void corners(const T* const* p, std::int64_t o, __m512d& lo, __m512d& hi) {
  __m512d x = _mm512_castpd128_pd512(pair(p[0] + o));  // a c e g pairs
  __m512d y = _mm512_castpd128_pd512(pair(p[1] + o));  // b d f h pairs
  x = insert(x, pair(p[2] + o), 1), y = insert(y, pair(p[3] + o), 1);
  x = insert(x, pair(p[4] + o), 2), y = insert(y, pair(p[5] + o), 2);
  x = insert(x, pair(p[6] + o), 3), y = insert(y, pair(p[7] + o), 3);
  lo = _mm512_unpacklo_pd(x, y);
  hi = _mm512_unpackhi_pd(x, y);
}

HJT_AVX512 inline __m512d lerp(__m512d p, __m512d q, __m512d t) { return lerp512(p, q, t); }

template <int S>
HJT_AVX512 inline __m512d coordinate(const KArgs& k, int a, const double* const* in,
                                     std::uint32_t off) {
  const KAxis& x = k.ax[a];
  const __m512d e1 = _mm512_loadu_pd(in[S == kShapeSe2 && a == 1 ? 0 : 2 * a] + off);
  const __m512d t = _mm512_add_pd(_mm512_set1_pd(x.a), _mm512_mul_pd(_mm512_set1_pd(x.b), e1));
  if (S == kShapeSingle || (S == kShapeSe2 && a == 2)) return t;
  const __m512d e2 = _mm512_loadu_pd(in[S == kShapeSe2 && a == 1 ? 1 : 2 * a + 1] + off);
  return _mm512_add_pd(t, _mm512_mul_pd(_mm512_set1_pd(x.c), e2));
}

template <typename T, bool Out, bool Store, int S>
HJT_AVX512 inline void lanes8(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f,
                              bool obstacles, const double* const* in, std::uint32_t off,
                              std::uint32_t j0, std::uint32_t valid, __m512d& best_v,
                              __m512d& best_j, double* scores) {
  __m512d w[3], cf[3], out2 = _mm512_setzero_pd();
  const __m512d zero = _mm512_setzero_pd();
  for (int a = 0; a < 3; ++a) {
    const KAxis& x = k.ax[a];
    const __m512d t = coordinate<S>(k, a, in, off);
    const __m512d tc = Out ? _mm512_min_pd(_mm512_max_pd(t, zero), _mm512_set1_pd(x.top)) : t;
    if (Out) {
      const __m512d g =
          _mm512_min_pd(_mm512_max_pd(t, _mm512_set1_pd(x.glo)), _mm512_set1_pd(x.ghi));
      const __m512d e = _mm512_mul_pd(_mm512_sub_pd(t, g), _mm512_set1_pd(x.h));
      out2 = _mm512_add_pd(out2, _mm512_mul_pd(e, e));
    }
    const __m512d cd =
        _mm512_min_pd(_mm512_roundscale_pd(tc, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC),
                      _mm512_set1_pd(x.cell_max));
    w[a] = _mm512_sub_pd(tc, cd);
    cf[a] = cd;
  }
  const __m256i idx =
      _mm512_cvttpd_epi32(_mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(cf[0], _mm512_set1_pd(k.ds0)),
                                                      _mm512_mul_pd(cf[1], _mm512_set1_pd(k.ds1))),
                                        cf[2]));
  alignas(32) std::int32_t ix[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(ix), idx);
  // Even points go to x, odd to y, so the order after unpacking is a b c d e f g h.
  const T* p[8] = {v + ix[0], v + ix[1], v + ix[2], v + ix[3],
                   v + ix[4], v + ix[5], v + ix[6], v + ix[7]};
  const std::int64_t s0 = k.s0, s1 = k.s1, s01 = k.s0 + k.s1;
  __m512d c000, c001, c100, c101, c010, c011, c110, c111;
  corners(p, 0, c000, c001);
  corners(p, s0, c100, c101);
  corners(p, s1, c010, c011);
  corners(p, s01, c110, c111);
  const __m512d q00 = lerp(c000, c100, w[0]), q10 = lerp(c010, c110, w[0]);
  const __m512d q01 = lerp(c001, c101, w[0]), q11 = lerp(c011, c111, w[0]);
  __m512d val = lerp(lerp(q00, q10, w[1]), lerp(q01, q11, w[1]), w[2]);
  if (Out) {
    const __mmask8 outside = _mm512_cmp_pd_mask(out2, zero, _CMP_GT_OQ);
    const __m512d plus =
        _mm512_add_pd(val, _mm512_mul_pd(_mm512_set1_pd(k.slope), _mm512_sqrt_pd(out2)));
    val = _mm512_mask_blend_pd(outside, val, plus);
  }
  __m512d s = _mm512_add_pd(_mm512_mul_pd(_mm512_set1_pd(k.cw), _mm512_loadu_pd(in[6] + off)),
                            _mm512_mul_pd(_mm512_set1_pd(k.vw), val));
  if (obstacles || valid < 8 || Store) {
    alignas(64) double sc[8];
    _mm512_store_pd(sc, s);
    finish_lanes<Store, 8>(c, f, obstacles, sc, valid, [&](std::uint32_t l) { return j0 + l; },
                           scores);
    s = _mm512_load_pd(sc);
  }
  const __m512d j =
      _mm512_add_pd(_mm512_set1_pd(static_cast<double>(j0)), _mm512_set_pd(7, 6, 5, 4, 3, 2, 1, 0));
  const __mmask8 better = _mm512_cmp_pd_mask(s, best_v, _CMP_LT_OQ);
  best_v = _mm512_mask_blend_pd(better, best_v, s);
  best_j = _mm512_mask_blend_pd(better, best_j, j);
}

template <typename T, bool Out, bool Store, int S>
HJT_AVX512 Best kernel8(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f,
                        double* scores) {
  const bool obstacles = c->obstacle_count > 0 && f.planar;
  __m512d best_v = _mm512_set1_pd(INFINITY), best_j = _mm512_setzero_pd();
  const double* in[7];
  kernel_inputs(k, in);
  std::uint32_t j0 = 0;
  for (; j0 + 8 <= k.P; j0 += 8)
    lanes8<T, Out, Store, S>(c, k, v, f, obstacles, in, j0, j0, 8, best_v, best_j, scores);
  if (j0 < k.P) {
    double pad[7][8];
    const double* tail[7];
    const std::uint32_t valid = pad_tail(in, j0, k.P, pad, tail);
    lanes8<T, Out, Store, S>(c, k, v, f, obstacles, tail, 0, j0, valid, best_v, best_j, scores);
  }
  alignas(64) double bv[8], bj[8];
  _mm512_store_pd(bv, best_v);
  _mm512_store_pd(bj, best_j);
  return best_of_lanes(bv, bj);
}

template <typename T, int S>
Best shaped(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f, bool out,
            double* scores) {
  if (scores)
    return out ? kernel8<T, true, true, S>(c, k, v, f, scores)
               : kernel8<T, false, true, S>(c, k, v, f, scores);
  return out ? kernel8<T, true, false, S>(c, k, v, f, scores)
             : kernel8<T, false, false, S>(c, k, v, f, scores);
}

template <typename T>
Best dispatch(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f, bool out,
              double* scores) {
  switch (kernel_shape(k)) {
    case kShapeSingle:
      return shaped<T, kShapeSingle>(c, k, v, f, out, scores);
    case kShapeSe2:
      return shaped<T, kShapeSe2>(c, k, v, f, out, scores);
    default:
      return shaped<T, kShapeGeneric>(c, k, v, f, out, scores);
  }
}

}  // namespace

bool scan3_avx512_available() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") != 0;
}

Best scan3_avx512(const hjt_controller* c, const KArgs& k, const double* v, const Frame& f,
                  bool out, double* scores) {
  return dispatch(c, k, v, f, out, scores);
}

Best scan3_avx512(const hjt_controller* c, const KArgs& k, const float* v, const Frame& f, bool out,
                  double* scores) {
  return dispatch(c, k, v, f, out, scores);
}

}  // namespace hjtab::runtime::detail

#else

namespace hjtab::runtime::detail {
bool scan3_avx512_available() { return false; }
Best scan3_avx512(const hjt_controller*, const KArgs&, const double*, const Frame&, bool, double*) {
  return {};
}
Best scan3_avx512(const hjt_controller*, const KArgs&, const float*, const Frame&, bool, double*) {
  return {};
}
Best scan3_grouped_avx512(const hjt_controller*, const KArgs&, const double*, const Frame&,
                          double*) {
  return {};
}
Best scan3_grouped_avx512(const hjt_controller*, const KArgs&, const float*, const Frame&,
                          double*) {
  return {};
}
}  // namespace hjtab::runtime::detail

#endif
