// Closed loops on solved minimum-time tables (semi-Lagrangian solver, issue 3): unicycle and
// AUV-kinematic, 20 starts each; the flown time is compared with V(start).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "controller_support.hpp"
#include "support/unicycle_arc.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"

using namespace hjtab;

namespace {

void pose_plant(double* s, double u, double r, double d) { test::unicycle_arc(s, u, r, d); }

template <class M>
void solved_closed_loop(const M& model, double half, std::vector<std::size_t> samples, double delta,
                        std::vector<std::size_t> levels, double factor) {
  const Grid g({{"x", -half, half, 41, false, "m"}, {"y", -half, half, 41, false, "m"},
                {"psi", -M_PI, M_PI, 32, true, "rad"}});
  hjb::Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.3;
  hjb::SolverOptions o;
  o.control_samples = samples;
  hjb::SolveSummary summary;
  auto v = hjb::solve_semi_lagrangian(model, g, p, o, summary);
  for (double& x : v) x = hjb::kruzkov_to_time(x, 100.0);  // seconds
  TableSet set(g, {});
  set.add({}, Table(g, std::move(v)));
  set.outside_slope = 2.0;
  hjb::CloudOptions co;
  co.horizon = delta;
  co.levels = levels;
  test::TempDir dir;
  test::write_with_clouds(dir / "s.hjt", set, {hjb::make_cloud_section(model, co)});
  test::Handle h;
  hjt_status st;
  h.table = hjt_open((dir / "s.hjt").c_str(), &st);
  REQUIRE(st == HJT_OK);
  h.ctrl = hjt_controller_create(h.table, nullptr, &st);
  REQUIRE(st == HJT_OK);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> ux(-0.8 * half, 0.8 * half), up(-M_PI, M_PI);
  const double reach = p.target_radius + g.axes()[0].spacing();  // the scheme's error is O(dx)
  int reached = 0;
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    double s[3] = {ux(rng), ux(rng), up(rng)};
    if (std::hypot(s[0], s[1]) < 1.0) s[1] += 1.5;
    double v0;
    hjt_value(h.table, 0, s, &v0);
    double t = 0;
    while (std::hypot(s[0], s[1]) > reach && t < 3 * v0 + 10) {
      hjt_asmpc_out out;
      REQUIRE(hjt_asmpc_step(h.ctrl, s, &out) >= 0);
      pose_plant(s, out.control[0], out.control[1], delta);
      t += delta;
    }
    reached += std::hypot(s[0], s[1]) <= reach;
    worst = std::max(worst, (t - delta) / v0);
  }
  INFO(M::kName << ": solve " << summary.wall_seconds << " s, " << summary.iterations
                << " sweeps; worst (time - Delta) / V(start) = " << worst);
  CHECK(reached == 20);
  CHECK(worst <= factor);
}

}  // namespace

TEST_CASE("unicycle: AS-MPC on the solved minimum-time table", "[runtime][closed_loop][solved][slow]") {
  solved_closed_loop(hjb::Unicycle{}, 3.0, {2, 5}, 0.5, {3, 7}, 1.25);
}

TEST_CASE("AUV kinematic: AS-MPC on the solved minimum-time table", "[runtime][closed_loop][solved][slow]") {
  solved_closed_loop(hjb::AuvKinematic{}, 4.0, {2, 5}, 0.5, {4, 9}, 1.25);
}
