// Offline attainable-set clouds (seed section IV): endpoints, controls and running costs of RK4
// trajectories with piecewise-constant controls from Omega_eps, as the bytes of a CLOUD section.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/hjb/model.hpp"

namespace hjtab::hjb {

struct CloudFamilyAxis {
  std::size_t state_index = 0;  // e.g. 3, 4, 5 for the AUV's u, v, r
  double lo = 0, hi = 0;
  std::size_t n = 1;
};

// What a spec's [cloud] table says. The running cost is l(x, u) = time_weight + sum_k R_k u_k^2.
struct CloudOptions {
  double horizon = 1.0;                       // Delta [s]
  std::vector<std::size_t> levels;            // Omega_eps: levels per control axis of the box
  std::vector<std::vector<double>> alphabet;  // or an explicit Omega_eps (overrides levels)
  std::size_t switches = 0;                   // N: the control may change N times in Delta
  std::size_t ras_steps = 0;                  // N_T: store constant-control states at k Delta/N_T
  double max_step = 0;                        // RK4 step bound; 0: from the model (0.5 / K_f)
  std::vector<double> reference;              // reference state (empty: zeros)
  std::vector<CloudFamilyAxis> family;        // clouds over body velocities (auv3dof)
  double time_weight = 1.0;
  std::vector<double> control_weights;        // R, one per control (empty: zeros)
  // Uniform world-frame drifts (a current), one state-sized rate vector for every situation or one
  // per situation of the table: the controller adds drift * t to the states it reaches. Filled
  // from the model's `current` by make_cloud_section / make_situation_cloud.
  std::vector<std::vector<double>> drifts;
};

// Models whose dynamics are f0(x, u) + (current, 0, ...): a uniform current on the first axes.
template <class M>
concept HasCurrent = requires(M m) {
  m.current.size();
  m.current[0] = 0.0;
};

// The drift of `model` as a state-sized rate vector (zeros for models without a current).
template <Model M>
std::vector<double> model_drift(const M& model) {
  std::vector<double> d(M::kStateDim, 0.0);
  if constexpr (HasCurrent<M>)
    for (std::size_t i = 0; i < model.current.size() && i < d.size(); ++i) d[i] = model.current[i];
  return d;
}

// `model` without its current: what the cloud stores, the current being added as a drift.
template <Model M>
M still_water(const M& model) {
  M m = model;
  if constexpr (HasCurrent<M>)
    for (auto& c : m.current) c = 0.0;
  return m;
}

// The alphabet Omega_eps the options describe (uniform levels include both box ends).
std::vector<std::vector<double>> cloud_alphabet(const std::vector<double>& lower,
                                                const std::vector<double>& upper,
                                                const CloudOptions& options);

namespace detail {

// Shape-independent part: header, checks and layout; the model only integrates trajectories.
struct CloudLayout {
  std::uint32_t state_dim = 0, control_dim = 0, flags = 0;
  int se2_axes[3] = {-1, -1, -1};
  double rk4_step = 0;
};
using TrajectoryFn = void (*)(const void* model, const double* x0, const double* controls,
                              std::size_t segments, double segment_time, double step,
                              const CloudOptions& options, double* x_out, double* cost_out);
std::vector<unsigned char> build_cloud_section(const void* model, TrajectoryFn fn,
                                               const CloudLayout& layout,
                                               const std::vector<std::vector<double>>& alphabet,
                                               const CloudOptions& options);

template <Model M>
void integrate(const void* mp, const double* x0, const double* controls, std::size_t segments,
               double segment_time, double step, const CloudOptions& o, double* x_out,
               double* cost_out) {
  const M& m = *static_cast<const M*>(mp);
  constexpr std::size_t n = M::kStateDim, nu = M::kControlDim;
  double x[n + 1], k1[n + 1], k2[n + 1], k3[n + 1], k4[n + 1], tmp[n + 1];
  for (std::size_t i = 0; i < n; ++i) x[i] = x0[i];
  x[n] = 0.0;
  const std::size_t substeps = static_cast<std::size_t>(std::ceil(segment_time / step - 1e-9));
  const double h = segment_time / static_cast<double>(substeps);
  for (std::size_t s = 0; s < segments; ++s) {
    const double* u = controls + s * nu;
    double l = o.time_weight;
    for (std::size_t k = 0; k < nu && k < o.control_weights.size(); ++k) l += o.control_weights[k] * u[k] * u[k];
    auto f = [&](const double* y, double* dy) {
      m.dynamics(y, u, dy);
      dy[n] = l;  // the running cost as an extra state (seed: y' = l)
    };
    for (std::size_t it = 0; it < substeps; ++it) {
      f(x, k1);
      for (std::size_t i = 0; i <= n; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
      f(tmp, k2);
      for (std::size_t i = 0; i <= n; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
      f(tmp, k3);
      for (std::size_t i = 0; i <= n; ++i) tmp[i] = x[i] + h * k3[i];
      f(tmp, k4);
      for (std::size_t i = 0; i <= n; ++i) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
  for (std::size_t i = 0; i < n; ++i) x_out[i] = x[i];
  *cost_out = x[n];
}

}  // namespace detail

template <Model M>
std::vector<unsigned char> make_cloud_section(const M& model, const CloudOptions& options);

namespace detail {
// Throws unless f(model) - f(still_water(model)) is the model's drift (the shift is exact only
// then), checked at `state` for every alphabet control.
void check_drift_is_additive(const void* model, const void* still, void (*f)(const void*, const double*, const double*, double*),
                             std::size_t n, const std::vector<double>& drift,
                             const std::vector<std::vector<double>>& alphabet, const double* state,
                             std::string_view name);
template <Model M>
void dynamics_of(const void* m, const double* x, const double* u, double* dx) {
  static_cast<const M*>(m)->dynamics(x, u, dx);
}
// Throws (kUnsupported) unless f commutes with planar motions on the axes `se2` (x, y, heading):
// f(g x) = g_* f(x) at probe states in the box [lo, hi] for every alphabet control. A custom
// model only declares its se2 axes; the cloud's rotate-and-translate is exact only when this holds.
void check_se2_invariant(const void* model, void (*f)(const void*, const double*, const double*, double*),
                         std::size_t n, const std::array<int, 3>& se2, const std::vector<double>& lo,
                         const std::vector<double>& hi,
                         const std::vector<std::vector<double>>& alphabet, std::string_view name);
// A custom model (hjb/custom/custom_model.hpp): it exposes the compiled model it flies.
template <class M>
concept CompiledCustom = requires(const M& m) { m.compiled().info.se2_axes; };
}  // namespace detail

// The CLOUD section payload (codec NONE) for `model`: SE(2) clouds when the model is invariant
// under planar motions now, translation clouds when f does not depend on the state (K_f = 0). A
// model's uniform current is not integrated into the endpoints but stored as a drift.
template <Model M>
std::vector<unsigned char> make_cloud_section(const M& current_model, const CloudOptions& given) {
  const M model = still_water(current_model);
  CloudOptions options = given;
  const std::vector<double> drift = model_drift(current_model);
  bool drifting = false;
  for (double d : drift) drifting = drifting || d != 0.0;
  if (options.drifts.empty() && drifting) options.drifts = {drift};
  detail::CloudLayout layout;
  layout.state_dim = static_cast<std::uint32_t>(M::kStateDim);
  layout.control_dim = static_cast<std::uint32_t>(M::kControlDim);
  const auto lo = model.control_lower(), hi = model.control_upper();
  const auto alphabet = cloud_alphabet({lo.begin(), lo.end()}, {hi.begin(), hi.end()}, options);
  if constexpr (detail::CompiledCustom<M>) {  // the spec's se2 axes (checked), or f reads no state
    const auto& in = model.compiled().info;
    bool reads_state = false;
    for (bool t : in.translation) reads_state = reads_state || !t;
    if (in.se2_axes[0] >= 0) {
      std::vector<double> slo, shi;
      for (const auto& b : in.states) slo.push_back(b.lo), shi.push_back(b.hi);
      detail::check_se2_invariant(&model, &detail::dynamics_of<M>, M::kStateDim, in.se2_axes, slo,
                                  shi, alphabet, "custom");
      layout.flags = 1u;  // HJT_CLOUD_SE2
      for (int k = 0; k < 3; ++k) layout.se2_axes[k] = in.se2_axes[k];
    } else if (!reads_state) {
      layout.flags = 2u;  // HJT_CLOUD_TRANSLATE
    } else {
      throw Error(ErrorCode::kUnsupported,
                  "cloud: the custom model's f reads the state and the spec declares no se2 axes: a "
                  "cloud is rotated and translated to the vehicle's pose (declare se2 = [x, y, "
                  "heading] when f is invariant under planar motions)");
    }
  } else if (M::kSe2Invariant && model.se2_invariant()) {
    layout.flags = 1u;  // HJT_CLOUD_SE2
    for (int k = 0; k < 3; ++k) layout.se2_axes[k] = M::kSe2Axes[k];
  } else if (model.lipschitz_bound() == 0.0) {
    layout.flags = 2u;  // HJT_CLOUD_TRANSLATE
  } else {
    throw Error(ErrorCode::kUnsupported, std::string("cloud: model '") + std::string(M::kName) +
                                             "' is neither SE(2)- nor translation-invariant with "
                                             "these parameters");
  }
  const double kf = model.lipschitz_bound();
  layout.rk4_step = options.max_step > 0 ? options.max_step : (kf > 0 ? 0.5 / kf : options.horizon);
  if (drifting) {
    std::vector<double> at(M::kStateDim, 0.0);
    for (std::size_t k = 0; k < options.reference.size() && k < at.size(); ++k) at[k] = options.reference[k];
    detail::check_drift_is_additive(&current_model, &model, &detail::dynamics_of<M>, M::kStateDim,
                                    drift, alphabet, at.data(), M::kName);
  }
  return detail::build_cloud_section(&model, &detail::integrate<M>, layout, alphabet, options);
}

// By spec name, with the model's default parameters.
std::vector<unsigned char> make_cloud_section(std::string_view model_name, const CloudOptions& options);

}  // namespace hjtab::hjb
