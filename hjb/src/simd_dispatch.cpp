// CPU feature test behind simd_level(): asks the CPU once, honours an HJTAB_SIMD cap from the env.
#include "hjtab/hjb/simd_dispatch.hpp"

#include <cstdlib>
#include <cstring>

namespace hjtab::hjb::detail {

namespace {

SimdLevel cpu_level() {
  SimdLevel cpu = SimdLevel::kBaseline;
#if defined(__GNUC__) && defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) cpu = SimdLevel::kAvx2;
  if (cpu == SimdLevel::kAvx2 && __builtin_cpu_supports("avx512f") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512bw"))
    cpu = SimdLevel::kAvx512;
#endif
  return cpu;
}

}  // namespace

SimdLevel detect_simd_level() {
  const SimdLevel cpu = cpu_level();
  const char* cap = std::getenv("HJTAB_SIMD");
  if (cap == nullptr) return cpu;
  SimdLevel want = cpu;
  if (std::strcmp(cap, "baseline") == 0) want = SimdLevel::kBaseline;
  if (std::strcmp(cap, "avx2") == 0) want = SimdLevel::kAvx2;
  return want < cpu ? want : cpu;
}

std::atomic<SimdLevel>& simd_level_slot() {
  static std::atomic<SimdLevel> slot{detect_simd_level()};
  return slot;
}

SimdLevel set_simd_level(SimdLevel level) {
  const SimdLevel cpu = cpu_level();
  const SimdLevel use = level < cpu ? level : cpu;
  simd_level_slot().store(use, std::memory_order_relaxed);
  return use;
}

const char* to_string(SimdLevel level) {
  switch (level) {
    case SimdLevel::kAvx512: return "avx512";
    case SimdLevel::kAvx2: return "avx2";
    default: return "baseline";
  }
}

}  // namespace hjtab::hjb::detail
