// The AVX-512F scan over heading groups: per group, the heading is interpolated once into a window
// of at most 32 planar nodes held in four registers, and each point's bilinear corners are register
// permutes instead of eight loads. Same scores as the point-by-point kernel up to rounding (the
// heading is blended first), same argmin rule (lowest index on ties).
#include "controller/scan3/scan3_group_scan.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))  // else: scan3_avx512.cpp
#include "controller/scan3/scan3_avx512_common.h"

namespace hjtab::runtime::detail {

namespace {

constexpr int kWindow = 32;  // planar nodes a window holds (four 8-lane registers)

struct Window {
  __m512d z[4];
  double x0, y0, w;  // lowest cell on each planar axis, nodes per row
  bool wide;         // more than 16 nodes: two permute tables
};

HJT_AVX512 inline __m512d lerp(__m512d p, __m512d q, __m512d t) { return lerp512(p, q, t); }

HJT_AVX512 inline __m512d look(const Window& win, __m512i i) {
  const __m512d lo = _mm512_permutex2var_pd(win.z[0], i, win.z[1]);
  if (!win.wide) return lo;
  const __m512d hi = _mm512_permutex2var_pd(win.z[2], i, win.z[3]);
  return _mm512_mask_blend_pd(_mm512_test_epi64_mask(i, _mm512_set1_epi64(16)), lo, hi);
}

// The window's nodes (x0 .. x0 + w - 1) x (y0 .. y0 + h - 1), blended in heading at cell c2.
template <typename T>
HJT_AVX512 inline void fill(Window& win, const KArgs& k, const T* v, std::int64_t x0,
                            std::int64_t y0, std::int64_t w, std::int64_t h, std::int64_t c2,
                            double w2) {
  win.x0 = static_cast<double>(x0), win.y0 = static_cast<double>(y0);
  win.w = static_cast<double>(w);
  win.wide = w * h > 16;
  if constexpr (sizeof(T) == 8) {  // gathers: entry i = dy w + dx sits at dx s0 + dy s1
    const double* base = reinterpret_cast<const double*>(v) + x0 * k.s0 + y0 * k.s1 + c2;
    const __m512d wd = _mm512_set1_pd(static_cast<double>(w)), iw = _mm512_set1_pd(1.0 / static_cast<double>(w));
    const __m512d ds0 = _mm512_set1_pd(k.ds0), ds1 = _mm512_set1_pd(k.ds1), t = _mm512_set1_pd(w2);
    const int rounds = static_cast<int>((w * h + 7) / 8);
    for (int r = 0; r < 4; ++r) {
      if (r >= rounds) {
        win.z[r] = _mm512_setzero_pd();
        continue;
      }
      const __m512d i = _mm512_add_pd(_mm512_set1_pd(8.0 * r), _mm512_set_pd(7, 6, 5, 4, 3, 2, 1, 0));
      // dy = floor((i + 0.5) / w) is exact for these small integers.
      const __m512d dy = _mm512_roundscale_pd(_mm512_mul_pd(_mm512_add_pd(i, _mm512_set1_pd(0.5)), iw),
                                              _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
      const __m512d dx = _mm512_sub_pd(i, _mm512_mul_pd(dy, wd));
      const __m256i off = _mm512_cvttpd_epi32(_mm512_add_pd(_mm512_mul_pd(dx, ds0), _mm512_mul_pd(dy, ds1)));
      const __mmask8 live = static_cast<__mmask8>(w * h - 8 * r >= 8 ? 0xff : (1u << (w * h - 8 * r)) - 1);
      const __m512d lo = _mm512_mask_i32gather_pd(_mm512_setzero_pd(), live, off, base, 8);
      const __m512d hi = _mm512_mask_i32gather_pd(_mm512_setzero_pd(), live, off, base + 1, 8);
      win.z[r] = lerp(lo, hi, t);
    }
    return;
  }
  alignas(64) double s[kWindow] = {};
  for (std::int64_t dy = 0; dy < h; ++dy) {
    const T* row = v + x0 * k.s0 + (y0 + dy) * k.s1 + c2;
    for (std::int64_t dx = 0; dx < w; ++dx, row += k.s0) {
      const double lo = static_cast<double>(row[0]), hi = static_cast<double>(row[1]);
      s[dy * w + dx] = lo + w2 * (hi - lo);
    }
  }
  for (int r = 0; r < 4; ++r) win.z[r] = _mm512_load_pd(s + 8 * r);
}

struct Axes2 {
  __m512d xa, xb, xc, ya, yb, yc, xcell, ycell;
};

// Cells and weights of 8 points on the two planar axes (the kernel's sums: no clamp inside).
HJT_AVX512 inline void cells(const Axes2& A, __m512d ex, __m512d ey, __m512d& c0, __m512d& w0,
                             __m512d& c1, __m512d& w1) {
  constexpr int kTrunc = _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC;
  const __m512d t0 = _mm512_add_pd(_mm512_add_pd(A.xa, _mm512_mul_pd(A.xb, ex)), _mm512_mul_pd(A.xc, ey));
  const __m512d t1 = _mm512_add_pd(_mm512_add_pd(A.ya, _mm512_mul_pd(A.yb, ex)), _mm512_mul_pd(A.yc, ey));
  c0 = _mm512_min_pd(_mm512_roundscale_pd(t0, kTrunc), A.xcell);
  c1 = _mm512_min_pd(_mm512_roundscale_pd(t1, kTrunc), A.ycell);
  w0 = _mm512_sub_pd(t0, c0), w1 = _mm512_sub_pd(t1, c1);
}

// Folds the scores s of the 8 points at j (the first `valid` real) into the argmin.
template <bool Store>
HJT_AVX512 inline void fold(const hjt_controller* c, const KArgs& k, const Frame& f, bool obstacles,
                            __m512d s, std::uint32_t j, std::uint32_t valid, __m512d& best_v,
                            __m512d& best_j, double* scores) {
  const HeadingGroups& g = *k.grp;
  s = _mm512_add_pd(_mm512_mul_pd(_mm512_set1_pd(k.cw), _mm512_loadu_pd(g.cost + j)),
                    _mm512_mul_pd(_mm512_set1_pd(k.vw), s));
  const __m512d jv = _mm512_loadu_pd(g.index + j);
  if (obstacles || valid < 8 || Store) {
    alignas(64) double sc[8], ji[8];
    _mm512_store_pd(sc, s);
    _mm512_store_pd(ji, jv);
    finish_lanes<Store, 8>(c, f, obstacles, sc, valid,
                           [&](std::uint32_t l) { return static_cast<std::uint32_t>(ji[l]); }, scores);
    s = _mm512_load_pd(sc);
  }
  const __mmask8 better =
      _mm512_cmp_pd_mask(s, best_v, _CMP_LT_OQ) |
      (_mm512_cmp_pd_mask(s, best_v, _CMP_EQ_OQ) & _mm512_cmp_pd_mask(jv, best_j, _CMP_LT_OQ));
  best_v = _mm512_mask_blend_pd(better, best_v, s);
  best_j = _mm512_mask_blend_pd(better, best_j, jv);
}

// V at the 8 points at j through the window (bilinear corners are register permutes).
HJT_AVX512 inline __m512d window_values(const KArgs& k, const Axes2& A, const Window& win,
                                        std::uint32_t j) {
  __m512d c0, w0, c1, w1;
  cells(A, _mm512_loadu_pd(k.gx + j), _mm512_loadu_pd(k.gy + j), c0, w0, c1, w1);
  const __m512d at = _mm512_add_pd(
      _mm512_mul_pd(_mm512_sub_pd(c1, _mm512_set1_pd(win.y0)), _mm512_set1_pd(win.w)),
      _mm512_sub_pd(c0, _mm512_set1_pd(win.x0)));
  const __m512i i00 = _mm512_cvtepi32_epi64(_mm512_cvttpd_epi32(at));
  const __m512i one = _mm512_set1_epi64(1);
  const __m512i i01 = _mm512_add_epi64(i00, _mm512_set1_epi64(static_cast<long long>(win.w)));
  const __m512d q0 = lerp(look(win, i00), look(win, _mm512_add_epi64(i00, one)), w0);
  const __m512d q1 = lerp(look(win, i01), look(win, _mm512_add_epi64(i01, one)), w0);
  return lerp(q0, q1, w1);
}

// V at the 8 points at j read from the array (a run too wide for a window), the same sums.
template <typename T>
HJT_AVX512 inline __m512d direct_values(const KArgs& k, const T* v, std::uint32_t j,
                                        std::int64_t c2, double w2) {
  alignas(64) double out[8];
  for (std::uint32_t l = 0; l < 8; ++l) out[l] = group_direct_value(k, v, j + l, c2, w2);
  return _mm512_load_pd(out);
}

// Lowest and highest cell of the points [b, e) on the two planar axes.
HJT_AVX512 inline void bounds(const KArgs& k, const Axes2& A, std::uint32_t b, std::uint32_t e,
                              double lo[2], double hi[2]) {
  __m512d l0 = _mm512_set1_pd(INFINITY), h0 = _mm512_set1_pd(-INFINITY), l1 = l0, h1 = h0;
  for (std::uint32_t j = b; j < e; j += 8) {  // pads repeat a real point: harmless here
    __m512d c0, w0, c1, w1;
    cells(A, _mm512_loadu_pd(k.gx + j), _mm512_loadu_pd(k.gy + j), c0, w0, c1, w1);
    l0 = _mm512_min_pd(l0, c0), h0 = _mm512_max_pd(h0, c0);
    l1 = _mm512_min_pd(l1, c1), h1 = _mm512_max_pd(h1, c1);
  }
  lo[0] = _mm512_reduce_min_pd(l0), hi[0] = _mm512_reduce_max_pd(h0);
  lo[1] = _mm512_reduce_min_pd(l1), hi[1] = _mm512_reduce_max_pd(h1);
}

// The points [from, to) of a group whose cells [lo, hi] fit one window (real points end at `end`).
template <typename T, bool Store>
HJT_AVX512 inline void windowed(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f,
                                bool obstacles, const Axes2& A, Window& win, std::uint32_t from,
                                std::uint32_t to, std::uint32_t end, const double* lo,
                                const double* hi, std::int64_t c2, double w2, __m512d& best_v,
                                __m512d& best_j, double* scores) {
  const auto x0 = static_cast<std::int64_t>(lo[0]), y0 = static_cast<std::int64_t>(lo[1]);
  fill(win, k, v, x0, y0, static_cast<std::int64_t>(hi[0]) - x0 + 2,
       static_cast<std::int64_t>(hi[1]) - y0 + 2, c2, w2);
  for (std::uint32_t j = from; j < to; j += 8)
    fold<Store>(c, k, f, obstacles, window_values(k, A, win, j), j, end - j < 8 ? end - j : 8,
                best_v, best_j, scores);
}

template <typename T, bool Store>
HJT_AVX512 Best grouped(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f,
                        double* scores) {
  const HeadingGroups& g = *k.grp;
  const bool obstacles = c->obstacle_count > 0 && f.planar;
  const KAxis &X = k.ax[0], &Y = k.ax[1];
  const Axes2 A{_mm512_set1_pd(X.a), _mm512_set1_pd(X.b),        _mm512_set1_pd(X.c),
                _mm512_set1_pd(Y.a), _mm512_set1_pd(Y.b),        _mm512_set1_pd(Y.c),
                _mm512_set1_pd(X.cell_max), _mm512_set1_pd(Y.cell_max)};
  __m512d best_v = _mm512_set1_pd(INFINITY), best_j = _mm512_setzero_pd();
  Window win;
  for (std::uint32_t q = 0; q < g.count; ++q) {
    const std::uint32_t b = g.start[q], e = g.start[q + 1], end = b + g.size[q];
    double c2, w2, lo[2], hi[2];
    group_heading(k, g, q, c2, w2);
    hull_bounds(k, g, q, lo, hi);
    auto fits = [](const double* l, const double* h) {
      return (h[0] - l[0] + 2) * (h[1] - l[1] + 2) <= kWindow;
    };
    const auto ic2 = static_cast<std::int64_t>(c2);
    if (fits(lo, hi)) {
      windowed<T, Store>(c, k, v, f, obstacles, A, win, b, e, end, lo, hi, ic2, w2, best_v, best_j,
                         scores);
      continue;
    }
    for (std::uint32_t j = b; j < e; j += 8) {  // a wide group: a window per 8 points, or none
      bounds(k, A, j, j + 8, lo, hi);
      if (fits(lo, hi))
        windowed<T, Store>(c, k, v, f, obstacles, A, win, j, j + 8, end, lo, hi, ic2, w2, best_v,
                           best_j, scores);
      else
        fold<Store>(c, k, f, obstacles, direct_values(k, v, j, ic2, w2), j,
                    end - j < 8 ? end - j : 8, best_v, best_j, scores);
    }
  }
  alignas(64) double bv[8], bj[8];
  _mm512_store_pd(bv, best_v);
  _mm512_store_pd(bj, best_j);
  return best_of_lanes(bv, bj);
}

template <typename T>
HJT_AVX512 Best pick(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f, double* scores) {
  return scores ? grouped<T, true>(c, k, v, f, scores) : grouped<T, false>(c, k, v, f, scores);
}

}  // namespace

Best scan3_grouped_avx512(const hjt_controller* c, const KArgs& k, const double* v, const Frame& f,
                          double* scores) {
  return pick(c, k, v, f, scores);
}
Best scan3_grouped_avx512(const hjt_controller* c, const KArgs& k, const float* v, const Frame& f,
                          double* scores) {
  return pick(c, k, v, f, scores);
}

}  // namespace hjtab::runtime::detail

#endif
