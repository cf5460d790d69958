// Integrator x' = u + w with |u| <= vmax (2D and 3D) and a constant current w (Zermelo's problem).
// The control ball is parametrised as a box: speed in [0, vmax] and heading (2D) or azimuth/elevation (3D).
#pragma once
#include <array>
#include <cmath>
#include <numbers>
#include <string_view>

#include "hjtab/hjb/model.hpp"

namespace hjtab::hjb {

struct Integrator2 {
  static constexpr std::string_view kName = "integrator2d";
  static constexpr std::size_t kStateDim = 2;
  static constexpr std::size_t kControlDim = 2;
  static constexpr bool kSe2Invariant = false;  // no heading state
  static constexpr std::array<int, 3> kSe2Axes = kNoSe2Axes;
  static constexpr std::array<bool, 2> kTranslationAxes{true, true};  // f ignores x
  static constexpr std::array<std::string_view, 2> kStateNames{"x", "y"};
  static constexpr std::array<std::string_view, 2> kControlNames{"speed", "heading"};

  double vmax = 1.0;                    // [m/s]
  std::array<double, 2> current{0, 0};  // w, world frame [m/s]

  void dynamics(const double* /*x*/, const double* u, double* dx) const {
    dx[0] = u[0] * std::cos(u[1]) + current[0];
    dx[1] = u[0] * std::sin(u[1]) + current[1];
  }
  std::array<double, 2> control_lower() const { return {0.0, -std::numbers::pi}; }
  std::array<double, 2> control_upper() const { return {vmax, std::numbers::pi}; }
  double lipschitz_bound() const { return 0.0; }
  double speed_bound() const { return vmax + std::hypot(current[0], current[1]); }
  bool se2_invariant() const { return false; }
};

struct Integrator3 {
  static constexpr std::string_view kName = "integrator3d";
  static constexpr std::size_t kStateDim = 3;
  static constexpr std::size_t kControlDim = 3;
  static constexpr bool kSe2Invariant = false;
  static constexpr std::array<int, 3> kSe2Axes = kNoSe2Axes;
  static constexpr std::array<bool, 3> kTranslationAxes{true, true, true};
  static constexpr std::array<std::string_view, 3> kStateNames{"x", "y", "z"};
  static constexpr std::array<std::string_view, 3> kControlNames{"speed", "azimuth", "elevation"};

  double vmax = 1.0;
  std::array<double, 3> current{0, 0, 0};

  void dynamics(const double* /*x*/, const double* u, double* dx) const {
    const double ce = std::cos(u[2]);
    dx[0] = u[0] * ce * std::cos(u[1]) + current[0];
    dx[1] = u[0] * ce * std::sin(u[1]) + current[1];
    dx[2] = u[0] * std::sin(u[2]) + current[2];
  }
  std::array<double, 3> control_lower() const {
    return {0.0, -std::numbers::pi, -std::numbers::pi / 2};
  }
  std::array<double, 3> control_upper() const {
    return {vmax, std::numbers::pi, std::numbers::pi / 2};
  }
  double lipschitz_bound() const { return 0.0; }
  double speed_bound() const {
    return vmax + std::sqrt(current[0] * current[0] + current[1] * current[1] +
                            current[2] * current[2]);
  }
  bool se2_invariant() const { return false; }
};

static_assert(Model<Integrator2> && Model<Integrator3>);

}  // namespace hjtab::hjb
