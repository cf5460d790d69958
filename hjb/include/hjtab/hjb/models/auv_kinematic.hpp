// The reduced AUV model on which its value functions are computed: pose (x, y, psi) with surge
// speed and yaw rate as bounded controls, drifted by a constant world-frame current.
#pragma once
#include <array>
#include <cmath>
#include <string_view>

#include "hjtab/hjb/model.hpp"

namespace hjtab::hjb {

// x' = u cos psi + wx, y' = u sin psi + wy, psi' = r, u in [umin, umax], r in [-rmax, rmax].
struct AuvKinematic {
  static constexpr std::string_view kName = "auv_kinematic";
  static constexpr std::size_t kStateDim = 3;
  static constexpr std::size_t kControlDim = 2;
  static constexpr bool kSe2Invariant = true;  // when current == 0
  static constexpr std::array<int, 3> kSe2Axes{0, 1, 2};
  static constexpr std::array<bool, 3> kTranslationAxes{true, true, false};  // f(psi, u)
  static constexpr std::array<std::string_view, 3> kStateNames{"x", "y", "psi"};
  static constexpr std::array<std::string_view, 2> kControlNames{"u", "r"};

  double umin = 0.0;   // [m/s]; REMUS-100 cruises at about 1.5 m/s
  double umax = 1.5;
  double rmax = 0.5;   // [rad/s]
  std::array<double, 2> current{0, 0};  // world frame [m/s]

  void dynamics(const double* x, const double* u, double* dx) const {
    dx[0] = u[0] * std::cos(x[2]) + current[0];
    dx[1] = u[0] * std::sin(x[2]) + current[1];
    dx[2] = u[1];
  }
  std::array<double, 2> control_lower() const { return {umin, -rmax}; }
  std::array<double, 2> control_upper() const { return {umax, rmax}; }
  double lipschitz_bound() const { return std::max(std::abs(umin), std::abs(umax)); }
  double speed_bound() const {
    return std::hypot(lipschitz_bound() + std::hypot(current[0], current[1]), rmax);
  }
  bool se2_invariant() const { return current[0] == 0.0 && current[1] == 0.0; }
};

static_assert(Model<AuvKinematic>);

}  // namespace hjtab::hjb
