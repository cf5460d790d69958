// Kinematic unicycle (x, y, psi): x' = v cos psi, y' = v sin psi, psi' = omega, and the Dubins
// car (constant speed v, only omega is controlled). Both are invariant under planar motions.
#pragma once
#include <array>
#include <cmath>
#include <string_view>

#include "hjtab/hjb/model.hpp"

namespace hjtab::hjb {

struct Unicycle {
  static constexpr std::string_view kName = "unicycle";
  static constexpr std::size_t kStateDim = 3;
  static constexpr std::size_t kControlDim = 2;
  static constexpr bool kSe2Invariant = true;
  static constexpr std::array<int, 3> kSe2Axes{0, 1, 2};
  static constexpr std::array<bool, 3> kTranslationAxes{true, true, false};  // f(psi, u)
  static constexpr std::array<std::string_view, 3> kStateNames{"x", "y", "psi"};
  static constexpr std::array<std::string_view, 2> kControlNames{"v", "omega"};

  double vmin = 0.0;  // [m/s]
  double vmax = 1.0;
  double wmax = 1.0;  // [rad/s]

  void dynamics(const double* x, const double* u, double* dx) const {
    dx[0] = u[0] * std::cos(x[2]);
    dx[1] = u[0] * std::sin(x[2]);
    dx[2] = u[1];
  }
  std::array<double, 2> control_lower() const { return {vmin, -wmax}; }
  std::array<double, 2> control_upper() const { return {vmax, wmax}; }
  // |df/dx| = |v| (only the heading column is nonzero).
  double lipschitz_bound() const { return std::max(std::abs(vmin), std::abs(vmax)); }
  double speed_bound() const { return std::hypot(lipschitz_bound(), wmax); }
  bool se2_invariant() const { return true; }
};

struct Dubins {
  static constexpr std::string_view kName = "dubins";
  static constexpr std::size_t kStateDim = 3;
  static constexpr std::size_t kControlDim = 1;
  static constexpr bool kSe2Invariant = true;
  static constexpr std::array<int, 3> kSe2Axes{0, 1, 2};
  static constexpr std::array<bool, 3> kTranslationAxes{true, true, false};
  static constexpr std::array<std::string_view, 3> kStateNames{"x", "y", "psi"};
  static constexpr std::array<std::string_view, 1> kControlNames{"omega"};

  double v = 1.0;     // constant speed [m/s]
  double wmax = 1.0;  // [rad/s]

  void dynamics(const double* x, const double* u, double* dx) const {
    dx[0] = v * std::cos(x[2]);
    dx[1] = v * std::sin(x[2]);
    dx[2] = u[0];
  }
  std::array<double, 1> control_lower() const { return {-wmax}; }
  std::array<double, 1> control_upper() const { return {wmax}; }
  double lipschitz_bound() const { return std::abs(v); }
  double speed_bound() const { return std::hypot(v, wmax); }
  bool se2_invariant() const { return true; }
};

static_assert(Model<Unicycle> && Model<Dubins>);

}  // namespace hjtab::hjb
