// Second-order semi-Lagrangian option (solver_options.order = 2) against order 1: node-control
// updates per second of one sweep, and the error each reaches on a grid (minimum time of
// integrator2d, speed 1, in the current (0.5, 0) to the disk of radius 0.25 on [-1, 1]^2,
// speeds {0, 1} x 256 headings, L-inf against Zermelo's closed form), i.e. the grid order 1
// needs for order 2's error. docs/benchmarks.md, "Second-order semi-Lagrangian".
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <numbers>

#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"

using namespace hjtab;
using namespace hjtab::hjb;

namespace {

constexpr double kRadius = 0.25, kCurrent = 0.5;
const Integrator2 kModel{.vmax = 1.0, .current = {kCurrent, 0.0}};

Grid square(std::size_t n) {
  return Grid({{"x", -1, 1, n, false, "m"}, {"y", -1, 1, n, false, "m"}});
}
Problem disk() {
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = kRadius;
  return p;
}
SolverOptions options(int order, std::size_t headings) {
  SolverOptions o;
  o.control_samples = {2, headings};
  o.order = order;
  o.tolerance = 1e-9;
  if (order == 2) o.scheme = Scheme::kValueIteration, o.cfl = 2.0;  // the spec's order-2 defaults
  return o;
}

// Zermelo: time to the point d (relative to the vehicle) at speed 1 in the current w = (wx, 0).
double zermelo_point(double dx, double dy, double wx) {
  const double dw = dx * wx, a = 1.0 - wx * wx;
  return (std::sqrt(dw * dw + a * (dx * dx + dy * dy)) - dw) / a;
}
double zermelo_disk(double x, double y) {
  auto t_of = [&](double th) {
    return zermelo_point(kRadius * std::cos(th) - x, kRadius * std::sin(th) - y, kCurrent);
  };
  const double step = 2 * std::numbers::pi / 720;
  double best = INFINITY, at = 0.0;
  for (int k = 0; k < 720; ++k)
    if (const double t = t_of(k * step); t < best) best = t, at = k * step;
  double a = at - step, b = at + step;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 60; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (t_of(c) < t_of(d))
      b = d;
    else
      a = c;
  }
  return std::min(best, t_of(0.5 * (a + b)));
}

// One Jacobi sweep (order 1: from the foot table; order 2: limited cubic), 161^2 nodes, 2 x 64
// controls. Args: order, threads.
void BM_Sweep(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  const Grid g = square(161);
  detail::SlSolver<Integrator2> s(kModel, g, disk(), options(order, 64));
  std::vector<double> v = s.initial_values(), next(v.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.sweep(v, next, nullptr));
    v.swap(next);
  }
  state.counters["node_control_updates_per_s"] =
      benchmark::Counter(s.updates(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep)
    ->ArgsProduct({{1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// A full solve and its error. Args: order, nodes per axis. Counters: the L-inf error outside the
// target, the nodes, the solver's bytes per node times nodes (values, coordinates, flags, costs)
// and the wall time.
void BM_ErrorStudy(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  omp_set_num_threads(2);
  const Grid g = square(n);
  double err = 0.0, seconds = 0.0;
  for (auto _ : state) {
    SolveSummary sum;
    const auto v = solve_semi_lagrangian(kModel, g, disk(), options(order, 256), sum);
    seconds = sum.wall_seconds;
    err = 0.0;
    std::array<double, 2> x;
    for (std::size_t i = 0; i < g.size(); ++i) {
      g.node_coordinates(i, x);
      if (std::hypot(x[0], x[1]) <= kRadius) continue;
      err = std::max(err, std::abs(kruzkov_to_time(v[i], 1e3) - zermelo_disk(x[0], x[1])));
    }
  }
  state.counters["error"] = err;
  state.counters["nodes"] = static_cast<double>(g.size());
  state.counters["solve_s"] = seconds;
}
BENCHMARK(BM_ErrorStudy)
    ->Args({2, 21})
    ->Args({2, 41})
    ->Args({2, 81})
    ->Args({1, 81})
    ->Args({1, 161})
    ->Args({1, 321})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
