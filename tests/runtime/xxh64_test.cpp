// The runtime's own XXH64 agrees with libxxhash on every length around the block boundaries.
#include <xxhash.h>

#include <catch2/catch.hpp>
#include <random>

#include "table/xxh64.h"

TEST_CASE("runtime xxh64 equals libxxhash", "[runtime][xxh64]") {
  std::mt19937_64 rng(42);
  std::vector<unsigned char> data(1100);
  for (auto& b : data) b = static_cast<unsigned char>(rng());
  for (std::size_t len = 0; len < data.size(); len += (len < 80 ? 1 : 37)) {
    for (std::uint64_t seed : {0ULL, 1ULL, 0x9E3779B97F4A7C15ULL}) {
      INFO("length " << len << " seed " << seed);
      CHECK(hjtab::runtime::detail::xxh64(data.data(), len, seed) == XXH64(data.data(), len, seed));
    }
  }
  CHECK(hjtab::runtime::detail::xxh64("", 0, 0) == 0xEF46DB3751D8E999ULL);  // published value for empty input
}
