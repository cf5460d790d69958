// The vector-level variants of the level-set kernels (baseline SSE2, AVX2, AVX-512, chosen at run
// time) give the same solution: air3D on a coarse grid, every scheme, compared node by node.
#include <catch2/catch.hpp>
#include <cmath>

#include "hjtab/hjb/levelset/models.hpp"
#include "hjtab/hjb/levelset/solver.hpp"
#include "hjtab/hjb/simd_dispatch.hpp"

using namespace hjtab;
using namespace hjtab::hjb::levelset;
using hjtab::hjb::detail::SimdLevel;

namespace {

std::vector<double> solve_air3d(Scheme scheme, Integrator integrator, SimdLevel level) {
  hjtab::hjb::detail::set_simd_level(level);
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -6, 20, 27, false, ""}, Axis{"y", -10, 10, 21, false, ""},
                    Axis{"psi", 0, 2 * M_PI, 24, true, "rad"}});
  std::vector<double> x(3);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 5.0);
  }
  LevelSetOptions opt;
  opt.scheme = scheme;
  opt.integrator = integrator;
  opt.final_time = 1.0;
  opt.threads = 1;
  return solve_levelset(Air3D{}, prob, opt).values.back();
}

}  // namespace

TEST_CASE("SIMD levels of the level-set kernels agree", "[hjb][levelset][simd]") {
  const SimdLevel detected = hjtab::hjb::detail::detect_simd_level();
  const auto [scheme, integrator] = GENERATE(table<Scheme, Integrator>(
      {{Scheme::kUpwind1, Integrator::kEuler}, {Scheme::kEno2, Integrator::kRk2},
       {Scheme::kEno3, Integrator::kRk3}, {Scheme::kWeno5, Integrator::kRk3}}));
  const std::vector<double> base = solve_air3d(scheme, integrator, SimdLevel::kBaseline);
  // The scale of a stencil-choice change: how far the solution moves from ENO2 to ENO3.
  double order_gap = 0;
  if (scheme == Scheme::kEno3) {
    const std::vector<double> eno2 =
        solve_air3d(Scheme::kEno2, Integrator::kRk3, SimdLevel::kBaseline);
    for (std::size_t i = 0; i < base.size(); ++i)
      order_gap = std::max(order_gap, std::abs(eno2[i] - base[i]));
  }
  for (SimdLevel level : {SimdLevel::kAvx2, SimdLevel::kAvx512}) {
    if (hjtab::hjb::detail::set_simd_level(level) != level) continue;  // the CPU lacks it
    const std::vector<double> wide = solve_air3d(scheme, integrator, level);
    REQUIRE(wide.size() == base.size());
    double worst = 0;
    for (std::size_t i = 0; i < base.size(); ++i)
      worst = std::max(worst, std::abs(wide[i] - base[i]));
    INFO(to_string(scheme) << " at " << hjtab::hjb::detail::to_string(level) << ": max |diff| " << worst
                           << ", ENO2-ENO3 gap " << order_gap);
    // Only fused multiply-adds and the order of rounding differ, so WENO5 (smooth weights)
    // agrees to round-off. ENO3 picks a stencil by comparing differences: where two are equal
    // up to round-off (the cone's straight flanks) the pick can flip, which moves V by a
    // truncation-error amount:
    // a small share of the ENO2-ENO3 gap (measured 3.5e-7 at -O3 and 8.3e-5 at -O2; the gap is
    // 0.56 on this grid).
    if (scheme == Scheme::kEno3)
      CHECK(worst < 1e-3 * order_gap);
    else
      CHECK(worst < 1e-10);
  }
  hjtab::hjb::detail::set_simd_level(detected);
}
