// Compile-time Hamiltonians of the level-set solver: air3D (pursuit-evasion), Dubins car, and a
// unicycle with a speed range. Each model builds a Kernel<R> with its per-axis tables precomputed.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb::levelset {

// Sign of the control's optimisation: kMin for reaching a target (the control minimises the
// value), kMax for avoiding it. The disturbance always plays the opposite role.
enum class ControlMode { kMin, kMax };

namespace detail {
// cos/sin of the heading axis per node, so the hot loop calls no transcendental function.
template <class R>
struct HeadingTable {
  std::vector<R> c, s;
  HeadingTable(const Grid& g, std::size_t axis) {
    for (std::size_t i = 0; i < g.axis(axis).n; ++i) {
      c.push_back(static_cast<R>(std::cos(g.axis(axis).coordinate(i))));
      s.push_back(static_cast<R>(std::sin(g.axis(axis).coordinate(i))));
    }
  }
};
inline double sgn(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }
void check_dims(const Grid& g, std::size_t dims, std::string_view model);
}  // namespace detail

// air3D (ToolboxLS Examples/Reachability/air3D.m), relative coordinates (x, y, psi):
// x' = -vA + vB cos psi + a y, y' = vB sin psi - a x, psi' = b - a; the pursuer's turn rate b is
// the control (|b| <= b_max), the evader's a the disturbance (|a| <= a_max).
struct Air3D {
  static constexpr std::size_t kDim = 3;
  static constexpr std::string_view kName = "air3d";
  double v_a = 5.0, v_b = 5.0, a_max = 1.0, b_max = 1.0;
  ControlMode mode = ControlMode::kMin;

  template <class R>
  struct Kernel {
    detail::HeadingTable<R> h;
    R v_a, v_b, a_max, b_max, sign;  // sign = -1: control minimises
    R hamiltonian(const R* x, const std::size_t* idx, const R* p) const {
      const R c = h.c[idx[2]], s = h.s[idx[2]];
      const R sigma = p[0] * x[1] - p[1] * x[0] - p[2];
      return p[0] * (-v_a + v_b * c) + p[1] * v_b * s + sign * b_max * std::abs(p[2]) -
             sign * a_max * std::abs(sigma);
    }
    void alpha(const R* x, const std::size_t* idx, R* a) const {
      a[0] = std::abs(-v_a + v_b * h.c[idx[2]]) + a_max * std::abs(x[1]);
      a[1] = std::abs(v_b * h.s[idx[2]]) + a_max * std::abs(x[0]);
      a[2] = b_max + a_max;
    }
  };
  template <class R>
  Kernel<R> kernel(const Grid& g) const {
    detail::check_dims(g, kDim, kName);
    return {detail::HeadingTable<R>(g, 2),        R(v_a), R(v_b), R(a_max), R(b_max),
            R(mode == ControlMode::kMin ? -1 : 1)};
  }
  std::vector<double> optimal_control(std::span<const double>, std::span<const double> p) const {
    return {(mode == ControlMode::kMin ? -1.0 : 1.0) * b_max * detail::sgn(p[2])};
  }
  std::vector<double> optimal_disturbance(std::span<const double> x,
                                          std::span<const double> p) const {
    const double sigma = p[0] * x[1] - p[1] * x[0] - p[2];
    return {(mode == ControlMode::kMin ? 1.0 : -1.0) * a_max * detail::sgn(sigma)};
  }
};

// Dubins car (helperOC DubinsCar): x' = v cos th, y' = v sin th, th' = omega, |omega| <= w_max.
struct Dubins {
  static constexpr std::size_t kDim = 3;
  static constexpr std::string_view kName = "dubins";
  double v = 1.0, w_max = 1.0;
  ControlMode mode = ControlMode::kMin;

  template <class R>
  struct Kernel {
    detail::HeadingTable<R> h;
    R v, w_max, sign;
    R hamiltonian(const R*, const std::size_t* idx, const R* p) const {
      return v * (p[0] * h.c[idx[2]] + p[1] * h.s[idx[2]]) + sign * w_max * std::abs(p[2]);
    }
    void alpha(const R*, const std::size_t* idx, R* a) const {
      a[0] = std::abs(v * h.c[idx[2]]);
      a[1] = std::abs(v * h.s[idx[2]]);
      a[2] = w_max;
    }
  };
  template <class R>
  Kernel<R> kernel(const Grid& g) const {
    detail::check_dims(g, kDim, kName);
    return {detail::HeadingTable<R>(g, 2), R(v), R(w_max), R(mode == ControlMode::kMin ? -1 : 1)};
  }
  std::vector<double> optimal_control(std::span<const double>, std::span<const double> p) const {
    return {(mode == ControlMode::kMin ? -1.0 : 1.0) * w_max * detail::sgn(p[2])};
  }
};

// Unicycle with controls (v, omega), v in [v_min, v_max], |omega| <= w_max; same state as Dubins.
struct Unicycle {
  static constexpr std::size_t kDim = 3;
  static constexpr std::string_view kName = "unicycle";
  double v_min = 0.0, v_max = 1.0, w_max = 1.0;
  ControlMode mode = ControlMode::kMin;

  template <class R>
  struct Kernel {
    detail::HeadingTable<R> h;
    R v_min, v_max, v_abs, w_max, sign;
    R hamiltonian(const R*, const std::size_t* idx, const R* p) const {
      const R q = p[0] * h.c[idx[2]] + p[1] * h.s[idx[2]];
      const R lo = std::fmin(v_min * q, v_max * q), hi = std::fmax(v_min * q, v_max * q);
      return (sign < 0 ? lo : hi) + sign * w_max * std::abs(p[2]);
    }
    void alpha(const R*, const std::size_t* idx, R* a) const {
      a[0] = v_abs * std::abs(h.c[idx[2]]);
      a[1] = v_abs * std::abs(h.s[idx[2]]);
      a[2] = w_max;
    }
    // Over the costate box: the optimal speed is v_min or v_max by the sign of q = p . heading;
    // a box on which q keeps one sign admits one speed only (GLF/LLF/LLLF then differ).
    void alpha_range(const R*, const std::size_t* idx, const R* lo, const R* hi, R* a) const {
      const R c = h.c[idx[2]], s = h.s[idx[2]];
      const R qlo = (c >= 0 ? c * lo[0] : c * hi[0]) + (s >= 0 ? s * lo[1] : s * hi[1]);
      const R qhi = (c >= 0 ? c * hi[0] : c * lo[0]) + (s >= 0 ? s * hi[1] : s * lo[1]);
      // q > 0: the minimiser takes v_min, the maximiser v_max; q < 0 the other one.
      const R v_pos = sign < 0 ? v_min : v_max, v_neg = sign < 0 ? v_max : v_min;
      R v = R(0);
      if (qhi >= 0) v = std::fmax(v, std::abs(v_pos));
      if (qlo <= 0) v = std::fmax(v, std::abs(v_neg));
      a[0] = v * std::abs(c);
      a[1] = v * std::abs(s);
      a[2] = w_max;
    }
  };
  template <class R>
  Kernel<R> kernel(const Grid& g) const {
    detail::check_dims(g, kDim, kName);
    return {detail::HeadingTable<R>(g, 2),
            R(v_min),
            R(v_max),
            R(std::fmax(std::abs(v_min), std::abs(v_max))),
            R(w_max),
            R(mode == ControlMode::kMin ? -1 : 1)};
  }
  // (v, omega) optimising p . f at state x = (x, y, theta).
  std::vector<double> optimal_control(std::span<const double> x, std::span<const double> p) const {
    const double q = p[0] * std::cos(x[2]) + p[1] * std::sin(x[2]);
    const bool minimise = mode == ControlMode::kMin;
    const double v = (q >= 0) == minimise ? v_min : v_max;
    return {v, (minimise ? -1.0 : 1.0) * w_max * detail::sgn(p[2])};
  }
};

}  // namespace hjtab::hjb::levelset
