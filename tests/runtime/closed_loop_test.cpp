// Closed loops flown with hjt_asmpc_step on closed-form tables (integrator minimum time, and
// unicycle / AUV-kinematic turn-then-go times), and RAS-MPC against AS-MPC in a current.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "controller_support.hpp"
#include "hjtab/hjb/models.hpp"

using namespace hjtab;
using test::Handle;
using test::open_controller;

namespace {

// Exact pose update of x' = u cos psi + wx, y' = u sin psi + wy, psi' = r over time d.
void pose_plant(double* s, double u, double r, double d, double wx = 0, double wy = 0) {
  double lx, ly;
  if (std::abs(r) < 1e-12) lx = u * d, ly = 0;
  else lx = u / r * std::sin(r * d), ly = u / r * (1 - std::cos(r * d));
  const double c = std::cos(s[2]), sn = std::sin(s[2]);
  s[0] += c * lx - sn * ly + wx * d;
  s[1] += sn * lx + c * ly + wy * d;
  s[2] += r * d;
}

struct LoopResult {
  bool reached;
  double time;
};

LoopResult fly_pose(const hjt_controller* ctrl, double* s, double delta, double radius, double t_max) {
  double t = 0;
  while (t < t_max) {
    if (std::hypot(s[0], s[1]) <= radius + 1e-9) return {true, t};
    hjt_asmpc_out out;
    if (hjt_asmpc_step(ctrl, s, &out) < 0) return {false, t};
    pose_plant(s, out.control[0], out.control[1], delta);
    t += delta;
  }
  return {false, t};
}

void pose_closed_loop(double vmax, double wmax, const std::vector<unsigned char>& cloud, double delta) {
  test::TempDir dir;
  Grid g({{"x", -6.0, 6.0, 61, false, "m"}, {"y", -6.0, 6.0, 61, false, "m"},
          {"psi", -M_PI, M_PI, 72, true, "rad"}});
  TableSet set(g, {});
  const double r = 0.3;
  set.add({}, test::table_of(g, [&](const double* x) { return test::turn_then_go(x, 0, 0, r, vmax, wmax); }));
  set.outside_slope = 1.0 / vmax;
  test::write_with_clouds(dir / "p.hjt", set, {cloud});
  Handle h = open_controller(dir / "p.hjt");
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> ux(-5, 5), up(-M_PI, M_PI);
  double worst_ratio = 0;
  int reached = 0;
  for (int k = 0; k < 20; ++k) {
    double s[3] = {ux(rng), ux(rng), up(rng)};
    if (std::hypot(s[0], s[1]) < 1.0) s[0] += 2.0;
    const double v0 = test::turn_then_go(s, 0, 0, r, vmax, wmax);
    const LoopResult res = fly_pose(h.ctrl, s, delta, r, 4 * v0 + 10);
    reached += res.reached;
    worst_ratio = std::max(worst_ratio, (res.time - delta) / v0);
  }
  INFO("worst (closed-loop time - Delta) / V(start): " << worst_ratio);
  CHECK(reached == 20);
  CHECK(worst_ratio <= 1.2);  // V is an upper bound of the minimum time, so this is the suboptimality
}

}  // namespace

TEST_CASE("integrator: AS-MPC on the exact minimum-time table is near optimal", "[runtime][closed_loop]") {
  test::TempDir dir;
  Grid g({{"x", 0.0, 4.0, 81, false, "m"}, {"y", 0.0, 10.0, 201, false, "m"}});
  TableSet set(g, {});
  const double tx = 2, ty = 8, r = 0.3;
  auto exact = [&](const double* x) { return std::max(std::hypot(x[0] - tx, x[1] - ty) - r, 0.0); };
  set.add({}, test::table_of(g, exact));
  set.outside_slope = 1.0;
  hjb::CloudOptions co;
  co.horizon = 0.2;
  co.levels = {2, 16};
  test::write_with_clouds(dir / "i.hjt", set, {hjb::make_cloud_section(hjb::Integrator2{}, co)});
  Handle h = open_controller(dir / "i.hjt");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.2, 3.8), uy(0.2, 9.8);
  double worst = 0;
  int reached = 0;
  for (int k = 0; k < 20; ++k) {
    double s[2] = {ux(rng), uy(rng)};
    const double v0 = exact(s);
    double t = 0;
    while (exact(s) > 1e-9 && t < 3 * v0 + 5) {
      hjt_asmpc_out out;
      REQUIRE(hjt_asmpc_step(h.ctrl, s, &out) >= 0);
      s[0] += out.control[0] * std::cos(out.control[1]) * co.horizon;
      s[1] += out.control[0] * std::sin(out.control[1]) * co.horizon;
      t += co.horizon;
    }
    reached += exact(s) <= 1e-9;
    worst = std::max(worst, (t - co.horizon) / std::max(v0, 1e-9));
  }
  INFO("worst (closed-loop time - Delta) / T(start): " << worst);
  CHECK(reached == 20);
  // 16 headings over [-pi, pi] leave at most pi/15 of error: 1/cos(pi/15) = 1.022.
  CHECK(worst <= 1.0 / std::cos(M_PI / 15) + 1e-9);
}

TEST_CASE("unicycle: AS-MPC reaches the target from 20 starts", "[runtime][closed_loop]") {
  hjb::CloudOptions co;
  co.horizon = 0.5;
  co.levels = {3, 7};
  pose_closed_loop(1.0, 1.0, hjb::make_cloud_section(hjb::Unicycle{}, co), co.horizon);
}

TEST_CASE("AUV kinematic: AS-MPC reaches the target from 20 starts", "[runtime][closed_loop]") {
  hjb::CloudOptions co;
  co.horizon = 0.5;
  co.levels = {4, 9};
  pose_closed_loop(1.5, 0.5, hjb::make_cloud_section(hjb::AuvKinematic{}, co), co.horizon);
}

TEST_CASE("RAS-MPC tracks z* better than AS-MPC in an unmodelled current", "[runtime][closed_loop]") {
  test::TempDir dir;
  const double vmax = 1.5, wmax = 0.5, r = 0.3, wx = 0.15, wy = -0.1;
  Grid g({{"x", -8.0, 8.0, 81, false, "m"}, {"y", -8.0, 8.0, 81, false, "m"},
          {"psi", -M_PI, M_PI, 72, true, "rad"}});
  TableSet set(g, {});
  set.add({}, test::table_of(g, [&](const double* x) { return test::turn_then_go(x, 0, 0, r, vmax, wmax); }));
  set.outside_slope = 1.0;
  hjb::CloudOptions co;
  co.horizon = 1.0;
  co.levels = {7, 13};
  co.ras_steps = 5;
  test::write_with_clouds(dir / "r.hjt", set, {hjb::make_cloud_section(hjb::AuvKinematic{}, co)});
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.ras_weights[2] = 0.0;  // re-steer mainly the position
  Handle h = open_controller(dir / "r.hjt", &o);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> ux(-6, 6), up(-M_PI, M_PI);
  double err_as = 0, err_ras = 0;
  int horizons = 0;
  for (int k = 0; k < 10; ++k) {
    const double s0[3] = {ux(rng), ux(rng), up(rng)};
    double a[3] = {s0[0], s0[1], s0[2]}, b[3] = {s0[0], s0[1], s0[2]};
    for (int step = 0; step < 6; ++step) {  // six horizons each, away from the target
      hjt_asmpc_out pa, pb;
      hjt_asmpc_step(h.ctrl, a, &pa);
      pose_plant(a, pa.control[0], pa.control[1], co.horizon, wx, wy);
      err_as += std::hypot(a[0] - pa.predicted[0], a[1] - pa.predicted[1]);
      hjt_asmpc_step(h.ctrl, b, &pb);
      for (std::uint32_t i = 1; i <= co.ras_steps; ++i) {
        hjt_ras_out ro;
        REQUIRE(hjt_rasmpc_substep(h.ctrl, &pb, i, b, &ro) == HJT_OK);
        pose_plant(b, ro.control[0], ro.control[1], co.horizon / co.ras_steps, wx, wy);
      }
      err_ras += std::hypot(b[0] - pb.predicted[0], b[1] - pb.predicted[1]);
      ++horizons;
    }
  }
  err_as /= horizons;
  err_ras /= horizons;
  INFO("mean |x(t+Delta) - z*|: AS-MPC " << err_as << " m, RAS-MPC " << err_ras << " m");
  CHECK(err_as == Approx(std::hypot(wx, wy) * co.horizon).epsilon(1e-6));  // pure drift
  CHECK(err_ras < 0.6 * err_as);
}

TEST_CASE("auv3dof family cloud: a 3-D pose table, RAS sub-steps replay the plan", "[runtime][closed_loop]") {
  test::TempDir dir;
  Grid g({{"x", -5.0, 5.0, 41, false, "m"}, {"y", -5.0, 5.0, 41, false, "m"},
          {"psi", -M_PI, M_PI, 32, true, "rad"}});
  TableSet set(g, {});
  set.add({}, test::table_of(g, [](const double* x) { return test::turn_then_go(x, 3.0, 1.0, 0.3, 1.5, 0.5); }));
  hjb::Auv3dof m;
  hjb::CloudOptions co;
  co.horizon = 1.0;
  co.levels = {3, 5};
  co.ras_steps = 4;
  co.family = {{3, 0.5, 1.5, 3}, {4, -0.1, 0.1, 3}, {5, -0.2, 0.2, 3}};
  test::write_with_clouds(dir / "a.hjt", set, {hjb::make_cloud_section(m, co)});
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  for (int k = 3; k < 6; ++k) o.ras_weights[k] = 0.0;  // re-steer the pose
  Handle h = open_controller(dir / "a.hjt", &o);
  const double s0[6] = {0.0, 0.0, 0.3, 1.0, 0.0, 0.0};  // exactly a family node's (u, v, r)
  hjt_asmpc_out plan;
  REQUIRE(hjt_asmpc_step(h.ctrl, s0, &plan) == HJT_OK);
  CHECK(plan.cloud == 1 * 9 + 1 * 3 + 1);  // (u, v, r) = (1, 0, 0): the middle node
  CHECK(plan.table_value < test::turn_then_go(s0, 3.0, 1.0, 0.3, 1.5, 0.5));  // progress
  // Replay without disturbance: the sub-steps integrate the model like the generator did.
  double s[6];
  std::memcpy(s, s0, sizeof s);
  double worst_miss = 0;
  for (std::uint32_t i = 1; i <= 4; ++i) {
    hjt_ras_out ro;
    REQUIRE(hjt_rasmpc_substep(h.ctrl, &plan, i, s, &ro) == HJT_OK);
    double next[6], unused;
    hjb::detail::integrate<hjb::Auv3dof>(&m, s, ro.control, 1, 0.25, 0.5 / m.lipschitz_bound(), co, next, &unused);
    std::memcpy(s, next, sizeof s);
    worst_miss = std::max(worst_miss, ro.miss);
    CHECK(ro.alphabet_index == plan.point);  // constant-control cloud: point j is control j
  }
  const double end_error = std::hypot(s[0] - plan.predicted[0], s[1] - plan.predicted[1]);
  INFO("predicted miss " << worst_miss << ", final position error " << end_error << " m");
  CHECK(end_error < 1e-9);   // the plan's control, integrated like the generator did
  CHECK(worst_miss < 0.1);   // body velocities off the family node: the prediction is approximate
}
