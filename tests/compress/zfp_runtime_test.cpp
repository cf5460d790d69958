// ZFP tables in the runtime: with HJTAB_RUNTIME_ZFP, hjt_value and hjt_decode_values answer through
// libzfp's block decode (random access = full decode = compress/'s decoder); without it they
// answer HJT_ERR_CODEC with a message naming the build flag.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjtab.h"
#include "support/compressed_file.hpp"
#include "support/fields.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;

TEST_CASE("ZFP tables: block decodes in the runtime behind HJTAB_RUNTIME_ZFP", "[compress][zfp]") {
  const Table t = min_time_field(21, 19, 12);
  compress::EncodeOptions o;
  o.codec = compress::Codec::kZfp;
  o.tolerance = 1e-3;
  o.zfp_block = 8;  // 3 x 3 x 2 blocks, edge blocks clipped
  const auto e = compress::encode(t.grid, t.values, o);
  REQUIRE(e.max_error <= o.tolerance);
  TempDir dir;
  write_compressed(dir / "z.hjt", t, e);
  hjt_status st;
  hjt_table* h = hjt_open((dir / "z.hjt").c_str(), &st);
  REQUIRE(h);
  std::vector<double> full(hjt_node_count(h));
  const std::vector<double> x0 = {0.3, -1.2, 0.4};
  double v0;
#ifdef HJTAB_RUNTIME_ZFP
  REQUIRE(hjt_decode_values(h, 0, full.data(), full.size()) == HJT_OK);
  CHECK(full == compress::decode_zfp(t.grid, e.payload));  // libzfp's own stream, bit for bit
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-5.0, 5.0), uth(-3.2, 3.2);
  hjt_cache* own = hjt_cache_create(h, 2);  // fewer slots than blocks: evictions on the way
  REQUIRE(own);
  double worst_full = 0.0, worst_raw = 0.0;
  std::vector<double> x(3);
  for (int i = 0; i < 20000; ++i) {
    x = {ux(rng), ux(rng), uth(rng)};
    double a, b;
    REQUIRE(hjt_value(h, 0, x.data(), &a) == HJT_OK);
    REQUIRE(hjt_value_cached(h, own, 0, x.data(), &b) == HJT_OK);
    CHECK(a == b);
    worst_full = std::max(worst_full, std::fabs(a - t.grid.interpolate(full, x)));
    worst_raw = std::max(worst_raw, std::fabs(a - t(x)));
  }
  CHECK(worst_full < 1e-12);       // random access equals the full decode
  CHECK(worst_raw <= o.tolerance);  // and keeps the bound against the raw table
  std::uint64_t hits = 0, decodes = 0;
  hjt_cache_stats(own, &hits, &decodes);
  CHECK(decodes >= 18u);  // every one of the 18 blocks decoded at least once
  hjt_cache_destroy(own);
  CHECK(hjt_value(h, 0, x0.data(), &v0) == HJT_OK);
  CHECK(std::fabs(v0 - t(x0)) <= o.tolerance);
#else
  CHECK(hjt_value(h, 0, x0.data(), &v0) == HJT_ERR_CODEC);
  CHECK(hjt_decode_values(h, 0, full.data(), full.size()) == HJT_ERR_CODEC);
  CHECK(std::strstr(hjt_status_message(HJT_ERR_CODEC), "HJTAB_RUNTIME_ZFP") != nullptr);
  CHECK(hjt_shared_cache(h) == nullptr);  // nothing allocated for a codec it does not decode
#endif
  hjt_close(h);
}
