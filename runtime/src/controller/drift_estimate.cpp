// A current estimator from the observed drift: what the plan's z* missed, per second of horizon,
// corrects the drift in use (a first-order filter; the caller sets the result as the new drift).
#include <cmath>

#include "controller/scan_internal.h"

extern "C" {

hjt_status hjt_controller_estimate_drift(const hjt_controller* c, const hjt_asmpc_out* plan,
                                         const double* measured, double gain, double* estimate) {
  if (!c || !plan || !measured || !estimate || !(gain > 0 && gain <= 1)) return HJT_ERR_ARGUMENT;
  const hjtab::runtime::detail::CloudView& v = c->cloud;
  const std::uint32_t n = v.h.state_dim;
  if (!hjtab::runtime::detail::finite_state(measured, n) || !hjtab::runtime::detail::finite_state(plan->predicted, n))
    return HJT_ERR_ARGUMENT;
  double next[HJT_MAX_DIMS] = {0};
  double unit[HJT_MAX_DIMS] = {0};
  for (std::uint32_t k = 0; k < n; ++k) {
    unit[k] = 1.0;  // only coordinates a drift may move are estimated (not the heading, not u, v, r)
    const bool movable = hjtab::runtime::detail::drift_allowed(v, unit);
    unit[k] = 0.0;
    next[k] = movable ? c->drift[k] + gain * (measured[k] - plan->predicted[k]) / v.h.horizon : 0.0;
  }
  if (!hjtab::runtime::detail::finite_state(next, n)) return HJT_ERR_ARGUMENT;
  for (std::uint32_t k = 0; k < n; ++k) estimate[k] = next[k];
  return HJT_OK;
}

}  // extern "C"
