// The auv3dof plant and its inner loop against the model's steady states and error poles.
#include "hjtab/sim/auv3dof_plant.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace hjtab::sim;

TEST_CASE("sim: auv3dof inner loop settles on the command with no steady-state error",
          "[sim][auv3dof]") {
  hjtab::hjb::Auv3dof m;  // REMUS-100
  const InnerLoop k;
  Auv3dofState s{0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 400; ++i) s = auv3dof_step(m, k, s, 0.5, 0.2, 0.05);  // 20 s from rest
  CHECK(s[3] == Approx(0.5).margin(1e-4));
  CHECK(s[5] == Approx(0.2).margin(1e-4));
  // Steady turn: the sway balance m11 u r = Y_vv v|v| (v outward, negative for r > 0).
  CHECK(s[4] == Approx(-std::sqrt(m.m11() * 0.5 * 0.2 / -m.y_vv)).epsilon(1e-3));
  // The thrust and moment it takes are inside the boxes (not saturated).
  const auto tau = inner_loop(m, k, s, 0.5, 0.2);
  CHECK(tau[0] > m.tau_u[0]);
  CHECK(tau[0] < m.tau_u[1]);
  CHECK(std::abs(tau[1]) < m.tau_r[1]);
}

TEST_CASE("sim: auv3dof surge error decays at the designed pole; limits and current act",
          "[sim][auv3dof]") {
  hjtab::hjb::Auv3dof m;
  const InnerLoop k{1.0, 4.0};
  // From u = 0.5 on a straight line, command 0.55: linearised, m11 e' = -(m11 k_u + 2|X_uu| u) e,
  // so e(1 s) = 0.05 exp(-(k_u + 2 |X_uu| 0.55 / m11)) (feed-forward at the command).
  Auv3dofState s{0, 0, 0, 0.5, 0, 0};
  for (int i = 0; i < 100; ++i) s = auv3dof_step(m, k, s, 0.55, 0.0, 0.01);
  const double pole = k.surge_gain + 2 * -m.x_uu * 0.55 / m.m11();
  CHECK(0.55 - s[3] == Approx(0.05 * std::exp(-pole)).epsilon(0.02));
  // A 1 rad/s yaw-rate command saturates tau_r at 5 N m: the rate stays near the drag-limited
  // sqrt(5 / 94) = 0.23 rad/s (the Munk moment adds a little at 0.5 m/s).
  s = {0, 0, 0, 0.5, 0, 0};
  for (int i = 0; i < 400; ++i) s = auv3dof_step(m, k, s, 0.5, 1.0, 0.05);
  CHECK(inner_loop(m, k, s, 0.5, 1.0)[1] == Approx(m.tau_r[1]));
  CHECK(s[5] > std::sqrt(5.0 / 94.0));
  CHECK(s[5] < 0.3);
  // At rest with no command, the current carries the vehicle: x = c t.
  m.current = {0.1, -0.05};
  s = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 100; ++i) s = auv3dof_step(m, k, s, 0.0, 0.0, 0.05);
  CHECK(s[0] == Approx(0.5).margin(1e-12));
  CHECK(s[1] == Approx(-0.25).margin(1e-12));
  CHECK(s[3] == Approx(0.0).margin(1e-12));
}
