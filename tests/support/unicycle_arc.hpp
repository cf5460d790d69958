// The exact unicycle plant over one control period (the arc of constant speed and turn rate),
// for closed-loop tests and benchmarks that fly a controller without the sim module.
#pragma once
#include <cmath>

namespace hjtab::test {

// Advances pose s = (x, y, psi) by d seconds at speed u and turn rate r; psi is not wrapped.
inline void unicycle_arc(double* s, double u, double r, double d) {
  const double lx = std::abs(r) < 1e-12 ? u * d : u / r * std::sin(r * d);
  const double ly = std::abs(r) < 1e-12 ? 0.0 : u / r * (1 - std::cos(r * d));
  const double c = std::cos(s[2]), sn = std::sin(s[2]);
  s[0] += c * lx - sn * ly;
  s[1] += sn * lx + c * ly;
  s[2] += r * d;
}

}  // namespace hjtab::test
