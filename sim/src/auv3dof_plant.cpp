// The auv3dof plant and its inner loop (see auv3dof_plant.hpp).
#include "hjtab/sim/auv3dof_plant.hpp"

#include <algorithm>
#include <cmath>

namespace hjtab::sim {

std::array<double, 2> inner_loop(const hjb::Auv3dof& m, const InnerLoop& k, const Auv3dofState& s,
                                 double u_c, double r_c) {
  const double u = s[3], v = s[4], r = s[5];
  const double a = m.m11(), b = m.m22(), c = m.m33();
  const double tau_u = -m.x_uu * u_c * std::abs(u_c) - b * v * r + a * k.surge_gain * (u_c - u);
  const double tau_r = -m.n_rr * r_c * std::abs(r_c) - (a - b) * u * v + c * k.yaw_gain * (r_c - r);
  return {std::clamp(tau_u, m.tau_u[0], m.tau_u[1]), std::clamp(tau_r, m.tau_r[0], m.tau_r[1])};
}

Auv3dofState auv3dof_step(const hjb::Auv3dof& m, const InnerLoop& k, const Auv3dofState& s,
                          double u_c, double r_c, double dt, std::array<double, 2>* applied) {
  const std::array<double, 2> tau = inner_loop(m, k, s, u_c, r_c);
  if (applied) *applied = tau;
  return auv3dof_integrate(m, s, tau, dt);
}

Auv3dofState auv3dof_integrate(const hjb::Auv3dof& m, const Auv3dofState& s,
                               const std::array<double, 2>& tau, double dt) {
  const int n = std::max(1, static_cast<int>(std::ceil(dt / 0.01 - 1e-9)));
  const double h = dt / n;
  auto f = [&](const Auv3dofState& x) {
    Auv3dofState dx;
    m.dynamics(x.data(), tau.data(), dx.data());
    return dx;
  };
  auto add = [](const Auv3dofState& a, const Auv3dofState& b, double w) {
    Auv3dofState o;
    for (int i = 0; i < 6; ++i) o[i] = a[i] + w * b[i];
    return o;
  };
  Auv3dofState x = s;
  for (int i = 0; i < n; ++i) {
    const Auv3dofState k1 = f(x), k2 = f(add(x, k1, h / 2)), k3 = f(add(x, k2, h / 2)),
                       k4 = f(add(x, k3, h));
    for (int j = 0; j < 6; ++j) x[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  x[2] = std::remainder(x[2], 2 * M_PI);
  return x;
}

}  // namespace hjtab::sim
