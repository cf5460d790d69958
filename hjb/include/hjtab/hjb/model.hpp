// The model contract: a control system x' = f(x, u) with a box of controls, the bounds the error
// estimates need (K_f, K) and what the attainable-set code needs to know about its symmetries.
#pragma once
#include <array>
#include <concepts>
#include <cstddef>
#include <string_view>

namespace hjtab::hjb {

// A model is a small value type used as a template argument in the hot loops (no virtual calls).
//   kName                      spec name ("unicycle", ...)
//   kStateDim, kControlDim     sizes
//   kStateNames, kControlNames names, in state / control order
//   dynamics(x, u, dx)         writes f(x, u) into dx (kStateDim entries); no allocation
//   control_lower(), control_upper()   the control box Omega (kControlDim entries each)
//   lipschitz_bound()          K_f: |f(x,u) - f(z,u)| <= K_f |x - z| on the model's state domain
//   speed_bound()              K:   |f(x, u)| <= K on that domain, for every u in Omega
//   kSe2Invariant, kSe2Axes    whether f commutes with planar rotation + translation of the state
//                              indices kSe2Axes = {x, y, psi} when the model's current is zero
//   se2_invariant()            kSe2Invariant and no current now: a world-frame current breaks the
//                              rotation part (translation invariance still holds)
//   kTranslationAxes (optional) std::array<bool, kStateDim>: true for states f does not depend
//                              on; the solver then precomputes feet per layer of the other states
//   kDisturbanceDim (optional, 0 when absent) with disturbance_lower(), disturbance_upper() and
//                              dynamics(x, u, d, dx): a game; the SL solver takes the upper value
//                              min_u max_d over the control and disturbance samples
// Models whose speed is not bounded by the dynamics alone (double integrator, AUV body
// velocities) carry the state-domain bounds that K_f and K are computed on.
template <class M>
concept Model = requires(const M m, const double* x, const double* u, double* dx) {
  { M::kName } -> std::convertible_to<std::string_view>;
  { M::kStateDim } -> std::convertible_to<std::size_t>;
  { M::kControlDim } -> std::convertible_to<std::size_t>;
  { M::kSe2Invariant } -> std::convertible_to<bool>;
  { M::kSe2Axes } -> std::convertible_to<std::array<int, 3>>;
  { M::kStateNames } -> std::convertible_to<std::array<std::string_view, M::kStateDim>>;
  { M::kControlNames } -> std::convertible_to<std::array<std::string_view, M::kControlDim>>;
  { m.dynamics(x, u, dx) } -> std::same_as<void>;
  { m.control_lower() } -> std::convertible_to<std::array<double, M::kControlDim>>;
  { m.control_upper() } -> std::convertible_to<std::array<double, M::kControlDim>>;
  { m.lipschitz_bound() } -> std::convertible_to<double>;
  { m.speed_bound() } -> std::convertible_to<double>;
  { m.se2_invariant() } -> std::convertible_to<bool>;
};

// kSe2Axes of a model without a planar pose.
inline constexpr std::array<int, 3> kNoSe2Axes{-1, -1, -1};

}  // namespace hjtab::hjb
