// Attainable-set error study (seed Proposition 2): Hausdorff distance between the cloud A_eps of
// constant controls from Omega_eps and a dense reference, next to the bound Delta (eps + Delta K_f
// K), K_f and K taken on the velocities reachable from x0 within Delta where the model can say.
#pragma once
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/model_params.hpp"
#include "hjtab/hjb/report/hausdorff.hpp"
#include "hjtab/nan_aware.hpp"

namespace hjtab::hjb::report {

struct AttainableOptions {
  std::vector<double> horizons{0.25, 0.5, 1.0, 2.0};  // Delta [s]
  // Omega_eps: this many uniform levels on every control axis. Levels l with (l - 1) dividing
  // reference_levels - 1 make A_eps a subset of the reference, so the distance is one-sided.
  std::vector<std::size_t> levels{2, 3, 5, 9};
  std::size_t reference_levels = 17;        // constant controls of the reference, per axis
  std::size_t reference_sequences = 20000;  // random piecewise-constant sequences added to it
  std::size_t reference_switches = 3;       // switches of those sequences within Delta
  std::size_t eps_samples = 65;             // control samples per axis when measuring eps
  std::vector<double> state;                // x0 (empty: zeros)
  std::uint64_t seed = 1;
};

struct AttainableRow {
  double horizon = 0;
  std::size_t levels = 0, alphabet_size = 0;
  double eps = 0;        // max over sampled u of min_i |f(x0, u) - f(x0, u_i)|
  double bound = 0;      // Delta (eps + Delta K_f K), K_f and K of this row
  double lipschitz_bound = 0, speed_bound = 0;  // on the box reachable from x0 within Delta
  double drift_rate = 0;  // the bound's |d/dt f(x(t), u)|: K_f K, or the model's tighter bound
  double hausdorff = 0;  // d_H(A_eps, reference)
  std::size_t points = 0, reference_points = 0;
};

struct AttainableStudy {
  std::string model;
  double lipschitz_bound = 0, speed_bound = 0;
  std::vector<AttainableRow> rows;
};

// Endpoints of RK4 trajectories from x0 (the integrator of the CLOUD sections), one per row of
// `controls` (segments x control_dim values each).
template <Model M>
PointCloud endpoints(const M& model, const std::vector<double>& x0,
                     const std::vector<double>& controls, std::size_t segments, double horizon) {
  constexpr std::size_t n = M::kStateDim, m = M::kControlDim;
  const std::size_t count = controls.size() / (segments * m);
  const double kf = model.lipschitz_bound();
  const double step = kf > 0 ? 0.5 / kf : horizon;
  CloudOptions o;
  o.horizon = horizon;
  PointCloud out{n, std::vector<double>(count * n)};
  const std::ptrdiff_t total = static_cast<std::ptrdiff_t>(count);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t j = 0; j < total; ++j) {
    double cost = 0;
    detail::integrate<M>(&model, x0.data(), &controls[static_cast<std::size_t>(j) * segments * m],
                         segments, horizon / double(segments), step, o,
                         &out.coords[static_cast<std::size_t>(j) * n], &cost);
  }
  return out;
}

// Uniform levels on every axis of the box, flattened (last control fastest).
template <Model M>
std::vector<double> uniform_controls(const M& model, std::size_t levels) {
  const auto lo = model.control_lower(), hi = model.control_upper();
  CloudOptions o;
  o.levels.assign(M::kControlDim, levels);
  std::vector<double> flat;
  for (const auto& u : cloud_alphabet({lo.begin(), lo.end()}, {hi.begin(), hi.end()}, o))
    flat.insert(flat.end(), u.begin(), u.end());
  return flat;
}

// eps of Prop. 2 for an alphabet, measured at x0 over `samples` uniform levels per axis.
template <Model M>
double alphabet_eps(const M& model, const std::vector<double>& x0,
                    const std::vector<double>& alphabet, std::size_t samples) {
  constexpr std::size_t n = M::kStateDim, m = M::kControlDim;
  const std::vector<double> probe = uniform_controls(model, samples);
  std::vector<double> fa(alphabet.size() / m * n);
  for (std::size_t i = 0; i < alphabet.size() / m; ++i)
    model.dynamics(x0.data(), &alphabet[i * m], &fa[i * n]);
  double worst = 0;
  for (std::size_t p = 0; p < probe.size() / m; ++p) {
    double f[n];
    model.dynamics(x0.data(), &probe[p * m], f);
    for (std::size_t k = 0; k < n; ++k)
      if (std::isnan(f[k]))
        throw Error(ErrorCode::kNumerical,
                    "attainable study: the model's dynamics give NaN for probe control " +
                        std::to_string(p) + ", state " + std::to_string(k));
    double best = INFINITY;
    for (std::size_t i = 0; i < fa.size() / n; ++i) {
      double d2 = 0;
      for (std::size_t k = 0; k < n; ++k) d2 += (f[k] - fa[i * n + k]) * (f[k] - fa[i * n + k]);
      best = nan_aware_min(best, d2);  // a NaN alphabet derivative must not vanish from eps
    }
    worst = nan_aware_max(worst, best);
  }
  return std::sqrt(worst);
}

// The model whose K_f and K hold where trajectories from x0 can be within `horizon` (a model with
// a state-dependent bound says so with on_reachable_box); the model itself otherwise.
template <Model M>
M on_reachable_box(const M& model, const std::vector<double>& x0, double horizon) {
  if constexpr (requires { { model.on_reachable_box(x0.data(), horizon) } -> std::same_as<M>; })
    return model.on_reachable_box(x0.data(), horizon);
  else
    return model;
}

// Proposition 2's proof bounds |f(x(s), u) - f(x0, u)| by K_f K s; a model that bounds that rate
// directly (drift_rate_bound) gives the smaller of the two.
template <Model M>
double drift_rate_bound(const M& model) {
  const double product = model.lipschitz_bound() * model.speed_bound();
  if constexpr (requires { { model.drift_rate_bound() } -> std::convertible_to<double>; })
    return std::min(product, model.drift_rate_bound());
  else
    return product;
}

// The study over every (horizon, levels) pair of `options`.
template <Model M>
AttainableStudy attainable_study(const M& model, const AttainableOptions& options) {
  constexpr std::size_t n = M::kStateDim, m = M::kControlDim;
  std::vector<double> x0 = options.state;
  if (x0.empty()) x0.assign(n, 0.0);
  if (x0.size() != n)
    throw Error(ErrorCode::kInvalidArgument, "report: state has " + std::to_string(x0.size()) +
                                                 " entries, expected " + std::to_string(n));
  AttainableStudy study{std::string(M::kName), model.lipschitz_bound(), model.speed_bound(), {}};
  const auto lo = model.control_lower(), hi = model.control_upper();
  // The reference: every constant control of the fine alphabet plus random switching sequences.
  const std::size_t S = options.reference_switches + 1;
  const std::vector<double> fine = uniform_controls(model, options.reference_levels);
  std::vector<double> seq;
  for (std::size_t i = 0; i < fine.size() / m; ++i)
    for (std::size_t s = 0; s < S; ++s) seq.insert(seq.end(), &fine[i * m], &fine[i * m] + m);
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t j = 0; j < options.reference_sequences; ++j)
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t k = 0; k < m; ++k) {
        const double r = unit(rng);  // a third at the box ends: bang-bang shapes the boundary
        const double t = r < 1.0 / 6 ? 0.0 : r > 5.0 / 6 ? 1.0 : unit(rng);
        seq.push_back(lo[k] + t * (hi[k] - lo[k]));
      }
  for (double horizon : options.horizons) {
    if (!(horizon > 0))
      throw Error(ErrorCode::kInvalidArgument,
                  "report: horizon " + std::to_string(horizon) + ", expected > 0");
    const PointCloud reference = endpoints(model, x0, seq, S, horizon);
    const M local = on_reachable_box(model, x0, horizon);
    for (std::size_t levels : options.levels) {
      const std::vector<double> alphabet = uniform_controls(model, levels);
      const PointCloud cloud = endpoints(model, x0, alphabet, 1, horizon);
      AttainableRow row;
      row.horizon = horizon;
      row.levels = levels;
      row.alphabet_size = alphabet.size() / m;
      row.eps = alphabet_eps(model, x0, alphabet, options.eps_samples);
      row.lipschitz_bound = local.lipschitz_bound();
      row.speed_bound = local.speed_bound();
      row.drift_rate = drift_rate_bound(local);
      row.bound = horizon * (row.eps + horizon * row.drift_rate);
      row.hausdorff = hausdorff(cloud, reference);
      row.points = cloud.size();
      row.reference_points = reference.size();
      study.rows.push_back(row);
    }
  }
  return study;
}

// By spec name with the model's default parameters; throws kInvalidArgument for an unknown name.
AttainableStudy attainable_study(std::string_view model_name, const AttainableOptions& options);
// ... for a model with the parameters a table was built with (model_params.hpp).
AttainableStudy attainable_study(const AnyModel& model, const AttainableOptions& options);

}  // namespace hjtab::hjb::report
