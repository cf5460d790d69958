// The full 3-DOF AUV plant of the closed loop (hjb's auv3dof: surge, sway, yaw, added mass and
// quadratic drag) with an inner loop turning a commanded (surge speed, yaw rate) into thrust.
#pragma once
#include <array>

#include "hjtab/hjb/models/auv3dof.hpp"

namespace hjtab::sim {

using Auv3dofState = std::array<double, 6>;  // x, y, psi, u, v, r

// Inner loop, from the model's own coefficients (m11 = m - X_udot, m22, m33 as in auv3dof.hpp):
//   tau_u = -X_uu u_c|u_c| - m22 v r + m11 k_u (u_c - u)
//   tau_r = -N_rr r_c|r_c| - (m11 - m22) u v + m33 k_r (r_c - r)
// i.e. the steady-state thrust and moment for the command (feed-forward) that also cancel the
// sway coupling, plus a P term placing the surge and yaw-rate errors' poles at -k_u and -k_r;
// both saturated at the model's tau_u and tau_r boxes (no reverse thrust with the REMUS
// defaults: slowing down is by drag alone).
struct InnerLoop {
  double surge_gain = 1.0;  // k_u [1/s]
  double yaw_gain = 4.0;    // k_r [1/s]
};

// Thrust and moment for the command at `s` (saturated).
std::array<double, 2> inner_loop(const hjb::Auv3dof& m, const InnerLoop& k, const Auv3dofState& s,
                                 double u_c, double r_c);

// One plant step of dt with (tau_u, tau_r) held: the model's dynamics (its `current` acting on
// x, y) by RK4 on sub-steps of at most 0.01 s (sway is stiff: dv'/dv ~ 40 |v| 1/s). psi is
// wrapped to (-pi, pi]. The forces are applied as given (a 6-D table's controller flies them).
Auv3dofState auv3dof_integrate(const hjb::Auv3dof& m, const Auv3dofState& s,
                               const std::array<double, 2>& tau, double dt);

// One plant step of dt: the inner loop's (tau_u, tau_r) for the command, held over dt
// (auv3dof_integrate). `tau`, when given, receives the forces applied.
Auv3dofState auv3dof_step(const hjb::Auv3dof& m, const InnerLoop& k, const Auv3dofState& s,
                          double u_c, double r_c, double dt, std::array<double, 2>* tau = nullptr);

}  // namespace hjtab::sim
