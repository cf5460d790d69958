// Throughput of the converters: write + read of a 64^3 float64 table in each format.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "hjtab/formats/convert.hpp"

namespace {

hjtab::TableSet make_set() {
  hjtab::Grid g({{"x", -1, 1, 64, false, "m"}, {"y", -1, 1, 64, false, "m"}, {"psi", 0, 6.283185307179586, 64, true, "rad"}});
  hjtab::TableSet set(g, {});
  std::vector<double> v(g.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(0.001 * static_cast<double>(i));
  set.add({}, hjtab::Table(g, v));
  return set;
}

void BM_roundtrip(benchmark::State& state, const char* ext) {
  const hjtab::TableSet set = make_set();
  const auto path = std::filesystem::temp_directory_path() / ("hjtab-bench-" + std::to_string(::getpid()) + ext);
  for (auto _ : state) {
    hjtab::formats::write_table_set(path, set);
    benchmark::DoNotOptimize(hjtab::formats::read_table_set(path));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * set.grid().size() * 8 * 2));
  std::filesystem::remove(path);
  std::filesystem::remove(path.string() + ".json");
}

BENCHMARK_CAPTURE(BM_roundtrip, hjt, ".hjt")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_roundtrip, npy, ".npy")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_roundtrip, npz, ".npz")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_roundtrip, h5, ".h5")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_roundtrip, mat, ".mat")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_roundtrip, xml, ".xml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_roundtrip, txt, ".txt")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_roundtrip, bin, ".bin")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
