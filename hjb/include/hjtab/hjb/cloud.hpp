// Offline attainable-set clouds (seed section IV): endpoints, controls and running costs of RK4
// trajectories with piecewise-constant controls from Omega_eps, as the bytes of a CLOUD section.
#pragma once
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
};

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

// The CLOUD section payload (codec NONE) for `model`: SE(2) clouds when the model is invariant
// under planar motions now, translation clouds when f does not depend on the state (K_f = 0).
template <Model M>
std::vector<unsigned char> make_cloud_section(const M& model, const CloudOptions& options) {
  detail::CloudLayout layout;
  layout.state_dim = static_cast<std::uint32_t>(M::kStateDim);
  layout.control_dim = static_cast<std::uint32_t>(M::kControlDim);
  if (M::kSe2Invariant && model.se2_invariant()) {
    layout.flags = 1u;  // HJT_CLOUD_SE2
    for (int k = 0; k < 3; ++k) layout.se2_axes[k] = M::kSe2Axes[k];
  } else if (model.lipschitz_bound() == 0.0) {
    layout.flags = 2u;  // HJT_CLOUD_TRANSLATE
  } else {
    throw Error(ErrorCode::kUnsupported, std::string("cloud: model '") + std::string(M::kName) +
                                             "' is neither SE(2)- nor translation-invariant with "
                                             "these parameters (a current breaks rotation invariance)");
  }
  const double kf = model.lipschitz_bound();
  layout.rk4_step = options.max_step > 0 ? options.max_step : (kf > 0 ? 0.5 / kf : options.horizon);
  const auto lo = model.control_lower(), hi = model.control_upper();
  const auto alphabet = cloud_alphabet({lo.begin(), lo.end()}, {hi.begin(), hi.end()}, options);
  return detail::build_cloud_section(&model, &detail::integrate<M>, layout, alphabet, options);
}

// By spec name, with the model's default parameters.
std::vector<unsigned char> make_cloud_section(std::string_view model_name, const CloudOptions& options);

}  // namespace hjtab::hjb
