// The seed's planar AUV (x, y, psi, u, v, r; controls tau_u, tau_r) in Fossen's form with diagonal
// added mass and quadratic drag, REMUS-100 coefficients from Prestero (2001) by default.
#pragma once
#include <algorithm>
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
  double max_thrust() const { return std::max(std::abs(tau_u[0]), std::abs(tau_u[1])); }
  double max_moment() const { return std::max(std::abs(tau_r[0]), std::abs(tau_r[1])); }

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

  // Bounds on |u'|, |v'|, |r'| over the domain (|u| <= u_bound, ...) and the control box.
  std::array<double, 3> velocity_rate_bounds() const {
    const double U = u_bound, V = v_bound, R = r_bound, a = m11(), b = m22(), c = m33();
    return {(max_thrust() + b * V * R + std::abs(x_uu) * U * U) / a,
            (a * U * R + std::abs(y_vv) * V * V) / b,
            (max_moment() + std::abs(a - b) * U * V + std::abs(n_rr) * R * R) / c};
  }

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
    const double U = u_bound, V = v_bound, R = r_bound;
    const auto [du, dv, dr] = velocity_rate_bounds();
    const double pos = std::hypot(U, V) + std::hypot(current[0], current[1]);
    return std::sqrt(pos * pos + R * R + du * du + dv * dv + dr * dr);
  }
  bool se2_invariant() const { return current[0] == 0.0 && current[1] == 0.0; }

  // A bound on |d/dt f(x(t), u)| = |J(x) x'| along any trajectory in the domain, for a fixed u (J
  // does not depend on the control): the norm of |J| |f| with entrywise bounds. It replaces K_f K
  // in Proposition 2, where K_f K bounds the same rate as the product of two norms; with drag
  // rows large (|Y_vv|) and their velocities' rates small, it is several times smaller.
  double drift_rate_bound() const {
    const double U = u_bound, V = v_bound, R = r_bound, a = m11(), b = m22(), c = m33();
    const auto [du, dv, dr] = velocity_rate_bounds();
    const double s = std::hypot(U, V);
    const double rows[6] = {
        s * R + du + dv,  // x' = u cos psi - v sin psi + wx: |d/dpsi| <= |(u, v)|, |d/du|, |d/dv| <= 1
        s * R + du + dv,  // y'
        dr,               // psi' = r
        2 * std::abs(x_uu) * U / a * du + b * R / a * dv + b * V / a * dr,
        a * R / b * du + 2 * std::abs(y_vv) * V / b * dv + a * U / b * dr,
        std::abs(a - b) * V / c * du + std::abs(a - b) * U / c * dv + 2 * std::abs(n_rr) * R / c * dr};
    double sum = 0;
    for (double e : rows) sum += e * e;
    return std::sqrt(sum);
  }

  // This model with its K_f / K domain (u_bound, v_bound, r_bound) shrunk to a velocity box W
  // that trajectories from x0 cannot leave within `horizon`, whatever the controls. In W the drag
  // only slows: d|u|/dt <= (tau + b V R - |X_uu| u^2) / a = g(u), and likewise for v and r. So
  // |w(t)| <= min(|w0| + t max g, max(|w0|, the speed where g = 0)), and a box whose every side
  // exceeds that bound at t = horizon is never reached. W is found by iterating that map to its
  // fixed point and checked with a small margin; the model unchanged when no box inside the stated
  // domain passes.
  Auv3dof on_reachable_box(const double* x0, double horizon) const {
    const double a = m11(), b = m22(), c = m33(), tu = max_thrust(), tr = max_moment();
    const double w0[3] = {std::abs(x0[3]), std::abs(x0[4]), std::abs(x0[5])};
    const double drag[3] = {std::abs(x_uu), std::abs(y_vv), std::abs(n_rr)};
    const auto reach = [&](const double* w, double* out) {
      const double U = w[0], V = w[1], R = w[2];
      const double push[3] = {tu + b * V * R, a * U * R, tr + std::abs(a - b) * U * V};
      const double mass[3] = {a, b, c};
      for (int i = 0; i < 3; ++i) {
        const double terminal = drag[i] > 0 ? std::sqrt(push[i] / drag[i]) : INFINITY;
        out[i] = std::min(w0[i] + horizon * push[i] / mass[i], std::max(w0[i], terminal));
      }
    };
    const double limit[3] = {u_bound, v_bound, r_bound};
    double w[3] = {w0[0], w0[1], w0[2]}, next[3];
    for (int k = 0; k < 500; ++k) {
      reach(w, next);
      for (int i = 0; i < 3; ++i)
        if (!(next[i] <= limit[i])) return *this;
      std::copy(next, next + 3, w);
    }
    // A margin the map keeps strictly inside: the same on every side (where its row sums are
    // below 1), else proportional to each side.
    const double scale = std::max({w[0], w[1], w[2]});
    for (int form = 0; form < 2; ++form) {
      double box[3];
      for (int i = 0; i < 3; ++i) box[i] = w[i] + 1e-9 + 1e-6 * (form == 0 ? scale : w[i]);
      reach(box, next);
      bool inside = true;
      for (int i = 0; i < 3; ++i) inside = inside && next[i] < box[i] && box[i] <= limit[i];
      if (!inside) continue;
      Auv3dof local = *this;
      local.u_bound = box[0], local.v_bound = box[1], local.r_bound = box[2];
      return local;
    }
    return *this;
  }
};

static_assert(Model<Auv3dof>);

}  // namespace hjtab::hjb
