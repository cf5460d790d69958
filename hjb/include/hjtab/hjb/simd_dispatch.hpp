// Run-time choice of the vector instruction set for hot kernels compiled several times over, so a
// portable (x86-64 baseline) build still runs AVX2 or AVX-512 code on a CPU that has it.
#pragma once
#include <atomic>

namespace hjtab::hjb::detail {

enum class SimdLevel { kBaseline, kAvx2, kAvx512 };

// Highest level both the CPU and this build support; HJTAB_SIMD=baseline|avx2|avx512 caps it
// (for comparisons and for machines where the wider unit clocks down).
SimdLevel detect_simd_level();

// The level in use: detected on first call; a relaxed load, cheap enough to call once per line.
std::atomic<SimdLevel>& simd_level_slot();
inline SimdLevel simd_level() { return simd_level_slot().load(std::memory_order_relaxed); }

// Uses `level` from now on, capped at what the CPU supports; returns the level now in use.
SimdLevel set_simd_level(SimdLevel level);

const char* to_string(SimdLevel level);

}  // namespace hjtab::hjb::detail

#if defined(__GNUC__) && defined(__x86_64__)
#define HJTAB_TARGET_AVX512 \
  __attribute__((target("avx512f,avx512vl,avx512dq,avx512bw,avx2,fma,bmi,bmi2,popcnt")))
#define HJTAB_TARGET_AVX2 __attribute__((target("avx2,fma,bmi,bmi2,popcnt")))
#else
#define HJTAB_TARGET_AVX512
#define HJTAB_TARGET_AVX2
#endif

#include <cstddef>

namespace hjtab::hjb::detail {

// The per-line dispatch the level-set engines share (one process and slabs): Derived's
// always-inline line_body compiled once per vector level, the level picked per line at run time.
// Derived befriends this class so line_body can stay private.
template <class Derived, class R>
class LineDispatch {
 protected:
  template <bool kLocal, bool kTube>
  HJTAB_TARGET_AVX512 void line_avx512(std::size_t l, const R* in, const R* base, R* out, R wa,
                                       R wb, R h) const {
    self().template line_body<kLocal, kTube>(l, in, base, out, wa, wb, h);
  }
  template <bool kLocal, bool kTube>
  HJTAB_TARGET_AVX2 void line_avx2(std::size_t l, const R* in, const R* base, R* out, R wa, R wb,
                                   R h) const {
    self().template line_body<kLocal, kTube>(l, in, base, out, wa, wb, h);
  }
  template <bool kLocal, bool kTube>
  void line(std::size_t l, const R* in, const R* base, R* out, R wa, R wb, R h) const {
    switch (simd_level()) {
      case SimdLevel::kAvx512:
        return line_avx512<kLocal, kTube>(l, in, base, out, wa, wb, h);
      case SimdLevel::kAvx2:
        return line_avx2<kLocal, kTube>(l, in, base, out, wa, wb, h);
      default:
        return self().template line_body<kLocal, kTube>(l, in, base, out, wa, wb, h);
    }
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace hjtab::hjb::detail
