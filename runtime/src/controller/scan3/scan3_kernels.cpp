// The AS-MPC scan kernels for 3-D multilinear tables: kW points at a time in portable GCC/Clang
// vector types, or 4 at a time with AVX2 where the CPU has it (chosen at load time).
#include <cstring>
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define HJT_SCAN_AVX2 1
#endif

#include "controller/scan3/scan3_kernel.h"

// The vector helpers are inline; the ABI note about 32-byte vector returns does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace hjtab::runtime::detail {

namespace {

constexpr int kW = 2;  // SSE2 / NEON width: wider generic vectors spill on baseline x86-64
typedef double VD __attribute__((vector_size(8 * kW)));
typedef std::int64_t VL __attribute__((vector_size(8 * kW)));
typedef std::int32_t VI __attribute__((vector_size(4 * kW)));

inline VD load(const double* p) {
  VD v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline VD vmin(VD a, VD b) { return a < b ? a : b; }
inline VD vmax(VD a, VD b) { return a > b ? a : b; }

// Lane body for points j0 .. j0 + kW - 1 read from in[0..5] (e1, e2 per axis) and in[6] (cost);
// lanes at or past `valid` score +inf.
template <typename T, bool Out, bool Store>
inline void lanes(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f,
                  bool obstacles, const double* const* in, std::uint32_t j0, std::uint32_t valid,
                  VD& best_v, VL& best_j, double* scores) {
  VD w[3], cf[3], out2 = {};
  for (int a = 0; a < 3; ++a) {
    const KAxis& x = k.ax[a];
    const VD t = x.a + x.b * load(in[2 * a]) + x.c * load(in[2 * a + 1]);
    const VD tc = vmin(vmax(t, VD{} + 0.0), VD{} + x.top);
    if (Out) {
      const VD e = (t - vmin(vmax(t, VD{} + x.glo), VD{} + x.ghi)) * x.h;
      out2 += e * e;
    }
    const VD cd =
        vmin(__builtin_convertvector(__builtin_convertvector(tc, VI), VD), VD{} + x.cell_max);
    w[a] = tc - cd;
    cf[a] = cd;
  }
  const VI idx = __builtin_convertvector(
      cf[0] * static_cast<double>(k.s0) + cf[1] * static_cast<double>(k.s1) + cf[2], VI);
  const std::int64_t s0 = k.s0, s1 = k.s1, s01 = k.s0 + k.s1;
  const T* p0 = v + idx[0];
  const T* p1 = v + idx[1];
  auto at = [&](std::int64_t o) -> VD {
    return VD{static_cast<double>(p0[o]), static_cast<double>(p1[o])};
  };
  const VD c000 = at(0), c001 = at(1), c100 = at(s0), c101 = at(s0 + 1);
  const VD c010 = at(s1), c011 = at(s1 + 1), c110 = at(s01), c111 = at(s01 + 1);
  // Axis by axis in the order of the general kernel (axis 0 first), so the sums agree.
  const VD q00 = c000 + w[0] * (c100 - c000), q10 = c010 + w[0] * (c110 - c010);
  const VD q01 = c001 + w[0] * (c101 - c001), q11 = c011 + w[0] * (c111 - c011);
  const VD r0 = q00 + w[1] * (q10 - q00), r1 = q01 + w[1] * (q11 - q01);
  VD val = r0 + w[2] * (r1 - r0);
  if (Out)
    for (int l = 0; l < kW; ++l)
      if (out2[l] > 0) val[l] += k.slope * std::sqrt(out2[l]);
  VD s = k.cw * load(in[6]) + k.vw * val;
  if (obstacles)
    for (std::uint32_t l = 0; l < valid; ++l) {
      const std::uint32_t j = j0 + l;
      s[l] += penalties(c, f.ox.a + f.ox.b * f.ox.e1[j] + f.ox.c * f.ox.e2[j],
                        f.oy.a + f.oy.b * f.oy.e1[j] + f.oy.c * f.oy.e2[j]);
    }
  for (std::uint32_t l = valid; l < static_cast<std::uint32_t>(kW); ++l) s[l] = INFINITY;
  if (Store)
    for (std::uint32_t l = 0; l < valid; ++l) scores[j0 + l] = s[l];
  const VL j = VL{0, 1} + static_cast<std::int64_t>(j0);
  const VL better = s < best_v;
  best_v = better ? s : best_v;
  best_j = better ? j : best_j;
}

template <typename T, bool Out, bool Store>
Best kernel(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f, double* scores) {
  static_assert(kW == 2, "the gather and lane index vectors list 2 lanes");
  const bool obstacles = c->obstacle_count > 0 && f.planar;
  VD best_v = VD{} + INFINITY;
  VL best_j = {};
  const double* in[7];
  kernel_inputs(k, in);
  const double* at[7];
  std::uint32_t j0 = 0;
  for (; j0 + kW <= k.P; j0 += kW) {
    for (int q = 0; q < 7; ++q) at[q] = in[q] + j0;
    lanes<T, Out, Store>(c, k, v, f, obstacles, at, j0, kW, best_v, best_j, scores);
  }
  if (j0 < k.P) {
    double pad[7][kW];
    const std::uint32_t valid = pad_tail(in, j0, k.P, pad, at);
    lanes<T, Out, Store>(c, k, v, f, obstacles, at, j0, valid, best_v, best_j, scores);
  }
  double bv[kW], bj[kW];
  for (int l = 0; l < kW; ++l) bv[l] = best_v[l], bj[l] = static_cast<double>(best_j[l]);
  return best_of_lanes<kW>(bv, bj);
}

#ifdef HJT_SCAN_AVX2
// The same lane body, 4 points at a time with AVX2 (no FMA, so every sum rounds as above). The
// two nodes along the contiguous axis are one 16-byte load; 4 such pairs are transposed into
// the lower and upper corner vectors.
template <typename T>
__attribute__((target("avx2"))) inline __m128d pair(const T* p) {
  if constexpr (sizeof(T) == 8)
    return _mm_loadu_pd(reinterpret_cast<const double*>(p));
  else  // two floats, 4-aligned: copied, not read through a double pointer
    return _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}

template <typename T>
__attribute__((target("avx2"))) inline void corners(const T* pa, const T* pb, const T* pc,
                                                    const T* pd, __m256d& lo, __m256d& hi) {
  const __m256d x =
      _mm256_insertf128_pd(_mm256_castpd128_pd256(pair(pa)), pair(pc), 1);  // a0 a1 c0 c1
  const __m256d y =
      _mm256_insertf128_pd(_mm256_castpd128_pd256(pair(pb)), pair(pd), 1);  // b0 b1 d0 d1
  lo = _mm256_unpacklo_pd(x, y);
  hi = _mm256_unpackhi_pd(x, y);
}

__attribute__((target("avx2"))) inline __m256d lerp(__m256d p, __m256d q, __m256d t) {
  return _mm256_add_pd(p, _mm256_mul_pd(t, _mm256_sub_pd(q, p)));
}

template <int S>
__attribute__((target("avx2"))) inline __m256d coordinate(const KArgs& k, int a,
                                                          const double* const* in,
                                                          std::uint32_t off) {
  const KAxis& x = k.ax[a];
  const __m256d e1 = _mm256_loadu_pd(in[S == kShapeSe2 && a == 1 ? 0 : 2 * a] + off);
  const __m256d t = _mm256_add_pd(_mm256_set1_pd(x.a), _mm256_mul_pd(_mm256_set1_pd(x.b), e1));
  if (S == kShapeSingle || (S == kShapeSe2 && a == 2)) return t;
  const __m256d e2 = _mm256_loadu_pd(in[S == kShapeSe2 && a == 1 ? 1 : 2 * a + 1] + off);
  return _mm256_add_pd(t, _mm256_mul_pd(_mm256_set1_pd(x.c), e2));
}

template <typename T, bool Out, bool Store, int S>
__attribute__((target("avx2"))) inline void lanes4(const hjt_controller* c, const KArgs& k,
                                                   const T* v, const Frame& f, bool obstacles,
                                                   const double* const* in, std::uint32_t off,
                                                   std::uint32_t j0, std::uint32_t valid,
                                                   __m256d& best_v, __m256d& best_j,
                                                   double* scores) {
  __m256d w[3], cf[3], out2 = _mm256_setzero_pd();
  const __m256d zero = _mm256_setzero_pd();
  for (int a = 0; a < 3; ++a) {
    const KAxis& x = k.ax[a];
    const __m256d t = coordinate<S>(k, a, in, off);
    // Without Out the step's bounds put every t inside [kMargin, top - kMargin]: no clamp needed.
    const __m256d tc = Out ? _mm256_min_pd(_mm256_max_pd(t, zero), _mm256_set1_pd(x.top)) : t;
    if (Out) {
      const __m256d g =
          _mm256_min_pd(_mm256_max_pd(t, _mm256_set1_pd(x.glo)), _mm256_set1_pd(x.ghi));
      const __m256d e = _mm256_mul_pd(_mm256_sub_pd(t, g), _mm256_set1_pd(x.h));
      out2 = _mm256_add_pd(out2, _mm256_mul_pd(e, e));
    }
    // tc >= 0: truncation is the floor
    const __m256d cd = _mm256_min_pd(_mm256_round_pd(tc, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC),
                                     _mm256_set1_pd(x.cell_max));
    w[a] = _mm256_sub_pd(tc, cd);
    cf[a] = cd;
  }
  const __m128i idx =
      _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(cf[0], _mm256_set1_pd(k.ds0)),
                                                      _mm256_mul_pd(cf[1], _mm256_set1_pd(k.ds1))),
                                        cf[2]));
  alignas(16) std::int32_t ix[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(ix), idx);
  const T* pa = v + ix[0];
  const T* pb = v + ix[1];
  const T* pc = v + ix[2];
  const T* pd = v + ix[3];
  const std::int64_t s0 = k.s0, s1 = k.s1, s01 = k.s0 + k.s1;
  __m256d c000, c001, c100, c101, c010, c011, c110, c111;
  corners(pa, pb, pc, pd, c000, c001);
  corners(pa + s0, pb + s0, pc + s0, pd + s0, c100, c101);
  corners(pa + s1, pb + s1, pc + s1, pd + s1, c010, c011);
  corners(pa + s01, pb + s01, pc + s01, pd + s01, c110, c111);
  const __m256d q00 = lerp(c000, c100, w[0]), q10 = lerp(c010, c110, w[0]);
  const __m256d q01 = lerp(c001, c101, w[0]), q11 = lerp(c011, c111, w[0]);
  __m256d val = lerp(lerp(q00, q10, w[1]), lerp(q01, q11, w[1]), w[2]);
  if (Out) {
    const __m256d outside = _mm256_cmp_pd(out2, zero, _CMP_GT_OQ);
    const __m256d plus =
        _mm256_add_pd(val, _mm256_mul_pd(_mm256_set1_pd(k.slope), _mm256_sqrt_pd(out2)));
    val = _mm256_blendv_pd(val, plus, outside);
  }
  __m256d s = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(k.cw), _mm256_loadu_pd(in[6] + off)),
                            _mm256_mul_pd(_mm256_set1_pd(k.vw), val));
  if (obstacles || valid < 4 || Store) {
    alignas(32) double sc[4];
    _mm256_store_pd(sc, s);
    finish_lanes<Store, 4>(c, f, obstacles, sc, valid, [&](std::uint32_t l) { return j0 + l; },
                           scores);
    s = _mm256_load_pd(sc);
  }
  const __m256d j =
      _mm256_add_pd(_mm256_set1_pd(static_cast<double>(j0)), _mm256_set_pd(3, 2, 1, 0));
  const __m256d better = _mm256_cmp_pd(s, best_v, _CMP_LT_OQ);
  best_v = _mm256_blendv_pd(best_v, s, better);
  best_j = _mm256_blendv_pd(best_j, j, better);
}

template <typename T, bool Out, bool Store, int S>
__attribute__((target("avx2"))) Best kernel4(const hjt_controller* c, const KArgs& k, const T* v,
                                             const Frame& f, double* scores) {
  const bool obstacles = c->obstacle_count > 0 && f.planar;
  __m256d best_v = _mm256_set1_pd(INFINITY), best_j = _mm256_setzero_pd();
  const double* in[7];
  kernel_inputs(k, in);
  std::uint32_t j0 = 0;
  for (; j0 + 4 <= k.P; j0 += 4)
    lanes4<T, Out, Store, S>(c, k, v, f, obstacles, in, j0, j0, 4, best_v, best_j, scores);
  if (j0 < k.P) {
    double pad[7][4];
    const double* tail[7];
    const std::uint32_t valid = pad_tail(in, j0, k.P, pad, tail);
    lanes4<T, Out, Store, S>(c, k, v, f, obstacles, tail, 0, j0, valid, best_v, best_j, scores);
  }
  alignas(32) double bv[4], bj[4];
  _mm256_store_pd(bv, best_v);
  _mm256_store_pd(bj, best_j);
  return best_of_lanes<4>(bv, bj);
}

template <typename T, int S>
Best shaped(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f, bool out,
            double* scores) {
  if (scores)
    return out ? kernel4<T, true, true, S>(c, k, v, f, scores)
               : kernel4<T, false, true, S>(c, k, v, f, scores);
  return out ? kernel4<T, true, false, S>(c, k, v, f, scores)
             : kernel4<T, false, false, S>(c, k, v, f, scores);
}
#endif


// V at point j read from the same array with the same sums (clamped, so valid anywhere).
template <typename T>
double point_value(const KArgs& k, const T* v, std::uint32_t j, bool& outside) {
  double w[3], cf[3], out2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const KAxis& x = k.ax[a];
    const double t = x.a + x.b * x.e1[j] + x.c * x.e2[j];
    const double tc = t < 0.0 ? 0.0 : (t > x.top ? x.top : t);
    const double g = t < x.glo ? x.glo : (t > x.ghi ? x.ghi : t);
    const double e = (t - g) * x.h;
    out2 += e * e;
    double cd = static_cast<double>(static_cast<std::int64_t>(tc));
    cd = cd > x.cell_max ? x.cell_max : cd;
    w[a] = tc - cd;
    cf[a] = cd;
  }
  const T* p = v + static_cast<std::int64_t>(cf[0] * k.ds0 + cf[1] * k.ds1 + cf[2]);
  const std::int64_t s0 = k.s0, s1 = k.s1, s01 = k.s0 + k.s1;
  auto lerp = [](double a, double b, double t) { return a + t * (b - a); };
  const double q00 = lerp(p[0], p[s0], w[0]), q10 = lerp(p[s1], p[s01], w[0]);
  const double q01 = lerp(p[1], p[s0 + 1], w[0]), q11 = lerp(p[s1 + 1], p[s01 + 1], w[0]);
  double val = lerp(lerp(q00, q10, w[1]), lerp(q01, q11, w[1]), w[2]);
  outside = out2 > 0;
  if (outside) val += k.slope * std::sqrt(out2);
  return val;
}

template <typename T>
Best run_kernel(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f, bool out,
                double* scores);

// The scan, then the chosen point's value from the same array (the step reports it).
template <typename T>
Best run(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f, bool out,
         double* scores) {
  Best b = run_kernel(c, k, v, f, out, scores);
  b.table_value = point_value(k, v, b.index, b.outside);
  return b;
}

template <typename T>
Best run_kernel(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f, bool out,
                double* scores) {
#ifdef HJT_SCAN_AVX2
  if (g_scan3_level >= 2)
    return k.grp && !out ? scan3_grouped_avx512(c, k, v, f, scores)
                         : scan3_avx512(c, k, v, f, out, scores);
  if (g_scan3_level == 1) {
    switch (kernel_shape(k)) {
      case kShapeSingle:
        return shaped<T, kShapeSingle>(c, k, v, f, out, scores);
      case kShapeSe2:
        return shaped<T, kShapeSe2>(c, k, v, f, out, scores);
      default:
        return shaped<T, kShapeGeneric>(c, k, v, f, out, scores);
    }
  }
#endif
  // Without SIMD the group scan beats the 2-lane point kernel (8.1 against 11.0 us at 1000
  // points here); AVX2's point kernel is faster than both (4.4 us), so it stays at level 1.
  if (k.grp && !out) return scan3_grouped(c, k, v, f, scores);
  if (scores)
    return out ? kernel<T, true, true>(c, k, v, f, scores)
               : kernel<T, false, true>(c, k, v, f, scores);
  return out ? kernel<T, true, false>(c, k, v, f, scores)
             : kernel<T, false, false>(c, k, v, f, scores);
}

}  // namespace

Best scan3_run(const hjt_controller* c, const KArgs& k, const double* v, const Frame& f, bool out,
               double* scores) {
  return run(c, k, v, f, out, scores);
}

Best scan3_run(const hjt_controller* c, const KArgs& k, const float* v, const Frame& f, bool out,
               double* scores) {
  return run(c, k, v, f, out, scores);
}

// The kernel this CPU runs: 0 portable, 1 AVX2, 2 AVX-512F (tests step it down).
int scan3_max_level() {
#ifdef HJT_SCAN_AVX2
  __builtin_cpu_init();  // this may run as a constructor: the CPU model may not be read yet
  if (scan3_avx512_available()) return 2;
  return __builtin_cpu_supports("avx2") != 0 ? 1 : 0;
#else
  return 0;
#endif
}
int g_scan3_level = scan3_max_level();

}  // namespace hjtab::runtime::detail
