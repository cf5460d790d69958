// Closed-loop AS-MPC on a compressed table versus the raw one: 1000-point clouds (hjt_asmpc_step)
// steering a unicycle to the target from 20 starts, every tile decode included in the CPU time.
// HJTAB_BENCH_TABLE=FILE.hjt (situation 0, e.g. `hjtab build benchmarks/compare/unicycle_101.toml`)
// picks the table; HJTAB_BENCH_EPS the tolerance (fraction of the range, default 1e-3);
// HJTAB_BENCH_DT the control period in seconds (default 0.05: 20 Hz, 5 cm a step at 1 m/s).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjtab.h"
#include "support/fields.hpp"
#include "support/unicycle_arc.hpp"
#include "hjtab/runtime_testing.hpp"  // tile_decode_count: the controller's private caches included

namespace {

using namespace hjtab;

double env_or(const char* name, double fallback) {
  const char* e = std::getenv(name);
  return e ? std::atof(e) : fallback;
}

struct Variant {
  const char* name;
  compress::Codec codec;  // kAuto here: raw float64
  std::vector<std::uint32_t> tile;
  compress::EncodeOptions::Layout layout = compress::EncodeOptions::Layout::kAuto;
};

struct Fixture {
  Table table = std::getenv("HJTAB_BENCH_TABLE")
                    ? formats::read_hjt(std::getenv("HJTAB_BENCH_TABLE")).table(0)
                    : test::min_time_field(101, 101, 64);
  std::map<std::string, hjt_table*> tables;
  std::vector<std::array<double, 3>> starts;
  double dt = env_or("HJTAB_BENCH_DT", 0.05);
  Fixture() {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("hjtab-closed-loop-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto [lo, hi] = std::minmax_element(table.values.begin(), table.values.end());
    hjb::CloudOptions co;
    co.horizon = 0.5;
    co.levels = {40, 25};  // 1000 points
    const auto cloud = hjb::make_cloud_section(hjb::Unicycle{}, co);
    using L = compress::EncodeOptions::Layout;
    const Variant variants[] = {{"raw", compress::Codec::kAuto, {}},
                                {"tiled", compress::Codec::kTiled, {}},  // layered 8x8x32
                                {"tiled16", compress::Codec::kTiled, {8, 8, 16}},
                                {"plain", compress::Codec::kTiled, {}, L::kPlain},  // 17x17x64
                                {"plain15", compress::Codec::kTiled, {15, 15, 64}, L::kPlain},
                                {"blockq", compress::Codec::kBlockq, {}}};
    for (const Variant& v : variants) {
      TableSet set(table.grid, {});
      set.add({}, table);
      set.outside_slope = 1.0;
      auto sections = formats::table_set_sections(set);
      if (v.codec != compress::Codec::kAuto)
        for (auto& s : sections) {
          if (s.type != HJT_SECTION_VALUES) continue;
          compress::EncodeOptions o;
          o.codec = v.codec;
          o.tolerance = env_or("HJTAB_BENCH_EPS", 1e-3) * (*hi - *lo);
          o.tile_shape = v.tile;
          o.tiled_layout = v.layout;
          const auto e = compress::encode(table.grid, table.values, o);
          std::fprintf(stderr, "%-8s ratio %.1f\n", v.name,
                       8.0 * static_cast<double>(table.values.size()) /
                           static_cast<double>(e.payload.size()));
          s.codec = e.codec_id;
          s.payload = e.payload;
          s.decoded_length = table.values.size() * sizeof(double);
        }
      formats::HjtSection c;
      c.type = HJT_SECTION_CLOUD;
      c.payload = cloud;
      sections.push_back(std::move(c));
      const auto path = dir / (std::string(v.name) + ".hjt");
      formats::write_container(path, sections);
      hjt_status st;
      tables[v.name] = hjt_open(path.c_str(), &st);
      if (!tables[v.name]) std::abort();
    }
    std::filesystem::remove_all(dir);  // the tables keep their mappings
    // Starts over the middle 80% of the plane, at least 1.5 m from the target at the centre.
    const Axis& ax = table.grid.axis(0);
    const Axis& ay = table.grid.axis(1);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> ux(0.9 * ax.lo + 0.1 * ax.hi, 0.1 * ax.lo + 0.9 * ax.hi);
    std::uniform_real_distribution<double> uy(0.9 * ay.lo + 0.1 * ay.hi, 0.1 * ay.lo + 0.9 * ay.hi);
    std::uniform_real_distribution<double> up(-M_PI, M_PI);
    while (starts.size() < 20) {
      const std::array<double, 3> s{ux(rng), uy(rng), up(rng)};
      if (std::hypot(s[0] - 0.5 * (ax.lo + ax.hi), s[1] - 0.5 * (ay.lo + ay.hi)) > 1.5)
        starts.push_back(s);
    }
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// The exact unicycle arc over d seconds at speed u and turn rate r, heading wrapped.
void pose_plant(double* s, double u, double r, double d) {
  test::unicycle_arc(s, u, r, d);
  s[2] = std::remainder(s[2], 2 * M_PI);
}

// One closed loop from s until within 0.1 m of the 0.5 m target disk at (cx, cy) or 30 s: the
// steps taken.
int fly(hjt_controller* c, const Fixture& f, double cx, double cy, double* s, double& sink) {
  int n = 0;
  for (; n < static_cast<int>(30.0 / f.dt) && std::hypot(s[0] - cx, s[1] - cy) > 0.6; ++n) {
    hjt_asmpc_out out;
    hjt_asmpc_step(c, s, &out);
    sink += out.value;
    pose_plant(s, out.control[0], out.control[1], f.dt);
  }
  return n;
}

// One iteration: one closed loop from the next start with a fresh controller (cold tile caches:
// every decode the run needs is timed), until within 0.1 m of the 0.5 m target or 30 s.
void BM_closed_loop(benchmark::State& state, const char* name) {
  Fixture& f = fixture();
  const hjt_table* t = f.tables.at(name);
  const double cx = 0.5 * (f.table.grid.axis(0).lo + f.table.grid.axis(0).hi);
  const double cy = 0.5 * (f.table.grid.axis(1).lo + f.table.grid.axis(1).hi);
  std::size_t k = 0;
  std::uint64_t steps = 0, decodes = 0, reached = 0;
  double sink = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    hjt_status st;
    hjt_controller* c = hjt_controller_create(t, nullptr, &st);
    if (!c) return state.SkipWithError("controller_create failed");
    double s[3] = {f.starts[k][0], f.starts[k][1], f.starts[k][2]};
    k = (k + 1) % f.starts.size();
    const std::uint64_t d0 = runtime::testing::tile_decode_count();
    state.ResumeTiming();
    const int n = fly(c, f, cx, cy, s, sink);
    state.PauseTiming();
    decodes += runtime::testing::tile_decode_count() - d0;
    steps += static_cast<std::uint64_t>(n);
    reached += std::hypot(s[0] - cx, s[1] - cy) <= 0.6;
    hjt_controller_destroy(c);
    state.ResumeTiming();
  }
  benchmark::DoNotOptimize(sink);
  const double points = 1000.0 * static_cast<double>(steps);
  state.counters["steps_per_run"] =
      static_cast<double>(steps) / static_cast<double>(state.iterations());
  state.counters["reached"] =
      static_cast<double>(reached) / static_cast<double>(state.iterations());
  state.counters["ns_per_point"] =
      benchmark::Counter(points, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["decodes_per_1k"] = 1000.0 * static_cast<double>(decodes) / points;
}

// The same runs with one controller for all of them: its fast path's tile cache keeps what
// earlier runs decoded, the steady state of a long mission in one region. `tiles`: the cache
// size asked for (hjt_controller_options.tile_cache_tiles; 0: the default, within a quarter of
// the raw table's bytes); memory is that many decoded tiles, not the compressed size.
void BM_closed_loop_warm(benchmark::State& state, const char* name, std::uint32_t tiles) {
  Fixture& f = fixture();
  const hjt_table* t = f.tables.at(name);
  const double cx = 0.5 * (f.table.grid.axis(0).lo + f.table.grid.axis(0).hi);
  const double cy = 0.5 * (f.table.grid.axis(1).lo + f.table.grid.axis(1).hi);
  hjt_status st;
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.tile_cache_tiles = tiles;
  hjt_controller* c = hjt_controller_create(t, &o, &st);
  if (!c) return state.SkipWithError("controller_create failed");
  std::size_t k = 0;
  std::uint64_t steps = 0;
  double sink = 0.0;
  const std::uint64_t d0 = runtime::testing::tile_decode_count();
  for (auto _ : state) {
    double s[3] = {f.starts[k][0], f.starts[k][1], f.starts[k][2]};
    k = (k + 1) % f.starts.size();
    const int n = fly(c, f, cx, cy, s, sink);
    steps += static_cast<std::uint64_t>(n);
  }
  benchmark::DoNotOptimize(sink);
  hjt_controller_destroy(c);
  const double points = 1000.0 * static_cast<double>(steps);
  state.counters["ns_per_point"] =
      benchmark::Counter(points, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["decodes_per_1k"] =
      1000.0 * static_cast<double>(runtime::testing::tile_decode_count() - d0) / points;
}

}  // namespace

BENCHMARK_CAPTURE(BM_closed_loop_warm, raw, "raw", 0)->Iterations(40);
BENCHMARK_CAPTURE(BM_closed_loop_warm, tiled, "tiled", 0)->Iterations(40);
BENCHMARK_CAPTURE(BM_closed_loop_warm, tiled_cache128, "tiled", 128)->Iterations(40);
BENCHMARK_CAPTURE(BM_closed_loop_warm, plain, "plain", 0)->Iterations(40);
BENCHMARK_CAPTURE(BM_closed_loop, raw, "raw")->Iterations(40);
BENCHMARK_CAPTURE(BM_closed_loop, tiled, "tiled")->Iterations(40);
BENCHMARK_CAPTURE(BM_closed_loop, tiled16, "tiled16")->Iterations(40);
BENCHMARK_CAPTURE(BM_closed_loop, plain, "plain")->Iterations(40);
BENCHMARK_CAPTURE(BM_closed_loop, plain15, "plain15")->Iterations(40);
BENCHMARK_CAPTURE(BM_closed_loop, blockq, "blockq")->Iterations(40);

BENCHMARK_MAIN();
