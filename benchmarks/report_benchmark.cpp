// Hausdorff distance of the report (nanoflann k-d tree) against all pairs, and one attainable-set
// study row, on 3-D clouds like the unicycle's (x, y, psi).
#include <benchmark/benchmark.h>

#include <random>

#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/report/attainable.hpp"
#include "hjtab/hjb/report/hausdorff.hpp"

namespace rep = hjtab::hjb::report;

namespace {

rep::PointCloud gaussian_cloud(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  rep::PointCloud c{3, std::vector<double>(3 * n)};
  for (double& v : c.coords) v = g(rng);
  return c;
}

void BM_HausdorffKdTree(benchmark::State& state) {
  const auto a = gaussian_cloud(static_cast<std::size_t>(state.range(0)), 1);
  const auto b = gaussian_cloud(static_cast<std::size_t>(state.range(0)), 2);
  for (auto _ : state) benchmark::DoNotOptimize(rep::hausdorff(a, b));
}
BENCHMARK(BM_HausdorffKdTree)->Arg(2000)->Arg(20000)->Arg(200000)->Unit(benchmark::kMillisecond);

void BM_HausdorffBruteForce(benchmark::State& state) {
  const auto a = gaussian_cloud(static_cast<std::size_t>(state.range(0)), 1);
  const auto b = gaussian_cloud(static_cast<std::size_t>(state.range(0)), 2);
  for (auto _ : state) benchmark::DoNotOptimize(rep::hausdorff_brute_force(a, b));
}
BENCHMARK(BM_HausdorffBruteForce)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);

// The report's default study for one (Delta, levels) pair: 20289-point reference, 81 controls.
void BM_AttainableRow(benchmark::State& state) {
  rep::AttainableOptions o;
  o.horizons = {1.0};
  o.levels = {9};
  for (auto _ : state)
    benchmark::DoNotOptimize(rep::attainable_study(hjtab::hjb::Unicycle{}, o).rows[0].hausdorff);
}
BENCHMARK(BM_AttainableRow)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
