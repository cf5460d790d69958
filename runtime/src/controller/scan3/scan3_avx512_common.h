// What the AVX-512F scan kernels share: the target attribute, the warnings GCC's own headers
// raise, and the lerp in the point kernel's rounding order (p + t (q - p)).
#pragma once
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>

// GCC 12's own AVX-512 headers start casts from _mm512_undefined_*(): not our variables.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#define HJT_AVX512 __attribute__((target("avx512f")))

namespace hjtab::runtime::detail {

HJT_AVX512 inline __m512d lerp512(__m512d p, __m512d q, __m512d t) {
  return _mm512_add_pd(p, _mm512_mul_pd(t, _mm512_sub_pd(q, p)));
}

}  // namespace hjtab::runtime::detail

#endif
