// One-sided spatial derivatives of the level-set solver (upwind, ENO2, ENO3, WENO5) over a row.
// A sweep reads the 6 rows of one cell window and writes D- of the node above, D+ of the one below.
#pragma once
#include <cmath>
#include <cstddef>

#include "hjtab/hjb/levelset/options.hpp"
#include "hjtab/hjb/simd_dispatch.hpp"

namespace hjtab::hjb::levelset::detail {

using hjtab::hjb::detail::simd_level;
using hjtab::hjb::detail::SimdLevel;

template <class R>
[[gnu::always_inline]] inline R smaller_abs(R a, R b) {
  return std::abs(a) <= std::abs(b) ? a : b;
}

// WENO5 (Jiang-Peng, Osher-Fedkiw ch. 3.4) for one window of first differences u0..u4 =
// D_{c-2}..D_{c+2} around the cell c+1/2: it gives D- at node c+1 (left) and D+ at node c (right).
// The two share their smoothness indicators and epsilon; weights use one division each.
template <class R>
[[gnu::always_inline]] inline void weno5_pair(R u0, R u1, R u2, R u3, R u4, R& left, R& right) {
  const R a = u0 - R(2) * u1 + u2, b = u0 - R(4) * u1 + R(3) * u2;
  const R c = u1 - R(2) * u2 + u3, d = u1 - u3;
  const R e = u2 - R(2) * u3 + u4, f = R(3) * u2 - R(4) * u3 + u4;
  const R s1 = R(13.0 / 12) * a * a + R(0.25) * b * b;
  const R s2 = R(13.0 / 12) * c * c + R(0.25) * d * d;
  const R s3 = R(13.0 / 12) * e * e + R(0.25) * f * f;
  // Scale-aware epsilon (ToolboxLS 'maxOverNeighborhood'): 1e-6 max u^2, plus a floor that keeps
  // the products of squares below normal numbers; ternary max maps to a vector instruction.
  auto mx = [](R x, R y) { return x > y ? x : y; };
  const R m = mx(mx(mx(u0 * u0, u1 * u1), mx(u2 * u2, u3 * u3)), u4 * u4);
  const R eps = R(1e-6) * m + R(sizeof(R) == 4 ? 1e-9 : 1e-40);
  const R q1 = (s1 + eps) * (s1 + eps), q2 = (s2 + eps) * (s2 + eps), q3 = (s3 + eps) * (s3 + eps);
  // alpha_k = w_k / q_k scaled by q1 q2 q3: products of the other two.
  const R q12 = q1 * q2, q13 = q1 * q3, q23 = q2 * q3;
  const R l1 = u0 * R(1.0 / 3) - u1 * R(7.0 / 6) + u2 * R(11.0 / 6);
  const R l2 = -u1 * R(1.0 / 6) + u2 * R(5.0 / 6) + u3 * R(1.0 / 3);
  const R l3 = u2 * R(1.0 / 3) + u3 * R(5.0 / 6) - u4 * R(1.0 / 6);
  const R la = R(0.1) * q23, lb = R(0.6) * q13, lc = R(0.3) * q12;
  left = (la * l1 + lb * l2 + lc * l3) / (la + lb + lc);
  const R r1 = u4 * R(1.0 / 3) - u3 * R(7.0 / 6) + u2 * R(11.0 / 6);
  const R r2 = -u3 * R(1.0 / 6) + u2 * R(5.0 / 6) + u1 * R(1.0 / 3);
  const R r3 = u2 * R(1.0 / 3) + u1 * R(5.0 / 6) - u0 * R(1.0 / 6);
  const R ra = R(0.1) * q12, rb = R(0.6) * q13, rc = R(0.3) * q23;
  right = (ra * r1 + rb * r2 + rc * r3) / (ra + rb + rc);
}

// ENO of order 1..3 by Newton divided differences (Osher-Fedkiw ch. 3.3). d1[j] = (v[j+1]-v[j])/dx
// for j = 0..5 (node offsets j-3 -> j-2); `left` selects D- (start cell [i-1, i]) or D+ ([i, i+1]).
template <class R, int Order>
inline R eno(const R* d1, R dx, bool left) {
  const int i = 3;             // the node, as an index into v[0..6]
  const int k = left ? 2 : 3;  // left node of the starting cell
  R q = d1[k];
  if constexpr (Order >= 2) {
    // d2 at node j: (d1[j] - d1[j-1]) / (2 dx); candidates at nodes k and k+1.
    const R c_lo = (d1[k] - d1[k - 1]) / (R(2) * dx);
    const R c_hi = (d1[k + 1] - d1[k]) / (R(2) * dx);
    const bool take_lo = std::abs(c_lo) <= std::abs(c_hi);
    const R c = take_lo ? c_lo : c_hi;
    const int ks = take_lo ? k - 1 : k;
    q += c * R(2 * (i - k) - 1) * dx;
    if constexpr (Order >= 3) {
      // d3 at ks+1/2 uses d2 at ks and ks+1; at ks+3/2 uses d2 at ks+1 and ks+2.
      const R d2a = (d1[ks] - d1[ks - 1]) / (R(2) * dx);
      const R d2b = (d1[ks + 1] - d1[ks]) / (R(2) * dx);
      const R d2c = (d1[ks + 2] - d1[ks + 1]) / (R(2) * dx);
      const R t_lo = (d2b - d2a) / (R(3) * dx), t_hi = (d2c - d2b) / (R(3) * dx);
      const R cs = smaller_abs(t_lo, t_hi);
      const int m = i - ks;
      q += cs * R(3 * m * m - 6 * m + 2) * dx * dx;
    }
  }
  return q;
}

// One window of cells c+1/2 per entry j: r[m][j] is the value at node c-2+m (m = 0..5). Writes
// D- at node c+1 into left and D+ at node c into right, for L contiguous entries.
template <class R>
[[gnu::always_inline]] inline void window_sweep_body(Scheme scheme, const R* const* r,
                                                     R* __restrict left, R* __restrict right,
                                                     std::size_t L, R dx) {
  const R inv = R(1) / dx;
  const R* __restrict r0 = r[0];
  const R* __restrict r1 = r[1];
  const R* __restrict r2 = r[2];
  const R* __restrict r3 = r[3];
  const R* __restrict r4 = r[4];
  const R* __restrict r5 = r[5];
  switch (scheme) {
    case Scheme::kUpwind1:
#pragma omp simd
      for (std::size_t j = 0; j < L; ++j) left[j] = right[j] = (r3[j] - r2[j]) * inv;
      break;
    case Scheme::kEno2:  // the closed form of eno<R, 2>; left and right share the choice
#pragma omp simd
      for (std::size_t j = 0; j < L; ++j) {
        const R b = (r2[j] - r1[j]) * inv, c = (r3[j] - r2[j]) * inv, d = (r4[j] - r3[j]) * inv;
        const R h = R(0.5) * smaller_abs(c - b, d - c);
        left[j] = c + h;
        right[j] = c - h;
      }
      break;
    case Scheme::kEno3:  // the closed form of eno<R, 3> for both sides, written with selects
#pragma omp simd
      for (std::size_t j = 0; j < L; ++j) {
        const R u0 = (r1[j] - r0[j]) * inv, u1 = (r2[j] - r1[j]) * inv, u2 = (r3[j] - r2[j]) * inv;
        const R u3 = (r4[j] - r3[j]) * inv, u4 = (r5[j] - r4[j]) * inv;
        const R e0 = u1 - u0, e1 = u2 - u1, e2 = u3 - u2, e3 = u4 - u3;
        // The same second-order choice on both sides, as a 0/1 weight: GCC vectorises blends.
        const R w = std::abs(e1) <= std::abs(e2) ? R(1) : R(0);
        const R e = e2 + w * (e1 - e2);
        const R fa = (e2 - e1) + w * ((e1 - e0) - (e2 - e1));
        const R fb = (e3 - e2) + w * ((e2 - e1) - (e3 - e2));
        const R cl = R(-1) + R(3) * w, cr = R(2) - R(3) * w;
        const R t = smaller_abs(fa, fb) * R(1.0 / 6);
        left[j] = u2 + R(0.5) * e + cl * t;
        right[j] = u2 - R(0.5) * e + cr * t;
      }
      break;
    case Scheme::kWeno5:
#pragma omp simd
      for (std::size_t j = 0; j < L; ++j) {
        R lv, rv;
        weno5_pair((r1[j] - r0[j]) * inv, (r2[j] - r1[j]) * inv, (r3[j] - r2[j]) * inv,
                   (r4[j] - r3[j]) * inv, (r5[j] - r4[j]) * inv, lv, rv);
        left[j] = lv;
        right[j] = rv;
      }
      break;
  }
}

// The same sweep compiled for wider vector units; window_sweep picks one by the running CPU, so a
// portable build still uses AVX2/AVX-512 where the machine has it (WENO5's divisions dominate).
template <class R>
HJTAB_TARGET_AVX512 void window_sweep_avx512(Scheme scheme, const R* const* r, R* __restrict left,
                                             R* __restrict right, std::size_t L, R dx) {
  window_sweep_body<R>(scheme, r, left, right, L, dx);
}
template <class R>
HJTAB_TARGET_AVX2 void window_sweep_avx2(Scheme scheme, const R* const* r, R* __restrict left,
                                         R* __restrict right, std::size_t L, R dx) {
  window_sweep_body<R>(scheme, r, left, right, L, dx);
}
template <class R>
void window_sweep_baseline(Scheme scheme, const R* const* r, R* __restrict left,
                           R* __restrict right, std::size_t L, R dx) {
  window_sweep_body<R>(scheme, r, left, right, L, dx);
}

template <class R>
inline void window_sweep(Scheme scheme, const R* const* r, R* __restrict left,
                         R* __restrict right, std::size_t L, R dx) {
  switch (simd_level()) {
    case SimdLevel::kAvx512:
      return window_sweep_avx512<R>(scheme, r, left, right, L, dx);
    case SimdLevel::kAvx2:
      return window_sweep_avx2<R>(scheme, r, left, right, L, dx);
    default:
      return window_sweep_baseline<R>(scheme, r, left, right, L, dx);
  }
}

}  // namespace hjtab::hjb::levelset::detail
