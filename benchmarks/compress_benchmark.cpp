// Point-query time on a compressed min-time table versus the raw one: scattered random states,
// AS-MPC-like clouds around a moving vehicle (tile decodes included), and full-decode speed.
// HJTAB_BENCH_TABLE=FILE.hjt picks the table (situation 0, e.g. from `hjtab build
// benchmarks/compare/unicycle_101.toml`); without it the closed-form 101x101x64 min-time field.
// HJTAB_BENCH_EPS sets the tolerance (fraction of the value range, default 1e-3). The zfp
// variant runs in a build with -DHJTAB_RUNTIME_ZFP=ON (otherwise it reports "not built").
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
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

Table load_table() {
  if (const char* path = std::getenv("HJTAB_BENCH_TABLE")) {
    const TableSet set = formats::read_hjt(path);
    return set.table(0);
  }
  return test::min_time_field(101, 101, 64);
}

// HJTAB_BENCH_EPS: the tolerance as a fraction of the value range (default 1e-3).
double rel_eps() {
  const char* e = std::getenv("HJTAB_BENCH_EPS");
  return e ? std::atof(e) : 1e-3;
}

struct Variant {
  const char* name;
  compress::Codec codec;
  std::vector<std::uint32_t> tile;  // empty: the default shape
  compress::EncodeOptions::Layout layout = compress::EncodeOptions::Layout::kAuto;
};

struct Fixture {
  Table table = load_table();
  std::map<std::string, formats::HjtHandle> handles;
  std::vector<double> random_points, cloud_points;
  Fixture() {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("hjtab-compress-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    formats::write_hjt(dir / "raw.hjt", table);
    handles.emplace("raw", formats::open_hjt(dir / "raw.hjt"));
    const auto [lo, hi] = std::minmax_element(table.values.begin(), table.values.end());
    using L = compress::EncodeOptions::Layout;
    const Variant variants[] = {{"tiled", compress::Codec::kTiled, {}},  // layered 8x8x32 bricks
                                {"plain", compress::Codec::kTiled, {}, L::kPlain},  // 17x17x64
                                {"plain33", compress::Codec::kTiled, {33}, L::kPlain},
                                {"blockq", compress::Codec::kBlockq, {}},
#ifdef HJTAB_RUNTIME_ZFP  // the runtime answers ZFP tables only when built with it
                                {"zfp", compress::Codec::kZfp, {}},
#endif
                                {"tt", compress::Codec::kTt, {}}};
    for (const Variant& v : variants) {
      if (!v.tile.empty() && v.tile.size() != 1 && v.tile.size() != table.grid.ndim()) continue;
      compress::EncodeOptions o;
      o.codec = v.codec;
      o.tolerance = rel_eps() * (*hi - *lo);
      o.tile_shape = v.tile;
      o.tiled_layout = v.layout;
      const auto path = dir / (std::string(v.name) + ".hjt");
      const auto e = compress::encode(table.grid, table.values, o);
      std::fprintf(
          stderr, "%-8s ratio %.1f\n", v.name,
          8.0 * static_cast<double>(table.values.size()) / static_cast<double>(e.payload.size()));
      test::write_compressed(path, table, e);
      handles.emplace(v.name, formats::open_hjt(path));
    }
    std::filesystem::remove_all(dir);  // the handles keep their mappings
    std::vector<double> lo_x, hi_x;
    for (const Axis& a : table.grid.axes()) lo_x.push_back(a.lo), hi_x.push_back(a.hi);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 4096; ++i)
      for (std::size_t k = 0; k < 3; ++k)
        random_points.push_back(lo_x[k] + (hi_x[k] - lo_x[k]) * u(rng));
    // 400 AS-MPC steps of 0.02 s at 1 m/s along a curve over the middle 80% of the plane, each a
    // cloud of 64 states within 0.5 m and 0.5 rad of the vehicle (the reach of a 0.5 s horizon).
    std::uniform_real_distribution<double> d(-0.5, 0.5);
    const double cx0 = 0.5 * (lo_x[0] + hi_x[0]), cy0 = 0.5 * (lo_x[1] + hi_x[1]);
    const double ax = 0.4 * (hi_x[0] - lo_x[0]), ay = 0.3 * (hi_x[1] - lo_x[1]);
    for (int s = 0; s < 400; ++s) {
      const double f = s / 400.0;
      const double cx = cx0 - ax + 2.0 * ax * f, cy = cy0 + ay * std::sin(3.0 * f);
      const double th = std::atan2(3.0 * ay * std::cos(3.0 * f), 2.0 * ax);
      for (int j = 0; j < 64; ++j)
        cloud_points.insert(cloud_points.end(), {cx + d(rng), cy + d(rng), th + d(rng)});
    }
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void run(benchmark::State& state, const char* codec, const std::vector<double>& pts) {
  const auto it = fixture().handles.find(codec);
  if (it == fixture().handles.end()) return state.SkipWithError("variant not built for this grid");
  const hjt_table* t = it->second.get();
  const std::size_t n = pts.size() / 3;
  std::size_t i = 0;
  double sum = 0.0;
  std::uint64_t hits0 = 0, decodes0 = 0;
  hjt_cache_stats(hjt_shared_cache(t), &hits0, &decodes0);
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
    state.counters["decodes_per_1k"] =
        1000.0 * static_cast<double>(decodes - decodes0) / static_cast<double>(state.iterations());
  }
}

void BM_query_random(benchmark::State& s, const char* codec) {
  run(s, codec, fixture().random_points);
}
void BM_query_trajectory(benchmark::State& s, const char* codec) {
  run(s, codec, fixture().cloud_points);
}
// The first 10 steps only (640 queries, 0.2 m of path) over and over: every tile stays cached, so
// this is the lookup cost without decodes.
void BM_query_hot(benchmark::State& s, const char* codec) {
  static const std::vector<double> hot(fixture().cloud_points.begin(),
                                       fixture().cloud_points.begin() + 3 * 640);
  run(s, codec, hot);
}

// Full decode of situation 0 by the runtime: bytes of float64 produced per second.
void BM_decode_all(benchmark::State& state, const char* codec) {
  const auto it = fixture().handles.find(codec);
  if (it == fixture().handles.end()) return state.SkipWithError("variant not built for this grid");
  const hjt_table* t = it->second.get();
  std::vector<double> out(hjt_node_count(t));
  for (auto _ : state) {
    hjt_decode_values(t, 0, out.data(), out.size());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(
      static_cast<std::int64_t>(state.iterations() * out.size() * sizeof(double)));
}

}  // namespace

#define HJTAB_VARIANTS(BM)                   \
  BENCHMARK_CAPTURE(BM, raw, "raw");         \
  BENCHMARK_CAPTURE(BM, tiled, "tiled");     \
  BENCHMARK_CAPTURE(BM, plain, "plain");     \
  BENCHMARK_CAPTURE(BM, plain33, "plain33"); \
  BENCHMARK_CAPTURE(BM, blockq, "blockq");   \
  BENCHMARK_CAPTURE(BM, zfp, "zfp");         \
  BENCHMARK_CAPTURE(BM, tt, "tt")

HJTAB_VARIANTS(BM_query_random);
HJTAB_VARIANTS(BM_query_trajectory);
HJTAB_VARIANTS(BM_query_hot);
BENCHMARK_CAPTURE(BM_decode_all, tiled, "tiled");
BENCHMARK_CAPTURE(BM_decode_all, plain, "plain");
BENCHMARK_CAPTURE(BM_decode_all, plain33, "plain33");
BENCHMARK_CAPTURE(BM_decode_all, blockq, "blockq");
BENCHMARK_CAPTURE(BM_decode_all, zfp, "zfp");

BENCHMARK_MAIN();
