// The seed's planar AUV (x, y, psi, u, v, r; controls tau_u, tau_r) in Fossen's form with diagonal
// added mass and quadratic drag, REMUS-100 coefficients from Prestero (2001) by default.
#pragma once
#include <array>
#include <cmath>
#include <string_view>

#include "hjtab/hjb/model.hpp"

namespace hjtab::hjb {

// Sign convention (Prestero, SNAME): hydrodynamic derivatives are negative numbers, and the force is
// coefficient x state, so X = X_uu u|u| opposes the motion; added masses enter M = m - X_udot etc.
// With m11 = m - X_udot, m22 = m - Y_vdot, m33 = Izz - N_rdot and C(nu) = C_RB + C_A (Fossen 2011):
//   m11 u' = tau_u + m22 v r + X_uu u|u|
//   m22 v' = -m11 u r + Y_vv v|v|
//   m33 r' = tau_r + (m11 - m22) u v + N_rr r|r|      ((m11 - m22) u v is the Munk moment)
//   x' = u cos psi - v sin psi + wx,  y' = u sin psi + v cos psi + wy,  psi' = r
// The seed prints "tau_u - (m - Y_vdot) v r"; Fossen's C(nu) nu gives the + sign used here.
// Stiffness: dv'/dv = 2 |Y_vv| |v| / m22 ~ 40 |v| 1/s, so explicit steps need h << 1/(40 |v|max).
struct Auv3dof {
  static constexpr std::string_view kName = "auv3dof";
  static constexpr std::size_t kStateDim = 6;
  static constexpr std::size_t kControlDim = 2;
  static constexpr bool kSe2Invariant = true;
  static constexpr std::array<int, 3> kSe2Axes{0, 1, 2};
  static constexpr std::array<bool, 6> kTranslationAxes{true, true, false, false, false, false};
  static constexpr std::array<std::string_view, 6> kStateNames{"x", "y", "psi", "u", "v", "r"};
  static constexpr std::array<std::string_view, 2> kControlNames{"tau_u", "tau_r"};

  double m = 30.48;      // [kg]
  double izz = 3.45;     // [kg m^2]
  double x_udot = -0.93;  // [kg]
  double y_vdot = -35.5;  // [kg]
  double n_rdot = -4.88;  // [kg m^2]
  double x_uu = -1.62;   // [kg/m]
  double y_vv = -1310.0;  // [kg/m]
  double n_rr = -94.0;   // [kg m^2]
  std::array<double, 2> tau_u{0.0, 10.0};   // surge force box [N]
  std::array<double, 2> tau_r{-5.0, 5.0};   // yaw moment box [N m]
  std::array<double, 2> current{0, 0};      // world frame [m/s]
  // State domain for K_f and K: |u| <= u_bound, |v| <= v_bound, |r| <= r_bound.
  double u_bound = 2.5, v_bound = 0.5, r_bound = 1.0;

  double m11() const { return m - x_udot; }
  double m22() const { return m - y_vdot; }
  double m33() const { return izz - n_rdot; }

  void dynamics(const double* x, const double* c, double* dx) const {
    const double u = x[3], v = x[4], r = x[5];
    const double cp = std::cos(x[2]), sp = std::sin(x[2]);
    const double a = m11(), b = m22();
    dx[0] = u * cp - v * sp + current[0];
    dx[1] = u * sp + v * cp + current[1];
    dx[2] = r;
    dx[3] = (c[0] + b * v * r + x_uu * u * std::abs(u)) / a;
    dx[4] = (-a * u * r + y_vv * v * std::abs(v)) / b;
    dx[5] = (c[1] + (a - b) * u * v + n_rr * r * std::abs(r)) / m33();
  }
  std::array<double, 2> control_lower() const { return {tau_u[0], tau_r[0]}; }
  std::array<double, 2> control_upper() const { return {tau_u[1], tau_r[1]}; }

  // Frobenius norm of the entrywise bound of the Jacobian on the domain (>= its 2-norm).
  double lipschitz_bound() const {
    const double U = u_bound, V = v_bound, R = r_bound, a = m11(), b = m22(), c = m33();
    const double s = std::hypot(U, V);
    double f = 2 * s * s + 4.0 + 1.0;  // kinematic rows: psi column, (u, v) block, psi' = r
    const double j[9] = {2 * std::abs(x_uu) * U / a, b * R / a, b * V / a,
                         a * R / b, 2 * std::abs(y_vv) * V / b, a * U / b,
                         std::abs(a - b) * V / c, std::abs(a - b) * U / c, 2 * std::abs(n_rr) * R / c};
    for (double e : j) f += e * e;
    return std::sqrt(f);
  }
  double speed_bound() const {
    const double U = u_bound, V = v_bound, R = r_bound, a = m11(), b = m22(), c = m33();
    const double tu = std::max(std::abs(tau_u[0]), std::abs(tau_u[1]));
    const double tr = std::max(std::abs(tau_r[0]), std::abs(tau_r[1]));
    const double du = (tu + b * V * R + std::abs(x_uu) * U * U) / a;
    const double dv = (a * U * R + std::abs(y_vv) * V * V) / b;
    const double dr = (tr + std::abs(a - b) * U * V + std::abs(n_rr) * R * R) / c;
    const double pos = std::hypot(U, V) + std::hypot(current[0], current[1]);
    return std::sqrt(pos * pos + R * R + du * du + dv * dv + dr * dr);
  }
  bool se2_invariant() const { return current[0] == 0.0 && current[1] == 0.0; }
};

static_assert(Model<Auv3dof>);

}  // namespace hjtab::hjb
