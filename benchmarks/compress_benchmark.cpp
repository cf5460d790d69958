// Point-query time on a compressed 101x101x64 min-time table versus the raw one: scattered
// random states, and AS-MPC-like clouds around a slowly moving vehicle (tile decodes included).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjtab.h"
#include "support/compressed_file.hpp"
#include "support/fields.hpp"

namespace {

using namespace hjtab;

struct Fixture {
  Table table = test::min_time_field(101, 101, 64);
  std::map<std::string, formats::HjtHandle> handles;
  std::vector<double> random_points, cloud_points;
  Fixture() {
    const auto dir = std::filesystem::temp_directory_path() / "hjtab-compress-bench";
    std::filesystem::create_directories(dir);
    formats::write_hjt(dir / "raw.hjt", table);
    handles.emplace("raw", formats::open_hjt(dir / "raw.hjt"));
    const auto [lo, hi] = std::minmax_element(table.values.begin(), table.values.end());
    for (auto c : {compress::Codec::kTiled, compress::Codec::kBlockq, compress::Codec::kTt}) {
      compress::EncodeOptions o;
      o.codec = c;
      o.tolerance = 1e-3 * (*hi - *lo);
      const auto e = compress::encode(table.grid, table.values, o);
      const auto path = dir / (std::string(compress::codec_name(c)) + ".hjt");
      test::write_compressed(path, table, e);
      handles.emplace(compress::codec_name(c), formats::open_hjt(path));
      if (c == compress::Codec::kTiled) {  // smaller tiles: cheaper decodes, lower ratio
        o.tile = 16;
        test::write_compressed(dir / "tiled16.hjt", table, compress::encode(table.grid, table.values, o));
        handles.emplace("tiled16", formats::open_hjt(dir / "tiled16.hjt"));
      }
    }
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> ux(-5.0, 5.0), uth(-3.1, 3.1);
    for (int i = 0; i < 4096; ++i) random_points.insert(random_points.end(), {ux(rng), ux(rng), uth(rng)});
    // 400 MPC steps along a curve, 64 states per step within 0.3 m and 0.3 rad of the vehicle.
    std::uniform_real_distribution<double> d(-0.3, 0.3);
    for (int s = 0; s < 400; ++s) {
      const double cx = -4.0 + 0.02 * s, cy = 3.0 * std::sin(0.01 * s), th = 0.5 * std::cos(0.01 * s);
      for (int j = 0; j < 64; ++j) cloud_points.insert(cloud_points.end(), {cx + d(rng), cy + d(rng), th + d(rng)});
    }
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void run(benchmark::State& state, const char* codec, const std::vector<double>& pts) {
  const hjt_table* t = fixture().handles.at(codec).get();
  const std::size_t n = pts.size() / 3;
  std::size_t i = 0;
  double sum = 0.0;
  std::uint64_t hits0 = 0, decodes0 = 0;
  hjt_cache_stats(hjt_shared_cache(t), &hits0, &decodes0);
  const std::uint64_t queries = state.max_iterations;
  for (auto _ : state) {
    double v;
    hjt_value(t, 0, &pts[3 * i], &v);
    sum += v;
    if (++i == n) i = 0;
  }
  benchmark::DoNotOptimize(sum);
  if (const hjt_cache* c = hjt_shared_cache(t)) {
    std::uint64_t hits, decodes;
    hjt_cache_stats(c, &hits, &decodes);
    state.counters["tile_decodes_per_1k_queries"] = 1000.0 * static_cast<double>(decodes - decodes0) / static_cast<double>(queries);
  }
}

void BM_query_random(benchmark::State& s, const char* codec) { run(s, codec, fixture().random_points); }
void BM_query_trajectory(benchmark::State& s, const char* codec) { run(s, codec, fixture().cloud_points); }

}  // namespace

BENCHMARK_CAPTURE(BM_query_random, raw, "raw");
BENCHMARK_CAPTURE(BM_query_random, tiled, "tiled");
BENCHMARK_CAPTURE(BM_query_random, tiled16, "tiled16");
BENCHMARK_CAPTURE(BM_query_random, blockq, "blockq");
BENCHMARK_CAPTURE(BM_query_random, tt, "tt");
BENCHMARK_CAPTURE(BM_query_trajectory, raw, "raw");
BENCHMARK_CAPTURE(BM_query_trajectory, tiled, "tiled");
BENCHMARK_CAPTURE(BM_query_trajectory, tiled16, "tiled16");
BENCHMARK_CAPTURE(BM_query_trajectory, blockq, "blockq");
BENCHMARK_CAPTURE(BM_query_trajectory, tt, "tt");

BENCHMARK_MAIN();
