// Semi-Lagrangian solver benchmarks: node-control updates per second of a Bellman sweep and
// wall time to a 1e-6 fixed point (VI vs PI) for the unicycle, psi periodic, 5 x 9 controls.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdlib>
#include <numbers>

#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"

using namespace hjtab;
using namespace hjtab::hjb;

namespace {

Grid unicycle_grid(std::size_t n, std::size_t npsi) {
  return Grid({{"x", -2, 2, n, false, "m"},
               {"y", -2, 2, n, false, "m"},
               {"psi", -std::numbers::pi, std::numbers::pi, npsi, true, "rad"}});
}
Problem disk() {
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.2;
  return p;
}
const Unicycle kModel{.vmin = 0.0, .vmax = 1.0, .wmax = 1.0};

void BM_UnicycleSweep(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const Grid g = unicycle_grid(101, 64);
  SolverOptions o;
  o.control_samples = {5, 9};
  detail::SlSolver<Unicycle> s(kModel, g, disk(), o);
  std::vector<double> v = s.initial_values(), next(v.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.sweep(v, next, nullptr));
    v.swap(next);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(s.updates()));
  state.counters["node_control_updates_per_s"] =
      benchmark::Counter(s.updates(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_UnicycleSweep)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// In-place Gauss-Seidel sweep (alternating directions), the value iteration's default.
void BM_UnicycleGaussSeidelSweep(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const Grid g = unicycle_grid(101, 64);
  SolverOptions o;
  o.control_samples = {5, 9};
  detail::SlSolver<Unicycle> s(kModel, g, disk(), o);
  std::vector<double> v = s.initial_values();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(s.gauss_seidel_sweep(v, k++));
  state.SetItemsProcessed(static_cast<std::int64_t>(s.updates()));
  state.counters["node_control_updates_per_s"] =
      benchmark::Counter(s.updates(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_UnicycleGaussSeidelSweep)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// Full solve to a 1e-6 fixed point; HJTAB_BENCH_N sets the x/y node count (default 101).
// Arg: 0 value iteration (Gauss-Seidel), 1 policy iteration, 2 value iteration (Jacobi).
void BM_UnicycleSolve(benchmark::State& state) {
  omp_set_num_threads(2);
  const char* env = std::getenv("HJTAB_BENCH_N");
  const std::size_t n = env ? std::strtoul(env, nullptr, 10) : 101;
  const Grid g = unicycle_grid(n, n > 60 ? 64 : 32);
  SolverOptions o;
  o.control_samples = {5, 9};
  o.tolerance = 1e-6;
  o.scheme = state.range(0) == 1 ? Scheme::kPolicyIteration : Scheme::kValueIteration;
  o.gauss_seidel = state.range(0) != 2;
  SolveSummary sum;
  for (auto _ : state) benchmark::DoNotOptimize(solve_semi_lagrangian(kModel, g, disk(), o, sum));
  state.counters["sweeps"] = static_cast<double>(sum.iterations);
  state.counters["linear_solves"] = static_cast<double>(sum.linear_solves);
  state.counters["nodes"] = static_cast<double>(g.size());
  state.counters["updates"] = sum.node_control_updates;
}
BENCHMARK(BM_UnicycleSolve)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
