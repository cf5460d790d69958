// AS-MPC step latency (median, p99, p99.9, max over 1e5 steps) for clouds of 100, 1000, 10000
// points on raw float64/float32 and compressed (tiled, blockq) tables, and the warm-started IPOPT
// NMPC step in the same run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <time.h>
#include <vector>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/situation_cloud.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjtab.h"
#include "hjtab/runtime_testing.hpp"  // scan_simd_level: HJTAB_BENCH_SIMD_LEVEL picks the kernel
#ifdef HJTAB_HAVE_IPOPT
#include "compare/ipopt_nmpc.hpp"
#endif

using namespace hjtab;

namespace {

double turn_then_go(const double* x) {
  const double rho = std::hypot(x[0], x[1]);
  if (rho <= 0.3) return 0.0;
  return (rho - 0.3) + std::abs(std::remainder(std::atan2(-x[1], -x[0]) - x[2], 2 * M_PI));
}

struct Fixture {
  hjt_table* table = nullptr;
  hjt_controller* ctrl = nullptr;
};

enum Storage { kRawF64 = 0, kRawF32 = 1, kTiled = 2, kBlockq = 3 };
const char* const kStorageName[] = {"raw f64", "raw f32", "tiled", "blockq"};
constexpr double kTolerance = 1e-3;  // absolute, for the compressed tables (V spans 0..17)
constexpr std::uint32_t kTile = 8, kBlock = 4;

// This process's scratch folder for the benchmark tables.
const std::filesystem::path& bench_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("hjtab-bench-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

Grid pose_grid() {
  return Grid({{"x", -10.0, 10.0, 101, false, "m"}, {"y", -10.0, 10.0, 101, false, "m"},
               {"psi", -M_PI, M_PI, 64, true, "rad"}});
}

std::vector<double> pose_values(const Grid& g) {
  std::vector<double> v(g.size()), x(3);
  for (std::size_t i = 0; i < g.size(); ++i) g.node_coordinates(i, x), v[i] = turn_then_go(x.data());
  return v;
}

// The unicycle pose table (101 x 101 x 64) with one cloud of lv x lw points, stored as `storage`.
Fixture make_fixture(std::size_t lv, std::size_t lw, int storage, double* ratio = nullptr) {
  const std::filesystem::path& dir = bench_dir();
  const Grid g = pose_grid();
  std::vector<double> v = pose_values(g);
  TableSet set(g, {});
  set.add({}, Table(g, std::move(v)));
  set.outside_slope = 1.0;
  hjb::CloudOptions co;
  co.horizon = 0.5;
  co.levels = {lv, lw};
  const auto type = storage == kRawF32 ? formats::ValueType::kFloat32 : formats::ValueType::kFloat64;
  auto sections = formats::table_set_sections(set, {type, "benchmark"});
  for (auto& sec : sections) {
    if (sec.type != HJT_SECTION_VALUES || storage < kTiled) continue;
    compress::EncodeOptions o;
    o.codec = storage == kTiled ? compress::Codec::kTiled : compress::Codec::kBlockq;
    o.tolerance = kTolerance;
    o.tile = kTile;
    o.block = kBlock;
    const auto e = compress::encode(g, set.table(sec.situation).values, o);
    if (ratio) *ratio = static_cast<double>(g.size() * 8) / static_cast<double>(e.payload.size());
    sec.codec = e.codec_id;
    sec.payload = e.payload;
    sec.decoded_length = g.size() * sizeof(double);
  }
  formats::HjtSection cloud;
  cloud.type = HJT_SECTION_CLOUD;
  cloud.payload = hjb::make_cloud_section(hjb::Unicycle{}, co);
  sections.push_back(std::move(cloud));
  const auto path = dir / ("t" + std::to_string(lv * lw) + "s" + std::to_string(storage) + ".hjt");
  formats::write_container(path, sections);
  Fixture f;
  hjt_status st;
  f.table = hjt_open(path.c_str(), &st);
  if (!f.table) std::abort();
  f.ctrl = hjt_controller_create(f.table, nullptr, &st);
  if (!f.ctrl) std::abort();
  return f;
}

std::vector<double> random_states(std::size_t n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-8, 8), p(-M_PI, M_PI);
  std::vector<double> s(3 * n);
  for (std::size_t i = 0; i < n; ++i) s[3 * i] = u(rng), s[3 * i + 1] = u(rng), s[3 * i + 2] = p(rng);
  return s;
}

// States along a wandering trajectory (what a vehicle's consecutive steps see: a warm cache).
std::vector<double> walk_states(std::size_t n) {
  std::mt19937 rng(2);
  std::normal_distribution<double> turn(0.0, 0.2);
  std::vector<double> s(3 * n);
  double x = 0, y = 0, psi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    psi += turn(rng);
    x += 0.05 * std::cos(psi), y += 0.05 * std::sin(psi);
    if (std::abs(x) > 8 || std::abs(y) > 8) psi += M_PI, x = std::clamp(x, -8.0, 8.0), y = std::clamp(y, -8.0, 8.0);
    s[3 * i] = x, s[3 * i + 1] = y, s[3 * i + 2] = std::remainder(psi, 2 * M_PI);
  }
  return s;
}

const std::size_t kSizes[3][2] = {{10, 10}, {40, 25}, {100, 100}};

void BM_asmpc_step(benchmark::State& state) {
  const std::size_t which = static_cast<std::size_t>(state.range(0));
  Fixture f = make_fixture(kSizes[which][0], kSizes[which][1], static_cast<int>(state.range(1)));
  const auto states = walk_states(4096);
  std::size_t i = 0;
  for (auto _ : state) {
    hjt_asmpc_out out;
    hjt_asmpc_step(f.ctrl, &states[3 * (i++ & 4095)], &out);
    benchmark::DoNotOptimize(out.value);
  }
  state.counters["points"] = static_cast<double>(kSizes[which][0] * kSizes[which][1]);
  state.counters["ns_per_point"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kSizes[which][0] * kSizes[which][1],
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  hjt_controller_destroy(f.ctrl);
  hjt_close(f.table);
}
BENCHMARK(BM_asmpc_step)->ArgsProduct({{0, 1, 2}, {kRawF64, kRawF32, kTiled, kBlockq}})->Unit(benchmark::kMicrosecond);

// Today's step against steps on a table of 4 currents whose cloud carries each situation's drift
// (issue 20): mode 0 one situation, no drift; 1 the nearest of 4 situations with its drift; 2 a
// blend of the 4 (interpolated values and drift). 1000-point cloud, raw f64, the walk's states.
void BM_asmpc_step_situations(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  const std::filesystem::path& dir = bench_dir();
  const Grid g = pose_grid();
  std::vector<double> v = pose_values(g);
  const std::size_t situations = mode == 0 ? 1 : 4;
  TableSet set(g, {"current"});
  std::vector<hjb::AnyModel> models;
  for (std::size_t k = 0; k < situations; ++k) {
    set.add({0.1 * double(k)}, Table(g, v));
    hjb::AuvKinematic m;
    m.current = {0.1 * double(k), 0.0};
    models.emplace_back(m);
  }
  set.outside_slope = 1.0;
  hjb::CloudOptions co;
  co.horizon = 0.5;
  co.levels = {40, 25};
  auto sections = formats::table_set_sections(set, {formats::ValueType::kFloat64, "benchmark"});
  formats::HjtSection cloud;
  cloud.type = HJT_SECTION_CLOUD;
  cloud.payload = hjb::make_situation_cloud(models, co);
  sections.push_back(std::move(cloud));
  const auto path = dir / ("s" + std::to_string(mode) + ".hjt");
  formats::write_container(path, sections);
  hjt_status st;
  hjt_table* t = hjt_open(path.c_str(), &st);
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.situation_mode = mode == 2 ? HJT_SITUATION_INTERPOLATED : HJT_SITUATION_NEAREST;
  hjt_controller* c = t ? hjt_controller_create(t, &o, &st) : nullptr;
  if (!c) std::abort();
  const double sensed = mode == 0 ? 0.0 : 0.17;  // between the 2nd and 3rd current
  if (hjt_controller_set_params(c, &sensed) != HJT_OK) std::abort();
  const auto states = walk_states(4096);
  std::size_t i = 0;
  for (auto _ : state) {
    hjt_asmpc_out out;
    hjt_asmpc_step(c, &states[3 * (i++ & 4095)], &out);
    benchmark::DoNotOptimize(out.value);
  }
  state.SetLabel(mode == 0 ? "1 situation, no drift" : mode == 1 ? "nearest of 4, drift" : "blend of 4, drift");
  hjt_controller_destroy(c);
  hjt_close(t);
}
BENCHMARK(BM_asmpc_step_situations)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

struct Percentiles {
  double median, p99, p999, p9995, max;
};

Percentiles percentiles(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  auto at = [&](double q) { return t[std::min(t.size() - 1, static_cast<std::size_t>(q * t.size()))]; };
  return {at(0.5), at(0.99), at(0.999), at(0.9995), t.back()};
}

double cpu_us(clockid_t clock) {
  timespec ts;
  clock_gettime(clock, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}
double thread_cpu_us() { return cpu_us(CLOCK_THREAD_CPUTIME_ID); }
double process_cpu_us() { return cpu_us(CLOCK_PROCESS_CPUTIME_ID); }  // IPOPT may use threads

// 1e5 individually timed steps per cloud size and storage; prints a Markdown table. States along
// a trajectory (consecutive steps see nearby cells: warm caches) or independent random states
// (every step starts cold). "cpu" is the thread's CPU time over all 1e5 steps, per step.
struct Step1000 {
  double median = 0, cpu = 0;
};

Step1000 latency_study() {
  const auto walk = walk_states(1 << 16);
  const auto random = random_states(1 << 16);
  Step1000 ref;
  std::printf("| table | states | points | median [us] | p99 [us] | p99.9 [us] | max [us] | cpu/step [us] | ns/point (median) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  const int rows[][2] = {{kRawF64, 0}, {kRawF32, 0}, {kTiled, 0}, {kBlockq, 0}, {kRawF64, 1}, {kTiled, 1}, {kBlockq, 1}};
  for (const auto& row : rows)
    for (const auto& sz : kSizes) {
      const int storage = row[0];
      const auto& states = row[1] ? random : walk;
      double ratio = 1.0;
      Fixture f = make_fixture(sz[0], sz[1], storage, &ratio);
      std::vector<double> t(100000);
      double sink = 0;
      for (std::size_t i = 0; i < 2000; ++i) {  // warm up caches and the branch predictor
        hjt_asmpc_out out;
        hjt_asmpc_step(f.ctrl, &states[3 * (i & 0xffff)], &out);
        sink += out.value;
      }
      const double cpu0 = thread_cpu_us();
      for (std::size_t i = 0; i < t.size(); ++i) {
        hjt_asmpc_out out;
        const auto t0 = std::chrono::steady_clock::now();
        hjt_asmpc_step(f.ctrl, &states[3 * (i & 0xffff)], &out);
        const auto t1 = std::chrono::steady_clock::now();
        sink += out.value;
        t[i] = std::chrono::duration<double, std::micro>(t1 - t0).count();
      }
      const double cpu = (thread_cpu_us() - cpu0) / static_cast<double>(t.size());
      benchmark::DoNotOptimize(sink);
      const Percentiles p = percentiles(t);
      const std::size_t pts = sz[0] * sz[1];
      if (pts == 1000 && storage == kRawF64 && !row[1]) ref = {p.median, cpu};
      std::string name = kStorageName[storage];
      if (storage >= kTiled) name += " (" + std::to_string(static_cast<int>(ratio + 0.5)) + "x)";
      std::printf("| %s | %s | %zu | %.3f | %.3f | %.3f | %.1f | %.3f | %.2f |\n", name.c_str(),
                  row[1] ? "random" : "trajectory", pts, p.median, p.p99, p.p999, p.max, cpu,
                  1000.0 * p.median / pts);
      std::fflush(stdout);
      hjt_controller_destroy(f.ctrl);
      hjt_close(f.table);
    }
  return ref;
}

// Where the tail comes from: the 1000-point step on the raw table and a calibrated loop of pure
// arithmetic (no memory traffic, no branches that depend on data) of the same median length, timed
// the same way. Steps over 3x the median are listed by arrival: if they come at the 4 ms period of
// the kernel's 250 Hz tick (or with I/O interrupts), the tail is the machine's, not the step's.
double busy_loop(std::uint64_t n) {
  double a = 1.0;
  for (std::uint64_t i = 0; i < n; ++i) a = a * 0.9999999 + 1e-9;
  return a;
}

void tail_study() {
  const auto walk = walk_states(1 << 16);
  Fixture f = make_fixture(40, 25, kRawF64);
  constexpr std::size_t kSteps = 100000;
  std::vector<double> t(kSteps), at(kSteps);
  double sink = 0;
  auto run = [&](auto&& body) {
    for (std::size_t i = 0; i < 2000; ++i) body(i);
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < kSteps; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      body(i);
      const auto t1 = std::chrono::steady_clock::now();
      t[i] = std::chrono::duration<double, std::micro>(t1 - t0).count();
      at[i] = std::chrono::duration<double, std::milli>(t0 - start).count();
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto report = [&](const char* what, double seconds) {
    const Percentiles p = percentiles(t);
    std::size_t slow = 0;
    std::vector<double> gaps;
    double last = -1;
    for (std::size_t i = 0; i < kSteps; ++i)
      if (t[i] > 3 * p.median) {
        ++slow;
        if (last >= 0) gaps.push_back(at[i] - last);
        last = at[i];
      }
    std::sort(gaps.begin(), gaps.end());
    std::size_t near_tick = 0;  // gaps within 0.3 ms of a multiple of the 4 ms tick
    for (double g : gaps) near_tick += std::abs(g - 4.0 * std::round(g / 4.0)) < 0.3 && g > 3.0;
    std::printf("| %s | %.3f | %.3f | %.3f | %.3f | %.1f | %zu | %.0f | %.2f ms | %zu of %zu |\n", what,
                p.median, p.p99, p.p999, p.p9995, p.max, slow, slow / seconds,
                gaps.empty() ? 0.0 : gaps[gaps.size() / 2], near_tick, gaps.size());
  };
  std::printf("| workload | median [us] | p99 [us] | p99.9 [us] | p99.95 [us] | max [us] | steps > 3x median | per second | median gap | gaps at n x 4 ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  double seconds = run([&](std::size_t i) {
    hjt_asmpc_out out;
    hjt_asmpc_step(f.ctrl, &walk[3 * (i & 0xffff)], &out);
    sink += out.value;
  });
  const double median = percentiles(t).median;
  report("AS-MPC 1000 points, raw f64", seconds);
  // Calibrate the loop to the step's median, then time it the same way.
  std::uint64_t n = 1000;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    sink += busy_loop(n);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (us >= median) break;
    n = static_cast<std::uint64_t>(n * std::max(1.05, 0.9 * median / std::max(us, 1e-3)));
  }
  seconds = run([&](std::size_t) { sink += busy_loop(n); });
  report("arithmetic loop, same median", seconds);
  benchmark::DoNotOptimize(sink);
  hjt_controller_destroy(f.ctrl);
  hjt_close(f.table);
}

#ifdef HJTAB_HAVE_IPOPT
void ipopt_study(double asmpc_median_us, double asmpc_cpu_us) {
  bench::NmpcSettings s;
  bench::IpoptNmpc nmpc(s);
  double x[3] = {-3.0, -2.0, 0.5};
  std::vector<double> t, cpu;
  std::vector<int> iters;
  double cold = 0;
  int failures = 0;
  for (int k = 0; k < 150; ++k) {
    double u[2];
    int it = 0;
    const double c0 = process_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    failures += !nmpc.solve(x, u, &it);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = process_cpu_us();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    if (k == 0) cold = us;
    else t.push_back(us), cpu.push_back(c1 - c0), iters.push_back(it);
    const double h = s.horizon / s.steps;  // apply the first control for one stage (exact arc)
    const double lx = std::abs(u[1]) < 1e-12 ? u[0] * h : u[0] / u[1] * std::sin(u[1] * h);
    const double ly = std::abs(u[1]) < 1e-12 ? 0.0 : u[0] / u[1] * (1 - std::cos(u[1] * h));
    x[0] += std::cos(x[2]) * lx - std::sin(x[2]) * ly;
    x[1] += std::sin(x[2]) * lx + std::cos(x[2]) * ly;
    x[2] += u[1] * h;
  }
  const Percentiles p = percentiles(t);
  const Percentiles pc = percentiles(cpu);
  std::sort(iters.begin(), iters.end());
  std::printf("\nIPOPT NMPC (unicycle, N = 20 over 2 s, RK4 multiple shooting, warm-started), 149 warm steps:\n");
  std::printf("| solver | median [us] | p99 [us] | max [us] | cpu median [us] | cold first solve [us] | median iterations | failures |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  std::printf("| IPOPT %s | %.0f | %.0f | %.0f | %.0f | %.0f | %d | %d |\n", "3.11 (MUMPS, L-BFGS)", p.median, p.p99, p.max,
              pc.median, cold, iters[iters.size() / 2], failures);
  std::printf("final distance to target: %.3f m\n", std::hypot(x[0], x[1]));
  std::printf("speed-up of the 1000-point AS-MPC step over the warm IPOPT step (medians): %.0fx wall, %.0fx cpu\n",
              p.median / asmpc_median_us, pc.median / asmpc_cpu_us);
}
#endif

}  // namespace

int main(int argc, char** argv) {
  if (const char* level = std::getenv("HJTAB_BENCH_SIMD_LEVEL")) hjtab::runtime::testing::scan_simd_level(std::atoi(level));
  if (std::getenv("HJTAB_BENCH_TAIL")) {  // only the tail attribution study
    tail_study();
    return 0;
  }
  if (!std::getenv("HJTAB_BENCH_SKIP_LATENCY")) {
    const Step1000 m = latency_study();
#ifdef HJTAB_HAVE_IPOPT
    ipopt_study(m.median, m.cpu);
#else
    (void)m;
    std::printf("(built without IPOPT: no NMPC baseline)\n");
#endif
    std::fflush(stdout);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
