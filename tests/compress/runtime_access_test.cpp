// The runtime on compressed tables: random access equals full decode, the tile cache serves a
// trajectory, corruption is caught by checksum, and queries are thread-safe.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <thread>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"
#include "support/compressed_file.hpp"
#include "support/fields.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;

namespace {

compress::Encoded encode_with(const Table& t, compress::Codec c, double tol) {
  compress::EncodeOptions o;
  o.codec = c;
  o.tolerance = tol;
  o.tile = 8;
  return compress::encode(t.grid, t.values, o);
}

}  // namespace

TEST_CASE("random access equals the full decode", "[compress][runtime]") {
  const Table t = min_time_field(21, 19, 12);
  const auto codec = GENERATE(compress::Codec::kTiled, compress::Codec::kBlockq, compress::Codec::kTt);
  const auto e = encode_with(t, codec, 1e-3);
  TempDir dir;
  write_compressed(dir / "c.hjt", t, e);
  const auto h = formats::open_hjt(dir / "c.hjt");
  std::vector<double> full(hjt_node_count(h.get()));
  REQUIRE(hjt_decode_values(h.get(), 0, full.data(), full.size()) == HJT_OK);
  CHECK(full == compress::decode(t.grid, e.codec_id, e.payload));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-5.0, 5.0), uth(-3.2, 3.2);
  std::vector<double> x(3);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    x = {ux(rng), ux(rng), uth(rng)};
    double v;
    REQUIRE(hjt_value(h.get(), 0, x.data(), &v) == HJT_OK);
    worst = std::max(worst, std::fabs(v - t.grid.interpolate(full, x)));
  }
  CHECK(worst < 1e-12);
  // A read-back TableSet holds the decoded values.
  CHECK(formats::read_hjt(dir / "c.hjt").table(0).values == full);
}

TEST_CASE("the tile cache serves a slowly moving cloud of queries", "[compress][runtime]") {
  const Table t = min_time_field(41, 41, 16);
  const auto e = encode_with(t, compress::Codec::kTiled, 1e-3);
  TempDir dir;
  write_compressed(dir / "c.hjt", t, e);
  const auto h = formats::open_hjt(dir / "c.hjt");
  hjt_cache* cache = hjt_cache_create(h.get(), 8);
  REQUIRE(cache);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> cloud(0.0, 0.05);
  std::vector<double> x(3);
  double worst = 0.0;
  for (int step = 0; step < 200; ++step) {
    const double cx = -4.0 + 0.04 * step, cy = -3.0 + 0.03 * step, th = 0.01 * step;
    for (int j = 0; j < 50; ++j) {
      x = {cx + cloud(rng), cy + cloud(rng), th + cloud(rng)};
      double a, b;
      REQUIRE(hjt_value_cached(h.get(), cache, 0, x.data(), &a) == HJT_OK);
      REQUIRE(hjt_value(h.get(), 0, x.data(), &b) == HJT_OK);
      CHECK(a == b);
      worst = std::max(worst, std::fabs(a - t(x)));
    }
  }
  CHECK(worst <= 1e-3);
  std::uint64_t hits = 0, decodes = 0;
  hjt_cache_stats(cache, &hits, &decodes);
  CHECK(hits + decodes >= 200u * 50u);      // one lookup per query when the cell is in one tile,
  CHECK(hits + decodes <= 200u * 50u * 8u);  // one per corner when it straddles tiles
  CHECK(decodes < 100u);                     // 10^4 queries, a handful of tiles along the path
  hjt_cache_destroy(cache);
}

TEST_CASE("corrupted compressed sections are detected by checksum", "[compress][runtime]") {
  const Table t = smooth_field(17, 17, 8);
  const auto codec = GENERATE(compress::Codec::kTiled, compress::Codec::kBlockq, compress::Codec::kTt,
                              compress::Codec::kZfp, compress::Codec::kLossless);
  const auto e = encode_with(t, codec, 1e-3);
  TempDir dir;
  write_compressed(dir / "c.hjt", t, e);
  auto bytes = read_bytes(dir / "c.hjt");
  // The payload's bytes sit verbatim in the file; flip one bit in its middle.
  const auto it = std::search(bytes.begin(), bytes.end(), e.payload.begin(), e.payload.end());
  REQUIRE(it != bytes.end());
  bytes[static_cast<std::size_t>(it - bytes.begin()) + e.payload.size() / 2] ^= 0x10;
  AlignedBytes bad(bytes);
  hjt_status status = HJT_OK;
  CHECK(hjt_open_buffer(bad.data(), bad.size, &status) == nullptr);
  CHECK(status == HJT_ERR_CHECKSUM);
}

TEST_CASE("hjt_value on a compressed table is thread-safe", "[compress][runtime]") {
  const Table t = min_time_field(33, 33, 16);
  const auto e = encode_with(t, compress::Codec::kTiled, 1e-3);
  TempDir dir;
  write_compressed(dir / "c.hjt", t, e);
  const auto h = formats::open_hjt(dir / "c.hjt");
  constexpr int kThreads = 4, kQueries = 5000;
  std::vector<std::vector<double>> pts(kThreads), serial(kThreads), shared(kThreads), own(kThreads);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-5.0, 5.0);
  for (int k = 0; k < kThreads; ++k)
    for (int i = 0; i < kQueries * 3; ++i) pts[k].push_back(ux(rng));
  for (int k = 0; k < kThreads; ++k)
    for (int i = 0; i < kQueries; ++i) {
      double v;
      hjt_value(h.get(), 0, &pts[k][3 * i], &v);
      serial[k].push_back(v);
    }
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k)
    threads.emplace_back([&, k] {
      hjt_cache* c = hjt_cache_create(h.get(), 4);
      for (int i = 0; i < kQueries; ++i) {
        double a = 0, b = 0;
        hjt_value(h.get(), 0, &pts[k][3 * i], &a);
        hjt_value_cached(h.get(), c, 0, &pts[k][3 * i], &b);
        shared[k].push_back(a);
        own[k].push_back(b);
      }
      hjt_cache_destroy(c);
    });
  for (auto& th : threads) th.join();
  CHECK(shared == serial);
  CHECK(own == serial);
}
