// air3D level-set solves (ToolboxLS setup) per scheme, grid and thread count: wall time and
// node-steps per second (nodes x time steps / wall), and per CPU-second for loaded machines.
#include <benchmark/benchmark.h>

#include <cmath>

#include "hjtab/hjb/levelset/custom_model.hpp"
#include "hjtab/hjb/levelset/models.hpp"
#include "hjtab/hjb/levelset/solver.hpp"

using namespace hjtab;
using namespace hjtab::hjb::levelset;

namespace {

constexpr Scheme kSchemes[] = {Scheme::kUpwind1, Scheme::kEno2, Scheme::kEno3, Scheme::kWeno5};
constexpr Integrator kIntegrators[] = {Integrator::kEuler, Integrator::kRk2, Integrator::kRk3,
                                       Integrator::kRk3};

// args: scheme index (0 upwind1/euler, 1 eno2/rk2, 2 eno3/rk3, 3 weno5/rk3), grid (0: 51x40x50
// to t = 2.8; 1: 101x78x100 to t = 0.35, an eighth of the horizon, to bound the run), threads,
// precision (0 double, 1 float).
void BM_Air3D(benchmark::State& state) {
  const int s = static_cast<int>(state.range(0));
  const bool big = state.range(1) == 1;
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -6, 20, big ? 101u : 51u, false, ""},
                    Axis{"y", -10, 10, big ? 78u : 40u, false, ""},
                    Axis{"psi", 0, 2 * M_PI, big ? 100u : 50u, true, "rad"}});
  std::vector<double> x(3);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 5.0);
  }
  LevelSetOptions opt;
  opt.scheme = kSchemes[s];
  opt.integrator = kIntegrators[s];
  opt.final_time = big ? 0.35 : 2.8;
  opt.threads = static_cast<int>(state.range(2));
  opt.precision = state.range(3) == 1 ? Precision::kFloat : Precision::kDouble;
  LevelSetSummary sum;
  for (auto _ : state) {
    const LevelSetResult r = solve_levelset(Air3D{}, prob, opt);
    sum = r.summary;
    benchmark::DoNotOptimize(r.values.back().data());
  }
  state.SetLabel(std::string(to_string(opt.scheme)) + "/" + std::string(to_string(opt.integrator)) +
                 (opt.precision == Precision::kFloat ? " float" : " double"));
  const double node_steps = static_cast<double>(sum.nodes) * static_cast<double>(sum.steps);
  state.counters["steps"] = static_cast<double>(sum.steps);
  state.counters["solve_s"] = sum.wall_seconds;
  state.counters["Mns_per_s"] = node_steps / sum.wall_seconds * 1e-6;
  state.counters["Mns_per_cpu_s"] = node_steps / sum.cpu_seconds * 1e-6;
}

// air3D written as a custom model (a hand-written CompiledModel, as the expression compiler
// produces): the same problem and args as BM_Air3D, through hjb::levelset::Custom's tables.
void BM_Air3DCustom(benchmark::State& state) {
  const int s = static_cast<int>(state.range(0));
  const bool big = state.range(1) == 1;
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -6, 20, big ? 101u : 51u, false, ""},
                    Axis{"y", -10, 10, big ? 78u : 40u, false, ""},
                    Axis{"psi", 0, 2 * M_PI, big ? 100u : 50u, true, "rad"}});
  std::vector<double> x(3);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 5.0);
  }
  hjb::CompiledModel m;
  m.info.states = {{"x", "", -6, 20}, {"y", "", -10, 10}, {"psi", "rad", 0, 2 * M_PI}};
  m.info.controls = {{"b", "", -1, 1}};
  m.info.disturbances = {{"a", "", -1, 1}};
  m.info.parameter_names = {"v_a", "v_b"};
  m.info.parameter_values = {5.0, 5.0};
  m.info.translation = {false, false, false};
  m.info.affine_in_u = m.info.affine_in_d = true;
  m.f = [](const double* x, const double* u, const double* d, const double* p, double* dx) {
    dx[0] = -p[0] + p[1] * std::cos(x[2]) + d[0] * x[1];
    dx[1] = p[1] * std::sin(x[2]) - d[0] * x[0];
    dx[2] = u[0] - d[0];
  };
  const Custom model = make_custom(std::move(m), ControlMode::kMin);
  LevelSetOptions opt;
  opt.scheme = kSchemes[s];
  opt.integrator = kIntegrators[s];
  opt.final_time = big ? 0.35 : 2.8;
  opt.threads = static_cast<int>(state.range(2));
  opt.precision = state.range(3) == 1 ? Precision::kFloat : Precision::kDouble;
  LevelSetSummary sum;
  for (auto _ : state) {
    const LevelSetResult r = solve_levelset(model, prob, opt);
    sum = r.summary;
    benchmark::DoNotOptimize(r.values.back().data());
  }
  state.SetLabel(std::string(to_string(opt.scheme)) + "/" + std::string(to_string(opt.integrator)) +
                 (opt.precision == Precision::kFloat ? " float" : " double") + " custom");
  const double node_steps = static_cast<double>(sum.nodes) * static_cast<double>(sum.steps);
  state.counters["steps"] = static_cast<double>(sum.steps);
  state.counters["solve_s"] = sum.wall_seconds;
  state.counters["Mns_per_s"] = node_steps / sum.wall_seconds * 1e-6;
  state.counters["Mns_per_cpu_s"] = node_steps / sum.cpu_seconds * 1e-6;
}

}  // namespace

BENCHMARK(BM_Air3D)
    ->ArgNames({"scheme", "big", "threads", "float"})
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}, {1, 2}, {0}})
    ->Args({3, 0, 1, 1})
    ->Args({3, 0, 2, 1})
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(false)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

BENCHMARK(BM_Air3DCustom)
    ->ArgNames({"scheme", "big", "threads", "float"})
    ->ArgsProduct({{3}, {0, 1}, {1, 2}, {0, 1}})
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(false)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

BENCHMARK_MAIN();
