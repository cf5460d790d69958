// The [model] table of a spec read into the model type: every parameter by name, with its default
// and allowed range; shared by the solver entry and by readers of a table's stored metadata.
#pragma once
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "hjtab/hjb/spec_fields.hpp"
#include "hjtab/hjb/models.hpp"

namespace hjtab::hjb::detail {

// A world-frame current: current = [wx, wy(, wz)] or current_speed with current_direction [deg].
template <std::size_t N>
inline std::array<double, N> read_current(Fields& f) {
  std::array<double, N> w{};
  if (f.has("current")) {
    const auto v = f.numbers("current", {}, N);
    std::copy(v.begin(), v.end(), w.begin());
  }
  if (f.has("current_speed") || f.has("current_direction")) {
    if (f.has("current")) f.fail("current_speed", "both current and current_speed", "one of them");
    const double s = f.number("current_speed", 0.0, 0.0);
    const double d = f.number("current_direction", 0.0) * std::numbers::pi / 180.0;
    w[0] = s * std::cos(d);
    w[1] = s * std::sin(d);
  }
  return w;
}

inline Integrator2 read_model(Fields& f, Integrator2) {
  Integrator2 m;
  m.vmax = f.number("vmax", m.vmax, 0.0, INFINITY, true);
  m.current = read_current<2>(f);
  return m;
}
inline Integrator3 read_model(Fields& f, Integrator3) {
  Integrator3 m;
  m.vmax = f.number("vmax", m.vmax, 0.0, INFINITY, true);
  m.current = read_current<3>(f);
  return m;
}
inline Unicycle read_model(Fields& f, Unicycle) {
  Unicycle m;
  m.vmin = f.number("vmin", m.vmin);
  m.vmax = f.number("vmax", m.vmax, m.vmin);
  m.wmax = f.number("wmax", m.wmax, 0.0);
  return m;
}
inline Dubins read_model(Fields& f, Dubins) {
  Dubins m;
  m.v = f.number("v", m.v);
  m.wmax = f.number("wmax", m.wmax, 0.0);
  return m;
}
inline DoubleIntegrator read_model(Fields& f, DoubleIntegrator) {
  DoubleIntegrator m;
  m.umax = f.number("umax", m.umax, 0.0, INFINITY, true);
  m.vbound = f.number("vbound", m.vbound, 0.0);
  return m;
}
inline std::array<double, 2> interval(Fields& f, const std::string& key, std::array<double, 2> def) {
  const auto v = f.numbers(key, {def[0], def[1]}, 2);
  if (!(v[1] >= v[0])) f.fail(key, Fields::show(*f.node(key)), "[lo, hi] with lo <= hi");
  return {v[0], v[1]};
}
inline Auv3dof read_model(Fields& f, Auv3dof) {
  Auv3dof m;
  m.m = f.number("m", m.m, 0.0, INFINITY, true);
  m.izz = f.number("izz", m.izz, 0.0, INFINITY, true);
  m.x_udot = f.number("x_udot", m.x_udot, -INFINITY, 0.0);
  m.y_vdot = f.number("y_vdot", m.y_vdot, -INFINITY, 0.0);
  m.n_rdot = f.number("n_rdot", m.n_rdot, -INFINITY, 0.0);
  m.x_uu = f.number("x_uu", m.x_uu, -INFINITY, 0.0);
  m.y_vv = f.number("y_vv", m.y_vv, -INFINITY, 0.0);
  m.n_rr = f.number("n_rr", m.n_rr, -INFINITY, 0.0);
  m.tau_u = interval(f, "tau_u", m.tau_u);
  m.tau_r = interval(f, "tau_r", m.tau_r);
  m.current = read_current<2>(f);
  m.u_bound = f.number("u_bound", m.u_bound, 0.0);
  m.v_bound = f.number("v_bound", m.v_bound, 0.0);
  m.r_bound = f.number("r_bound", m.r_bound, 0.0);
  return m;
}
inline AuvKinematic read_model(Fields& f, AuvKinematic) {
  AuvKinematic m;
  m.umin = f.number("umin", m.umin);
  m.umax = f.number("umax", m.umax, m.umin);
  m.rmax = f.number("rmax", m.rmax, 0.0);
  m.current = read_current<2>(f);
  return m;
}

}  // namespace hjtab::hjb::detail
