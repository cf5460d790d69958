// 6-D runtime queries and steps (issue 19 items 6-7), printed as the tables of docs/benchmarks.md:
//  1. per-query time, multilinear (64 reads) vs the Proposition 3 simplex (7 reads), on a 6-D
//     auv3dof-shaped table of >= 1 M nodes, random and trajectory-like queries, raw f64 / f32;
//  2. the AS-MPC step with a 1000-point auv3dof cloud on that table, both interpolations, with a
//     malloc counter around the steps (allocation-free means 0);
//  3. both interpolations' errors against a refined solve: an auv3dof minimum-time SL solve on a
//     grid G and on the refined 2G - 1 grid, the coarse table queried at every fine node off the
//     coarse lattice. Usage: six_d_benchmark [--skip-queries] [--skip-solve]
//  4. `six_d_benchmark --table FILE`: only the step, on a table with its own CLOUD section (e.g.
//     hjtab build + hjtab cloud of an auv3dof spec), states uniform over the grid's box.
#include <omp.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/report/refine.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"
#include "hjtab/hjtab.h"

// A malloc counter (as tests/runtime/alloc_test.cpp): glibc's allocator behind a count.
namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace
extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* malloc(size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t m) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_realloc(p, n);
}

using namespace hjtab;

namespace {

constexpr int D = 6;

double clock_s(clockid_t id) {
  timespec ts;
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double now() { return clock_s(CLOCK_MONOTONIC); }
// This thread's CPU time: on a machine shared with other work it leaves out the time the thread
// waited for a core (wall time there measures the other work as much as this).
double cpu_now() { return clock_s(CLOCK_THREAD_CPUTIME_ID); }

const std::filesystem::path& bench_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("hjtab-six-d-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// 21 x 21 x 16 x 7 x 7 x 7 = 2.42 M nodes (19 MB as float64): over the AUV's (x, y, psi, u, v, r).
Grid big_grid() {
  return Grid({{"x", -10.0, 10.0, 21, false, "m"},
               {"y", -10.0, 10.0, 21, false, "m"},
               {"psi", -M_PI, M_PI, 16, true, "rad"},
               {"u", 0.0, 2.5, 7, false, "m/s"},
               {"v", -0.5, 0.5, 7, false, "m/s"},
               {"r", -1.0, 1.0, 7, false, "rad/s"}});
}

// A minimum-time-like value: distance to the origin, heading error, velocity terms.
double auv_value(const double* x) {
  const double err = std::remainder(std::atan2(-x[1], -x[0]) - x[2], 2 * M_PI);
  return std::hypot(x[0], x[1]) / 1.5 + 0.8 * (1 - std::cos(err)) + 0.3 * (x[3] - 1.2) * (x[3] - 1.2) +
         0.5 * x[4] * x[4] + 0.2 * (x[5] - 0.3 * std::sin(err)) * (x[5] - 0.3 * std::sin(err));
}

// The 1000-point auv3dof cloud: 25 thrust x 40 moment levels over 1 s, a 3 x 3 x 3 family over
// (u, v, r).
std::vector<unsigned char> auv_cloud(const hjb::Auv3dof& m, std::size_t lu, std::size_t lr) {
  hjb::CloudOptions co;
  co.horizon = 1.0;
  co.levels = {lu, lr};
  co.family = {{3, 0.5, 1.5, 3}, {4, -0.2, 0.2, 3}, {5, -0.4, 0.4, 3}};
  return hjb::make_cloud_section(m, co);
}

std::filesystem::path write_table(const std::string& name, const TableSet& set,
                                  const std::vector<unsigned char>& cloud, formats::ValueType type) {
  auto sections = formats::table_set_sections(set, {type, "six_d_benchmark"});
  formats::HjtSection s;
  s.type = HJT_SECTION_CLOUD;
  s.payload = cloud;
  sections.push_back(std::move(s));
  const auto path = bench_dir() / name;
  formats::write_container(path, sections);
  return path;
}

hjt_controller* controller(const hjt_table* t, std::uint32_t interp) {
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.interpolation = interp;
  hjt_status st;
  hjt_controller* c = hjt_controller_create(t, &o, &st);
  if (!c) std::fprintf(stderr, "controller: %s\n", hjt_status_message(st)), std::exit(1);
  return c;
}

// Uniform over the box (every query a cache miss on a table this size).
std::vector<double> random_states(const Grid& g, std::size_t n) {
  std::mt19937_64 rng(1);
  std::vector<double> s(D * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < D; ++k) {
      std::uniform_real_distribution<double> u(g.axis(k).lo, g.axis(k).hi);
      s[D * i + k] = u(rng);
    }
  return s;
}

// A vehicle's states at 20 Hz: a wandering path at 1 m/s, body velocities drifting slowly.
std::vector<double> walk_states(std::size_t n) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> turn(0.0, 0.05), dv(0.0, 0.01);
  std::vector<double> s(D * n);
  double x = 0, y = 0, psi = 0, u = 1.0, v = 0.0, r = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    r = std::clamp(r + turn(rng), -0.8, 0.8);
    psi += 0.05 * r;
    u = std::clamp(u + dv(rng), 0.1, 2.4), v = std::clamp(v + dv(rng), -0.4, 0.4);
    x += 0.05 * std::cos(psi), y += 0.05 * std::sin(psi);
    if (std::abs(x) > 9 || std::abs(y) > 9) psi += M_PI, x = std::clamp(x, -9.0, 9.0), y = std::clamp(y, -9.0, 9.0);
    const double st[D] = {x, y, std::remainder(psi, 2 * M_PI), u, v, r};
    std::memcpy(&s[D * i], st, sizeof st);
  }
  return s;
}

struct Timing {
  double cpu, wall;  // per query [ns], medians over the passes
};

// Medians over `reps` passes of the time per query; `fn` answers one state.
template <class F>
Timing per_query_ns(const std::vector<double>& states, int reps, F fn, double& checksum) {
  const std::size_t n = states.size() / D;
  std::vector<double> cpu, wall;
  for (int r = 0; r < reps; ++r) {
    double sum = 0;
    const double c0 = cpu_now(), t0 = now();
    for (std::size_t i = 0; i < n; ++i) sum += fn(&states[D * i]);
    wall.push_back((now() - t0) / static_cast<double>(n) * 1e9);
    cpu.push_back((cpu_now() - c0) / static_cast<double>(n) * 1e9);
    checksum += sum;
  }
  std::sort(cpu.begin(), cpu.end());
  std::sort(wall.begin(), wall.end());
  return {cpu[cpu.size() / 2], wall[wall.size() / 2]};
}

void query_study(const Grid& g, const std::filesystem::path* paths) {
  std::printf("\n### Per-query time, %zu-node 6-D table\n\n", g.size());
  std::printf("CPU time per query (wall time in brackets), median of 7 passes over 200000 states\n\n");
  std::printf("| storage | queries | hjt_value multilinear [ns] | controller multilinear [ns] | "
              "controller simplex [ns] | simplex speed-up, CPU (vs controller / vs hjt_value) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  const auto rnd = random_states(g, 200000), walk = walk_states(200000);
  double checksum = 0;
  for (int storage = 0; storage < 2; ++storage) {
    hjt_status st;
    hjt_table* t = hjt_open(paths[storage].c_str(), &st);
    if (!t) std::fprintf(stderr, "open: %s\n", hjt_status_message(st)), std::exit(1);
    hjt_controller* ml = controller(t, HJT_INTERP_MULTILINEAR);
    hjt_controller* sx = controller(t, HJT_INTERP_SIMPLEX);
    for (int which = 0; which < 2; ++which) {
      const auto& states = which ? walk : rnd;
      const Timing a = per_query_ns(states, 7, [&](const double* x) {
        double v;
        hjt_value(t, 0, x, &v);
        return v;
      }, checksum);
      const Timing b = per_query_ns(states, 7, [&](const double* x) {
        double v;
        hjt_controller_value(ml, x, &v);
        return v;
      }, checksum);
      const Timing c = per_query_ns(states, 7, [&](const double* x) {
        double v;
        hjt_controller_value(sx, x, &v);
        return v;
      }, checksum);
      std::printf("| %s | %s | %.1f (%.1f) | %.1f (%.1f) | %.1f (%.1f) | %.2fx / %.2fx |\n",
                  storage ? "raw f32" : "raw f64", which ? "trajectory" : "random", a.cpu, a.wall,
                  b.cpu, b.wall, c.cpu, c.wall, b.cpu / c.cpu, a.cpu / c.cpu);
    }
    hjt_controller_destroy(ml);
    hjt_controller_destroy(sx);
    hjt_close(t);
  }
  std::printf("\n(checksum %.6g)\n", checksum);
}

// `--table FILE`: the step on a table hjtab build + hjtab cloud made (its own CLOUD section and
// situation 0), from states uniform over the grid's box; both interpolations.
void table_step_study(const char* file) {
  hjt_status st;
  hjt_table* t = hjt_open(file, &st);
  if (!t) std::fprintf(stderr, "%s: %s\n", file, hjt_status_message(st)), std::exit(1);
  hjt_controller* probe = controller(t, HJT_INTERP_SIMPLEX);
  hjt_cloud_info info;
  hjt_controller_cloud(probe, &info);
  hjt_controller_destroy(probe);
  const std::uint32_t d = hjt_ndim(t);
  std::uint64_t nodes = 1;
  std::mt19937_64 rng(3);
  const std::size_t n = 20000;
  std::vector<double> states(std::size_t{info.state_dim} * n);
  std::vector<hjt_axis_info> ax(d);
  for (std::uint32_t k = 0; k < d; ++k) hjt_axis(t, k, &ax[k]), nodes *= ax[k].n;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = 0; k < info.state_dim; ++k) {
      const double lo = k < d ? ax[k].lo : 0.0, hi = k < d ? ax[k].hi : 0.0;
      states[i * info.state_dim + k] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
  std::printf("\n### AS-MPC step on %s: %llu nodes, %u-point cloud x %u family members\n\n", file,
              static_cast<unsigned long long>(nodes), info.point_count, info.cloud_count);
  std::printf("| interpolation | median [us] (wall) | p99 [us] | max [us] | ns/point | allocations |\n"
              "|---|---|---|---|---|---|\n");
  for (std::uint32_t interp : {HJT_INTERP_MULTILINEAR, HJT_INTERP_SIMPLEX}) {
    hjt_controller* c = controller(t, interp);
    std::vector<double> times(n), walls(n);
    double sum = 0;
    hjt_asmpc_out out;
    for (std::size_t i = 0; i < 200; ++i) hjt_asmpc_step(c, &states[info.state_dim * i], &out);
    g_allocations = 0;
    g_counting = true;
    for (std::size_t i = 0; i < n; ++i) {
      const double t0 = now(), c0 = cpu_now();
      hjt_asmpc_step(c, &states[info.state_dim * i], &out);
      times[i] = cpu_now() - c0;
      walls[i] = now() - t0;
      sum += out.value;
    }
    g_counting = false;
    std::sort(times.begin(), times.end());
    std::sort(walls.begin(), walls.end());
    const double med = 1e6 * times[n / 2];
    std::printf("| %s | %.2f (%.2f) | %.2f | %.2f | %.1f | %ld |\n",
                interp == HJT_INTERP_SIMPLEX ? "simplex" : "multilinear", med, 1e6 * walls[n / 2],
                1e6 * times[n * 99 / 100], 1e6 * times[n - 1], 1e3 * med / info.point_count,
                g_allocations.load());
    if (!std::isfinite(sum)) std::printf("non-finite step value\n");
    hjt_controller_destroy(c);
  }
  hjt_close(t);
}

void step_study(const std::filesystem::path* paths, std::size_t points) {
  std::printf("\n### AS-MPC step, %zu-point auv3dof cloud (27 family members)\n\n", points);
  double probe = 0;  // the cost of one CPU-clock pair, left in the numbers below
  for (int i = 0; i < 1000; ++i) {
    const double c0 = cpu_now();
    probe += cpu_now() - c0;
  }
  std::printf("Per step: this thread's CPU time (a CPU-clock pair costs %.2f us, included); wall "
              "time median in brackets\n\n", probe / 1000 * 1e6);
  std::printf("| storage | interpolation | obstacles | states | median [us] | p99 [us] | max [us] | "
              "ns/point (median) | allocations in the steps |\n|---|---|---|---|---|---|---|---|---|\n");
  const auto trajectory = walk_states(20000);
  std::vector<double> repeated(trajectory.size());  // the first state again: a hot cache
  for (std::size_t i = 0; i < repeated.size(); ++i) repeated[i] = trajectory[i % D];
  for (int storage = 0; storage < 2; ++storage) {
    hjt_status st;
    hjt_table* t = hjt_open(paths[storage].c_str(), &st);
    for (int which = 0; which < 2; ++which)
    for (std::uint32_t obstacles : {0u, 2u})
    for (std::uint32_t interp : {HJT_INTERP_MULTILINEAR, HJT_INTERP_SIMPLEX}) {
      hjt_controller* c = controller(t, interp);
      const hjt_obstacle obs[2] = {{3.0, 1.0, 0.8}, {-2.0, 4.0, 1.0}};
      hjt_controller_set_obstacles(c, obs, obstacles);
      const auto& walk = which ? repeated : trajectory;
      const std::size_t n = walk.size() / D;
      std::vector<double> times(n), walls(n);
      double sum = 0;
      hjt_asmpc_out out;
      for (std::size_t i = 0; i < 200; ++i) hjt_asmpc_step(c, &walk[D * i], &out);  // warm-up
      g_allocations = 0;
      g_counting = true;
      for (std::size_t i = 0; i < n; ++i) {
        const double t0 = now(), c0 = cpu_now();
        hjt_asmpc_step(c, &walk[D * i], &out);
        times[i] = cpu_now() - c0;
        walls[i] = now() - t0;
        sum += out.value;
      }
      g_counting = false;
      const long allocs = g_allocations.load();
      std::sort(times.begin(), times.end());
      std::sort(walls.begin(), walls.end());
      const double med = 1e6 * times[n / 2];
      std::printf("| %s | %s | %u | %s, %zu | %.2f (%.2f) | %.2f | %.2f | %.1f | %ld |\n",
                  storage ? "raw f32" : "raw f64",
                  interp == HJT_INTERP_SIMPLEX ? "simplex" : "multilinear", obstacles,
                  which ? "one state repeated" : "trajectory", n, med,
                  1e6 * walls[n / 2], 1e6 * times[n * 99 / 100], 1e6 * times[n - 1],
                  1e3 * med / points, allocs);
      if (!std::isfinite(sum)) std::printf("non-finite step value\n");
      hjt_controller_destroy(c);
    }
    hjt_close(t);
  }
}

// Minimum time to a 0.5 m disc about the origin, REMUS-100 with u, v, r bounded to the grid.
struct Solved {
  Grid grid;
  std::vector<double> time;  // seconds (Kruzkov converted)
  double seconds = 0;
  std::size_t sweeps = 0;
};

Solved solve_auv(const Grid& g, const hjb::Auv3dof& m) {
  hjb::Problem p;
  p.kind = hjb::ProblemKind::kMinimumTime;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.5;
  hjb::SolverOptions o;
  o.scheme = hjb::Scheme::kValueIteration;
  o.control_samples = {3, 3};
  o.dt = 0.1;  // the same time step on both grids: their difference is the grids'
  o.tolerance = 1e-5;
  hjb::SolveSummary s;
  const double t0 = now();
  const auto v = hjb::solve_semi_lagrangian(m, g, p, o, s);
  Solved r{g, std::vector<double>(v.size()), now() - t0, s.iterations};
  for (std::size_t i = 0; i < v.size(); ++i) r.time[i] = hjb::kruzkov_to_time(v[i], 1e3);
  std::printf("solve %zu nodes: %s after %zu sweeps, %.1f s wall (%d threads)\n", g.size(),
              s.termination.c_str(), s.iterations, r.seconds, omp_get_max_threads());
  return r;
}

void refined_study(const hjb::Auv3dof& cloud_model) {
  hjb::Auv3dof m;
  m.u_bound = 1.5, m.v_bound = 0.3, m.r_bound = 0.6;  // the grid's box: K_f and the CFL bound
  const Grid coarse({{"x", -3.0, 3.0, 7, false, "m"},
                     {"y", -3.0, 3.0, 7, false, "m"},
                     {"psi", -M_PI, M_PI, 8, true, "rad"},
                     {"u", 0.0, 1.5, 4, false, "m/s"},
                     {"v", -0.3, 0.3, 4, false, "m/s"},
                     {"r", -0.6, 0.6, 4, false, "rad/s"}});
  const Grid fine = hjb::report::refined_grid(coarse, 2);
  std::printf("\n### Interpolation error against a refined solve\n\n");
  const Solved c = solve_auv(coarse, m), f = solve_auv(fine, m);
  TableSet set(coarse, {});
  set.add({}, Table(coarse, c.time));
  set.outside_slope = 0.0;
  hjb::CloudOptions co;
  co.horizon = 0.5;
  co.levels = {3, 3};
  const auto path = write_table("coarse.hjt", set, hjb::make_cloud_section(cloud_model, co),
                                formats::ValueType::kFloat64);
  hjt_status st;
  hjt_table* t = hjt_open(path.c_str(), &st);
  hjt_controller* sx = controller(t, HJT_INTERP_SIMPLEX);
  // Every fine node off the coarse lattice (an odd index on some axis); skipped where either
  // solve found the target unreachable (time at its cap).
  double max_ml = 0, max_sx = 0, sum_ml = 0, sum_sx = 0, max_t = 0, max_node = 0, sum_node = 0;
  std::size_t count = 0, nodes = 0;
  std::vector<std::size_t> idx(D);
  std::vector<double> x(D);
  for (std::size_t i = 0; i < fine.size(); ++i) {
    fine.multi_index(i, idx);
    bool off = false;
    for (int k = 0; k < D; ++k) off = off || idx[k] % 2 == 1;
    if (f.time[i] >= 1e3) continue;
    fine.node_coordinates(i, x);
    if (!off) {  // a shared node: the two solves' own difference, no interpolation in it
      double a;
      hjt_value(t, 0, x.data(), &a);
      if (a < 1e3) max_node = std::max(max_node, std::abs(a - f.time[i])),
                   sum_node += std::abs(a - f.time[i]), ++nodes;
      continue;
    }
    double a, b;
    hjt_value(t, 0, x.data(), &a);
    hjt_controller_value(sx, x.data(), &b);
    if (a >= 1e3 || b >= 1e3) continue;
    const double ea = std::abs(a - f.time[i]), eb = std::abs(b - f.time[i]);
    max_ml = std::max(max_ml, ea), max_sx = std::max(max_sx, eb);
    sum_ml += ea, sum_sx += eb, max_t = std::max(max_t, f.time[i]);
    ++count;
  }
  std::printf("\n| grid | nodes | solve wall [s] | sweeps |\n|---|---|---|---|\n");
  std::printf("| G 7x7x8x4x4x4 | %zu | %.1f | %zu |\n", coarse.size(), c.seconds, c.sweeps);
  std::printf("| 2G-1 13x13x16x7x7x7 | %zu | %.1f | %zu |\n", fine.size(), f.seconds, f.sweeps);
  std::printf("\n| interpolation of the G table | max abs error [s] | mean abs error [s] | fine nodes "
              "queried | max T on them [s] |\n|---|---|---|---|---|\n");
  std::printf("| multilinear | %.4f | %.4f | %zu | %.2f |\n", max_ml, sum_ml / count, count, max_t);
  std::printf("| simplex | %.4f | %.4f | %zu | %.2f |\n", max_sx, sum_sx / count, count, max_t);
  std::printf("| (none: the nodes G shares with 2G-1) | %.4f | %.4f | %zu | |\n", max_node,
              sum_node / nodes, nodes);
  hjt_controller_destroy(sx);
  hjt_close(t);
}

}  // namespace

int main(int argc, char** argv) {
  bool skip_solve = false, skip_queries = false;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--table") == 0) {  // only the step on that file
      table_step_study(argv[i + 1]);
      return 0;
    }
  for (int i = 1; i < argc; ++i) {
    skip_solve = skip_solve || std::strcmp(argv[i], "--skip-solve") == 0;
    skip_queries = skip_queries || std::strcmp(argv[i], "--skip-queries") == 0;
  }
  const Grid g = big_grid();
  std::vector<double> v(g.size()), x(D);
  for (std::size_t i = 0; i < g.size(); ++i) g.node_coordinates(i, x), v[i] = auv_value(x.data());
  TableSet set(g, {});
  set.add({}, Table(g, std::move(v)));
  set.outside_slope = 1.0;
  const hjb::Auv3dof m;
  const auto cloud = auv_cloud(m, 25, 40);
  const std::filesystem::path paths[2] = {
      write_table("f64.hjt", set, cloud, formats::ValueType::kFloat64),
      write_table("f32.hjt", set, cloud, formats::ValueType::kFloat32)};
  if (!skip_queries) query_study(g, paths);
  step_study(paths, 1000);
  if (!skip_solve) refined_study(m);
  std::filesystem::remove_all(bench_dir());
  return 0;
}
