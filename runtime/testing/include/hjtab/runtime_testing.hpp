// Test and benchmark support for the runtime (hjtab::runtime_testing): counters and switches the
// onboard library itself does not carry. Not installed; link it only into tests and benchmarks.
#pragma once
#include <cstdint>

namespace hjtab::runtime::testing {

// Tiles decoded into any cache of this process since it started (the controller's private caches
// included): benchmarks count the decodes of a closed loop with it.
std::uint64_t tile_decode_count();

// Selects the controller's scan kernel: 0 portable, 1 AVX2, 2 AVX-512F (capped at what the CPU
// has; tests check each); returns the previous level.
int scan_simd_level(int level);

}  // namespace hjtab::runtime::testing
