// The AS-MPC hot loop for 3-D tables with multilinear interpolation: kW points at a time in
// portable GCC/Clang vector types, reading a raw table directly or a per-step patch of nodes.
#include <cstdlib>
#include <cstring>
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define HJT_SCAN_AVX2 1
#endif

#include "scan_internal.h"

// The vector helpers are inline; the ABI note about 32-byte vector returns does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace hjtab::detail {

namespace {

constexpr int kW = 2;  // SSE2 / NEON width: wider generic vectors spill on baseline x86-64
typedef double VD __attribute__((vector_size(8 * kW)));
typedef std::int64_t VL __attribute__((vector_size(8 * kW)));
typedef std::int32_t VI __attribute__((vector_size(4 * kW)));

constexpr std::uint32_t kSlots = 4;            // concurrent steps served by patches
constexpr std::uint64_t kMaxPatch = 1u << 16;  // nodes per patch (512 KiB)
constexpr double kMargin = 1e-7;               // cells of slack on the per-step bounds

}  // namespace

// A patch: the table's nodes over the step's bounding box, periodic axes unwrapped and
// non-periodic axes extended by their boundary nodes, so the kernel never wraps or clips.
struct PatchSlot {
  int busy;  // __atomic try-lock: a step holds the slot while it fills and reads it
  bool valid;
  std::int64_t origin[3];
  std::uint32_t ext[3];
  std::uint64_t generation;
  double* values;
  std::uint32_t* map[3];   // table node index of each patch index, per axis
  std::uint32_t* blk[3];   // its block along the axis (TILED / BLOCKQ fills), scratch
  std::uint32_t* loc[3];   // its index inside that block
  std::uint32_t* bext[3];  // that block's extent (edge blocks are clipped in BLOCKQ)
  hjt_cache* cache;        // private tile cache for TILED situations
  bool memo;               // the cache outnumbers the tiles one fill touches: pointers stay valid
};

struct Fast3 {
  double* emin;  // cloud_count * state_dim: endpoint ranges, for the per-step bounds
  double* emax;
  double* rxy;  // cloud_count: max planar radius (SE(2) clouds)
  std::uint32_t max_ext[3];
  bool patch;
  PatchSlot slots[kSlots];
};

namespace {

struct KAxis {
  double a, b, c;  // t = a + b e1 + c e2 in node-index units of the array read
  const double* e1;
  const double* e2;
  double top, cell_max;  // memory clamp [0, top], cells 0..cell_max
  double glo, ghi, h;    // the grid's box in the same units (outside distance), spacing
};

struct KArgs {
  KAxis ax[3];
  std::int64_t s0, s1;  // strides of axes 0 and 1 (axis 2 is contiguous)
  double ds0, ds1;      // the same as doubles (index arithmetic in double lanes is exact)
  const double* cost;
  double cw, vw, slope;
  std::uint32_t P;
};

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
  std::uint32_t j0 = 0;
  for (; j0 + kW <= k.P; j0 += kW) {
    for (int a = 0; a < 3; ++a) in[2 * a] = k.ax[a].e1 + j0, in[2 * a + 1] = k.ax[a].e2 + j0;
    in[6] = k.cost + j0;
    lanes<T, Out, Store>(c, k, v, f, obstacles, in, j0, kW, best_v, best_j, scores);
  }
  if (j0 < k.P) {  // the tail, padded with copies of the last point
    double pad[7][kW];
    const std::uint32_t valid = k.P - j0;
    for (int q = 0; q < 7; ++q) {
      const double* src = q < 6 ? (q % 2 ? k.ax[q / 2].e2 : k.ax[q / 2].e1) : k.cost;
      for (int l = 0; l < kW; ++l)
        pad[q][l] = src[j0 + (static_cast<std::uint32_t>(l) < valid ? l : valid - 1)];
      in[q] = pad[q];
    }
    lanes<T, Out, Store>(c, k, v, f, obstacles, in, j0, valid, best_v, best_j, scores);
  }
  Best best;
  for (int l = 0; l < kW; ++l) {
    const auto j = static_cast<std::uint32_t>(best_j[l]);
    if (best_v[l] < best.value || (best_v[l] == best.value && j < best.index))
      best.value = best_v[l], best.index = j;
  }
  return best;
}

#ifdef HJT_SCAN_AVX2
// The same lane body, 4 points at a time with AVX2 (no FMA, so every sum rounds as above). The
// two nodes along the contiguous axis are one 16-byte load; 4 such pairs are transposed into
// the lower and upper corner vectors.
template <typename T>
__attribute__((target("avx2"))) inline __m128d pair(const T* p) {
  if constexpr (sizeof(T) == 8)
    return _mm_loadu_pd(reinterpret_cast<const double*>(p));
  else
    return _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(p))));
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

// Shapes of the three forms: generic; SE(2) (axes 0, 1 rotate the same pair, axis 2 has one
// input and c = 0); one input each with c = 0 (translation clouds). A dropped term c e2 is
// +-0 there, so every shape gives the generic sums.
enum Shape { kShapeGeneric = 0, kShapeSe2 = 1, kShapeSingle = 2 };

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
    for (std::uint32_t l = 0; l < valid; ++l) {
      const std::uint32_t j = j0 + l;
      if (obstacles)
        sc[l] += penalties(c, f.ox.a + f.ox.b * f.ox.e1[j] + f.ox.c * f.ox.e2[j],
                           f.oy.a + f.oy.b * f.oy.e1[j] + f.oy.c * f.oy.e2[j]);
      if (Store) scores[j] = sc[l];
    }
    for (std::uint32_t l = valid; l < 4; ++l) sc[l] = INFINITY;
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
  for (int a = 0; a < 3; ++a) in[2 * a] = k.ax[a].e1, in[2 * a + 1] = k.ax[a].e2;
  in[6] = k.cost;
  std::uint32_t j0 = 0;
  for (; j0 + 4 <= k.P; j0 += 4)
    lanes4<T, Out, Store, S>(c, k, v, f, obstacles, in, j0, j0, 4, best_v, best_j, scores);
  if (j0 < k.P) {  // the tail, padded with copies of the last point
    double pad[7][4];
    const double* tail[7];
    const std::uint32_t valid = k.P - j0;
    for (int q = 0; q < 7; ++q) {
      for (std::uint32_t l = 0; l < 4; ++l) pad[q][l] = in[q][j0 + (l < valid ? l : valid - 1)];
      tail[q] = pad[q];
    }
    lanes4<T, Out, Store, S>(c, k, v, f, obstacles, tail, 0, j0, valid, best_v, best_j, scores);
  }
  alignas(32) double bv[4], bj[4];
  _mm256_store_pd(bv, best_v);
  _mm256_store_pd(bj, best_j);
  Best best;
  for (int l = 0; l < 4; ++l) {
    const auto j = static_cast<std::uint32_t>(bj[l]);
    if (bv[l] < best.value || (bv[l] == best.value && j < best.index))
      best.value = bv[l], best.index = j;
  }
  return best;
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

// Whether this CPU runs the AVX2 kernel (tests may turn it off to check the portable one).
bool g_use_avx2 = [] {
#ifdef HJT_SCAN_AVX2
  return __builtin_cpu_supports("avx2") != 0;
#else
  return false;
#endif
}();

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
  if (g_use_avx2) {
    const KAxis* a = k.ax;
    const bool single = a[0].e1 == a[0].e2 && a[1].e1 == a[1].e2 && a[2].e1 == a[2].e2 &&
                        a[0].c == 0 && a[1].c == 0 && a[2].c == 0;
    const bool se2 = a[0].e1 == a[1].e1 && a[0].e2 == a[1].e2 && a[2].e1 == a[2].e2 && a[2].c == 0;
    if (single) return shaped<T, kShapeSingle>(c, k, v, f, out, scores);
    if (se2) return shaped<T, kShapeSe2>(c, k, v, f, out, scores);
    return shaped<T, kShapeGeneric>(c, k, v, f, out, scores);
  }
#endif
  if (scores)
    return out ? kernel<T, true, true>(c, k, v, f, scores)
               : kernel<T, false, true>(c, k, v, f, scores);
  return out ? kernel<T, true, false>(c, k, v, f, scores)
             : kernel<T, false, false>(c, k, v, f, scores);
}

// Adds w times situation `sit`'s nodes over the patch to out (first: stores them).
void fill_member(const hjt_controller* c, PatchSlot& p, std::uint32_t sit, double w, bool first) {
  const hjt_table* t = c->table;
  const ValueArray& va = t->values[sit];
  const std::uint32_t* m0 = p.map[0];
  const std::uint32_t* m1 = p.map[1];
  const std::uint32_t* m2 = p.map[2];
  const std::uint32_t e2 = p.ext[2];
  double* out = p.values;
  auto put = [&](std::uint32_t i, double x) { out[i] = first ? w * x : out[i] + w * x; };
  // TILED: bext holds each index's run of equal blocks along its axis; runs[k] counts them. The
  // cache holds more slots than a patch touches tiles, so memoised pointers stay valid.
  constexpr std::uint32_t kMemo = 64;
  const double* memo[kMemo] = {};
  std::uint32_t runs[3] = {1, 1, 1};
  if (va.codec == HJT_CODEC_TILED)
    for (int k = 0; k < 3; ++k) {
      p.bext[k][0] = 0;
      for (std::uint32_t i = 1; i < p.ext[k]; ++i)
        p.bext[k][i] = p.bext[k][i - 1] + (p.blk[k][i] != p.blk[k][i - 1]);
      runs[k] = p.bext[k][p.ext[k] - 1] + 1;
    }
  for (std::uint32_t i0 = 0; i0 < p.ext[0]; ++i0)
    for (std::uint32_t i1 = 0; i1 < p.ext[1]; ++i1, out += e2) {
      const std::uint64_t row = m0[i0] * t->strides[0] + m1[i1] * t->strides[1];
      if (va.codec == HJT_CODEC_RAW_F64) {
        const double* d = static_cast<const double*>(va.data) + row;
        for (std::uint32_t i = 0; i < e2; ++i) put(i, d[m2[i]]);
      } else if (va.codec == HJT_CODEC_RAW_F32) {
        const float* d = static_cast<const float*>(va.data) + row;
        for (std::uint32_t i = 0; i < e2; ++i) put(i, static_cast<double>(d[m2[i]]));
      } else if (va.codec == HJT_CODEC_TILED) {  // each tile looked up once per fill (memo)
        const std::uint32_t B1 = va.block[1], B2 = va.block[2];
        const std::uint64_t tile01 =
            p.blk[0][i0] * va.block_stride[0] + p.blk[1][i1] * va.block_stride[1];
        const std::uint64_t local01 = (std::uint64_t{p.loc[0][i0]} * B1 + p.loc[1][i1]) * B2;
        const std::uint32_t key01 = (p.bext[0][i0] * runs[1] + p.bext[1][i1]) * runs[2];
        std::uint32_t last = ~0u;
        const double* tile = nullptr;
        for (std::uint32_t i = 0; i < e2; ++i) {
          const std::uint32_t b2 = p.blk[2][i];
          if (b2 != last) {
            const std::uint32_t key = key01 + p.bext[2][i];
            if (key >= kMemo || !p.memo)
              tile = tile_data(t, p.cache, sit, tile01 + b2 * va.block_stride[2]);
            else if (!(tile = memo[key]))
              tile = memo[key] = tile_data(t, p.cache, sit, tile01 + b2 * va.block_stride[2]);
            last = b2;
          }
          put(i, tile[local01 + p.loc[2][i]]);
        }
      } else if (va.codec == HJT_CODEC_BLOCKQ) {  // blockq_node with the divisions done per axis
        const auto* base = static_cast<const unsigned char*>(va.data);
        const std::uint64_t b01 =
            p.blk[0][i0] * va.block_stride[0] + p.blk[1][i1] * va.block_stride[1];
        for (std::uint32_t i = 0; i < e2; ++i) {
          const std::uint64_t b = b01 + p.blk[2][i] * va.block_stride[2];
          std::uint32_t o;
          std::memcpy(&o, base + sizeof(hjt_blockq_header) + b * 4, sizeof o);
          const std::uint64_t local =
              (std::uint64_t{p.loc[0][i0]} * p.bext[1][i1] + p.loc[1][i1]) * p.bext[2][i] +
              p.loc[2][i];
          float b0;
          std::memcpy(&b0, base + o, sizeof b0);
          const std::uint32_t bits = base[o + 4];
          const unsigned char* data = base + o + 5;
          double x;
          if (bits == HJT_BLOCKQ_RAW_BITS) {
            std::memcpy(&x, data + local * 8, sizeof x);
          } else if (bits == 0) {
            x = static_cast<double>(b0);
          } else {
            const std::uint64_t bit = local * bits;
            std::uint64_t word;
            std::memcpy(&word, data + bit / 8,
                        sizeof word);  // the payload's tail pad keeps this inside
            const std::uint64_t q = (word >> (bit % 8)) & ((std::uint64_t{1} << bits) - 1);
            x = static_cast<double>(b0) + va.step * static_cast<double>(q);
          }
          put(i, x);
        }
      } else {
        std::uint32_t g[3] = {m0[i0], m1[i1], 0};
        for (std::uint32_t i = 0; i < e2; ++i) g[2] = m2[i], put(i, node_value(t, p.cache, sit, g));
      }
    }
}

// The patch's nodes: the blend of the controller's situations at the clamped / wrapped indices.
void fill_patch(const hjt_controller* c, PatchSlot& p) {
  const hjt_table* t = c->table;
  for (int k = 0; k < 3; ++k) {
    const RuntimeAxis& a = t->axes[k];
    const std::int64_t n = a.n;
    for (std::uint32_t i = 0; i < p.ext[k]; ++i) {
      std::int64_t g = p.origin[k] + i;
      if (a.periodic)
        g = ((g % n) + n) % n;
      else
        g = g < 0 ? 0 : (g >= n ? n - 1 : g);
      p.map[k][i] = static_cast<std::uint32_t>(g);
    }
  }
  for (std::uint32_t b = 0; b < c->blend_count; ++b) {
    const ValueArray& va = t->values[c->blend_situation[b]];
    if (va.codec == HJT_CODEC_TILED || va.codec == HJT_CODEC_BLOCKQ)
      for (int k = 0; k < 3; ++k)
        for (std::uint32_t i = 0; i < p.ext[k]; ++i) {
          const std::uint32_t g = p.map[k][i], B = va.block[k], bk = g / B,
                              left = t->axes[k].n - bk * B;
          p.blk[k][i] = bk, p.loc[k][i] = g - bk * B, p.bext[k][i] = left < B ? left : B;
        }
    fill_member(c, p, c->blend_situation[b], c->blend_weight[b], b == 0);
  }
}

}  // namespace

hjt_status fast3_create(hjt_controller* c) {
  const hjt_table* t = c->table;
  const CloudView& v = c->cloud;
  const std::uint32_t n = v.h.state_dim, P = v.h.point_count, C = v.h.cloud_count;
  if (t->ndim != 3 || c->options.interpolation != HJT_INTERP_MULTILINEAR ||
      t->node_count >= (1ull << 31) || std::uint64_t{C} * n > (1u << 22))
    return HJT_OK;
  for (std::uint32_t k = 0; k < 3; ++k)
    if (t->axes[k].n < 2) return HJT_OK;
  auto* F = static_cast<Fast3*>(std::calloc(1, sizeof(Fast3)));
  if (!F) return HJT_ERR_NO_MEMORY;
  c->fast3 = F;
  F->emin = static_cast<double*>(std::malloc(std::uint64_t{C} * n * sizeof(double)));
  F->emax = static_cast<double*>(std::malloc(std::uint64_t{C} * n * sizeof(double)));
  F->rxy = static_cast<double*>(std::calloc(C, sizeof(double)));
  if (!F->emin || !F->emax || !F->rxy) return HJT_ERR_NO_MEMORY;
  const bool se2 = v.h.flags == HJT_CLOUD_SE2;
  double width_state[HJT_MAX_DIMS] = {}, rmax = 0.0;
  for (std::uint32_t q = 0; q < C; ++q) {
    for (std::uint32_t d = 0; d < n; ++d) {
      const double* e = v.endpoints(q, d);
      double lo = e[0], hi = e[0];
      for (std::uint32_t j = 1; j < P; ++j) lo = e[j] < lo ? e[j] : lo, hi = e[j] > hi ? e[j] : hi;
      F->emin[q * n + d] = lo;
      F->emax[q * n + d] = hi;
      if (hi - lo > width_state[d]) width_state[d] = hi - lo;
    }
    if (se2) {
      const double* ex = v.endpoints(q, v.h.se2_axes[0]);
      const double* ey = v.endpoints(q, v.h.se2_axes[1]);
      double r2 = 0.0;
      for (std::uint32_t j = 0; j < P; ++j)
        r2 = ex[j] * ex[j] + ey[j] * ey[j] > r2 ? ex[j] * ex[j] + ey[j] * ey[j] : r2;
      F->rxy[q] = std::sqrt(r2);
      rmax = F->rxy[q] > rmax ? F->rxy[q] : rmax;
    }
  }
  // Patch extents bound every step's box: planar axes by the rotated radius, others by ranges.
  std::uint64_t capacity = 1;
  for (std::uint32_t k = 0; k < 3; ++k) {
    const int d = static_cast<int>(c->table_axes[k]);
    const bool planar = se2 && (d == v.h.se2_axes[0] || d == v.h.se2_axes[1]);
    const double width =
        (planar ? 2.0 * rmax : width_state[d]) * t->axes[k].inv_spacing + 2 * kMargin;
    if (!(width < 1e6)) return HJT_OK;
    F->max_ext[k] = static_cast<std::uint32_t>(width) + 3;
    capacity *= F->max_ext[k];
  }
  bool tiled = false, decodable = true;
  for (std::uint32_t s = 0; s < t->situation_count; ++s) {
    const std::uint32_t codec = t->values[s].codec;
    tiled = tiled || codec == HJT_CODEC_TILED;
    decodable = decodable &&
                (codec == HJT_CODEC_RAW_F64 || codec == HJT_CODEC_RAW_F32 ||
                 codec == HJT_CODEC_TILED || codec == HJT_CODEC_BLOCKQ || codec == HJT_CODEC_TT);
  }
  if (capacity > kMaxPatch || !decodable) return HJT_OK;
  // Tile cache per slot: four times the tiles a patch can touch, so a vehicle turning on the
  // spot or drifting across tile borders keeps hitting.
  std::uint64_t tiles = 1;
  for (std::uint32_t s = 0; s < t->situation_count; ++s) {
    const ValueArray& va = t->values[s];
    if (va.codec != HJT_CODEC_TILED) continue;
    std::uint64_t touch = 1;
    for (std::uint32_t k = 0; k < 3; ++k)
      touch *= (F->max_ext[k] + va.block[k] - 2) / va.block[k] + 1;
    tiles = touch > tiles ? touch : tiles;
  }
  const bool memo = tiles + 1 <= 64;  // wrapped rows may touch one block more
  tiles = 4 * tiles < 128 ? 4 * tiles : 128;
  for (PatchSlot& p : F->slots) {
    p.values = static_cast<double*>(std::malloc(capacity * sizeof(double)));
    bool ok = true;
    for (std::uint32_t k = 0; k < 3; ++k) {
      std::uint32_t** arrays[4] = {&p.map[k], &p.blk[k], &p.loc[k], &p.bext[k]};
      for (std::uint32_t** a : arrays)
        *a = static_cast<std::uint32_t*>(std::malloc(F->max_ext[k] * sizeof(std::uint32_t)));
      ok = ok && p.map[k] && p.blk[k] && p.loc[k] && p.bext[k];
    }
    if (tiled) p.cache = cache_create(t, static_cast<std::uint32_t>(tiles));
    p.memo = memo;
    if (!p.values || !ok || (tiled && !p.cache)) return HJT_ERR_NO_MEMORY;
  }
  F->patch = true;
  return HJT_OK;
}

void fast3_destroy(hjt_controller* c) {
  Fast3* F = c->fast3;
  if (!F) return;
  for (PatchSlot& p : F->slots) {
    std::free(p.values);
    for (int k = 0; k < 3; ++k)
      std::free(p.map[k]), std::free(p.blk[k]), std::free(p.loc[k]), std::free(p.bext[k]);
    cache_destroy(p.cache);
  }
  std::free(F->emin);
  std::free(F->emax);
  std::free(F->rxy);
  std::free(F);
  c->fast3 = nullptr;
}

bool fast3_use_simd(bool on) {
  const bool was = g_use_avx2;
#ifdef HJT_SCAN_AVX2
  g_use_avx2 = on && __builtin_cpu_supports("avx2") != 0;
#else
  (void)on;
#endif
  return was;
}

int fast3_scan(const hjt_controller* c, std::uint32_t cloud, const Frame& f, Best& best,
               double* scores) {
  Fast3* F = c->fast3;
  if (!F) return kFastNone;
  const hjt_table* t = c->table;
  const CloudView& v = c->cloud;
  const std::uint32_t n = v.h.state_dim;
  const double* ends0 = v.endpoints(cloud, 0);
  KArgs k;
  double tmin[3], tmax[3];
  bool out = false, seam = false;
  for (int a = 0; a < 3; ++a) {
    const RuntimeAxis& ra = t->axes[a];
    const Form& fm = f.table[a];
    KAxis& x = k.ax[a];
    x.a = (fm.a - ra.lo) * ra.inv_spacing;
    x.b = fm.b * ra.inv_spacing;
    x.c = fm.c * ra.inv_spacing;
    x.e1 = fm.e1;
    x.e2 = fm.e2;
    x.h = ra.spacing;
    if (!(std::fabs(x.a) < 1e9)) return kFastNone;  // far off the grid: the general scan
    const double nn = ra.n;
    if (ra.periodic) x.a -= nn * std::floor(x.a / nn);  // once per step: the base wraps to [0, n)
    double lo, hi;
    if (fm.e1 != fm.e2) {  // rotated planar coordinate: |b e1 + c e2| <= |(b, c)| r
      const double half = std::sqrt(x.b * x.b + x.c * x.c) * F->rxy[cloud];
      lo = x.a - half, hi = x.a + half;
    } else {
      const std::uint64_t d = static_cast<std::uint64_t>(fm.e1 - ends0) / v.h.point_count;
      const double s = x.b + x.c, p = s * F->emin[cloud * n + d], q = s * F->emax[cloud * n + d];
      lo = x.a + (p < q ? p : q), hi = x.a + (p < q ? q : p);
    }
    lo -= kMargin, hi += kMargin;
    if (ra.periodic) {
      if (hi > nn - 1 && lo - nn >= 0) x.a -= nn, lo -= nn, hi -= nn;
      if (lo < 0 && hi + nn <= nn - 1) x.a += nn, lo += nn, hi += nn;
      seam = seam || lo < 0 || hi > nn - 1;
      x.glo = -INFINITY, x.ghi = INFINITY;
    } else {
      out = out || lo < 0 || hi > nn - 1;
      x.glo = 0.0, x.ghi = nn - 1;
    }
    x.top = nn - 1, x.cell_max = nn - 2;
    tmin[a] = lo, tmax[a] = hi;
  }
  k.s0 = static_cast<std::int64_t>(t->strides[0]);
  k.s1 = static_cast<std::int64_t>(t->strides[1]);
  k.ds0 = static_cast<double>(k.s0), k.ds1 = static_cast<double>(k.s1);
  k.cost = v.cost(cloud);
  k.cw = c->options.cost_weight;
  k.vw = c->options.value_weight;
  k.slope = t->outside_slope;
  k.P = v.h.point_count;
  if (c->raw && c->blend_count == 1 && !seam) {
    const ValueArray& va = t->values[c->blend_situation[0]];
    best = va.codec == HJT_CODEC_RAW_F64
               ? run(c, k, static_cast<const double*>(va.data), f, out, scores)
               : run(c, k, static_cast<const float*>(va.data), f, out, scores);
    return kFastDirect;
  }
  if (!F->patch) return kFastNone;
  std::int64_t origin[3];
  std::uint32_t ext[3];
  for (int a = 0; a < 3; ++a) {
    origin[a] = static_cast<std::int64_t>(std::floor(tmin[a]));
    const std::int64_t e = static_cast<std::int64_t>(std::floor(tmax[a])) - origin[a] + 2;
    if (e < 2 || e > F->max_ext[a]) return kFastNone;
    ext[a] = static_cast<std::uint32_t>(e);
  }
  PatchSlot* p = nullptr;
  for (PatchSlot& s : F->slots)
    if (!__atomic_exchange_n(&s.busy, 1, __ATOMIC_ACQUIRE)) {
      p = &s;
      break;
    }
  if (!p) return kFastNone;  // more concurrent steps than slots: the general scan
  const bool same = p->valid && p->generation == c->blend_generation &&
                    std::memcmp(p->origin, origin, sizeof origin) == 0 &&
                    std::memcmp(p->ext, ext, sizeof ext) == 0;
  if (!same) {
    std::memcpy(p->origin, origin, sizeof origin);
    std::memcpy(p->ext, ext, sizeof ext);
    p->generation = c->blend_generation;
    fill_patch(c, *p);
    p->valid = true;
  }
  for (int a = 0; a < 3; ++a) {
    KAxis& x = k.ax[a];
    const double o = static_cast<double>(origin[a]);
    x.a -= o, x.glo -= o, x.ghi -= o;
    x.top = ext[a] - 1.0, x.cell_max = ext[a] - 2.0;
  }
  k.s0 = std::int64_t{ext[1]} * ext[2];
  k.s1 = ext[2];
  k.ds0 = static_cast<double>(k.s0), k.ds1 = static_cast<double>(k.s1);
  best = run(c, k, static_cast<const double*>(p->values), f, out, scores);
  __atomic_store_n(&p->busy, 0, __ATOMIC_RELEASE);
  return kFastPatch;
}

}  // namespace hjtab::detail
