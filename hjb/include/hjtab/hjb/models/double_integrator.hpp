// Double integrator (p, v): p' = v, v' = u with |u| <= umax; the linear system of the LQ check.
// Its speed is bounded only on a state domain, so the model carries the bound |v| <= vbound.
#pragma once
#include <array>
#include <cmath>
#include <string_view>

#include "hjtab/hjb/model.hpp"

namespace hjtab::hjb {

struct DoubleIntegrator {
  static constexpr std::string_view kName = "double_integrator";
  static constexpr std::size_t kStateDim = 2;
  static constexpr std::size_t kControlDim = 1;
  static constexpr bool kSe2Invariant = false;
  static constexpr std::array<int, 3> kSe2Axes = kNoSe2Axes;
  static constexpr std::array<bool, 2> kTranslationAxes{true, false};  // f(v, u)
  static constexpr std::array<std::string_view, 2> kStateNames{"p", "v"};
  static constexpr std::array<std::string_view, 1> kControlNames{"a"};

  double umax = 1.0;    // [m/s^2]
  double vbound = 1.0;  // |v| on the state domain [m/s], for speed_bound()

  void dynamics(const double* x, const double* u, double* dx) const {
    dx[0] = x[1];
    dx[1] = u[0];
  }
  std::array<double, 1> control_lower() const { return {-umax}; }
  std::array<double, 1> control_upper() const { return {umax}; }
  double lipschitz_bound() const { return 1.0; }  // |A| = 1 for A = [[0, 1], [0, 0]]
  double speed_bound() const { return std::hypot(vbound, umax); }
  bool se2_invariant() const { return false; }
};

static_assert(Model<DoubleIntegrator>);

}  // namespace hjtab::hjb
