// Test and benchmark support (runtime_testing.hpp). The tile counter is fed by the library's weak
// hook, hjt_testing_tile_decoded: a program without this target leaves it undefined and the
// library counts nothing.
#include "hjtab/runtime_testing.hpp"

#include "controller/scan3/scan3_kernel.h"

namespace {
std::uint64_t g_tile_decodes = 0;
}  // namespace

extern "C" void hjt_testing_tile_decoded(void) {
  __atomic_fetch_add(&g_tile_decodes, 1, __ATOMIC_RELAXED);
}

namespace hjtab::runtime::testing {

std::uint64_t tile_decode_count() { return __atomic_load_n(&g_tile_decodes, __ATOMIC_RELAXED); }

int scan_simd_level(int level) {
  const int was = detail::g_scan3_level, top = detail::scan3_max_level();
  detail::g_scan3_level = level < 0 ? 0 : (level > top ? top : level);
  return was;
}

}  // namespace hjtab::runtime::testing
