// air3D as ToolboxLS defines it (Examples/Reachability/air3D.m): the published minimum value and
// count of negative nodes, first order/Euler (fast) and WENO5/RK3 ([slow]), optimal controls.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "hjtab/hjb/levelset/models.hpp"
#include "hjtab/hjb/levelset/solver.hpp"

using namespace hjtab;
using namespace hjtab::hjb::levelset;

namespace {

LevelSetProblem air3d_problem(std::size_t nx, std::size_t ny, std::size_t npsi) {
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -6, 20, nx, false, ""}, Axis{"y", -10, 10, ny, false, ""},
                    Axis{"psi", 0, 2 * M_PI, npsi, true, "rad"}});
  prob.boundary = {Boundary::kExtrapolateAway, Boundary::kExtrapolateAway, Boundary::kPeriodic};
  std::vector<double> x(3);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 5.0);  // capture cylinder, radius 5
  }
  return prob;
}

LevelSetResult air3d(Scheme scheme, Integrator integrator, Dissipation dissipation,
                     Precision precision = Precision::kDouble) {
  LevelSetOptions opt;
  opt.dissipation = dissipation;
  opt.scheme = scheme;
  opt.integrator = integrator;
  opt.precision = precision;
  opt.final_time = 2.8;
  // ToolboxLS integrates to 9 plot times (every 0.35); its steps end on them, so do ours.
  for (int k = 1; k <= 8; ++k) opt.output_times.push_back(0.35 * k);
  opt.output_times.back() = 2.8;
  opt.threads = 1;
  LevelSetResult r = solve_levelset(Air3D{}, air3d_problem(51, 40, 50), opt);
  std::printf(
      "air3d %s/%s %s %s: min %.5f negative %zu steps %zu wall %.3f s, %.2f M node-steps/s\n",
      std::string(to_string(scheme)).c_str(), std::string(to_string(integrator)).c_str(),
      std::string(to_string(dissipation)).c_str(), std::string(to_string(precision)).c_str(),
      r.summary.min_value, r.summary.negative_nodes, r.summary.steps, r.summary.wall_seconds,
      r.summary.node_steps_per_second * 1e-6);
  return r;
}

}  // namespace

// ToolboxLS's air3D.m (GLF, WENO5/TVD-RK3, CFL 0.75, 9 plot times) gives min -4.817860 and 26460
// negative nodes in 392 steps; its first-order variant -4.648793 and 24732. hjtab's defaults
// (global = GLF: alpha at each node; the step bound sums the axes' grid maxima) reproduce them.
// air3D's bound ignores the costate (air3DpartialFunc), so GLF, LLF and LLLF coincide to the bit;
// global_max (the grid-wide alpha as one constant) dissipates more. Tolerances: 1e-4 on the
// minimum (its 5th digit) and 5 nodes on the count, room for round-off flipping a node within
// 1e-15 of zero after a different operation order.
TEST_CASE("air3D, first order / Euler, matches the reference", "[hjb][levelset][air3d]") {
  const LevelSetResult r = air3d(Scheme::kUpwind1, Integrator::kEuler, Dissipation::kGlobal);
  CHECK(r.summary.nodes == 102000);
  CHECK(r.summary.min_value == Approx(-4.648793).margin(1e-4));
  CHECK(std::abs(static_cast<double>(r.summary.negative_nodes) - 24732.0) <= 5.0);
  CHECK(r.summary.steps == 392);
  CHECK(r.times.size() == 8);
  // The tube only shrinks V: every kept time is below the one before.
  for (std::size_t k = 1; k < r.values.size(); ++k)
    for (std::size_t i = 0; i < r.values[k].size(); i += 97)
      REQUIRE(r.values[k][i] <= r.values[k - 1][i]);
  for (Dissipation d : {Dissipation::kLocal, Dissipation::kLocalLocal}) {
    const LevelSetResult l = air3d(Scheme::kUpwind1, Integrator::kEuler, d);
    CHECK(l.summary.steps == 392);
    CHECK(l.values.back() == r.values.back());  // a costate-free bound: the same numbers
  }
  const LevelSetResult g = air3d(Scheme::kUpwind1, Integrator::kEuler, Dissipation::kGlobalMax);
  CHECK(g.summary.steps == 392);
  CHECK(g.summary.min_value == Approx(-4.64879).margin(1e-4));
  CHECK(std::abs(static_cast<double>(g.summary.negative_nodes) - 22646.0) <= 5.0);
  // Optimal controls from the gradient: a pursuer dead ahead and closing (psi = pi, x = 8) turns
  // with the sign that keeps psi near pi; the evader's a maximises the Hamiltonian's a-term.
  const Table t = r.to_table_set().table(r.times.size() - 1);
  const double x[3] = {8.0, 1.0, 3.0};
  const std::vector<double> p = gradient_at(t, x);
  const std::vector<double> b = optimal_control_at(Air3D{}, t, x);
  CHECK(std::abs(b[0]) == 1.0);
  CHECK(b[0] == (p[2] > 0 ? -1.0 : 1.0));  // the pursuer minimises b p_psi
  const std::vector<double> a = Air3D{}.optimal_disturbance(x, p);
  CHECK(a[0] * (p[0] * x[1] - p[1] * x[0] - p[2]) >= 0.0);  // the evader maximises a sigma
}

TEST_CASE("air3D, WENO5 / TVD-RK3, matches the reference", "[hjb][levelset][air3d][slow]") {
  const LevelSetResult r = air3d(Scheme::kWeno5, Integrator::kRk3, Dissipation::kGlobal);
  CHECK(r.summary.min_value == Approx(-4.817860).margin(1e-4));
  CHECK(std::abs(static_cast<double>(r.summary.negative_nodes) - 26460.0) <= 5.0);
  CHECK(r.summary.steps == 392);
  const LevelSetResult g = air3d(Scheme::kWeno5, Integrator::kRk3, Dissipation::kGlobalMax);
  CHECK(g.summary.steps == 392);
  CHECK(g.summary.min_value == Approx(-4.75095).margin(1e-4));
  CHECK(std::abs(static_cast<double>(g.summary.negative_nodes) - 26446.0) <= 5.0);
  // float: same sets up to nodes within float round-off (1e-6) of zero.
  const LevelSetResult f =
      air3d(Scheme::kWeno5, Integrator::kRk3, Dissipation::kGlobal, Precision::kFloat);
  CHECK(f.summary.min_value == Approx(r.summary.min_value).margin(1e-4));
  CHECK(std::abs(static_cast<double>(f.summary.negative_nodes) - 26460.0) <= 20.0);
}
