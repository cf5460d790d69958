// RAS-MPC sub-steps: re-steer toward the plan's z* through the backward attainable set of z*,
// under constant controls or controls switching once at a sub-step boundary.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "table/locate.h"
#include "controller/scan_internal.h"

namespace {

using hjtab::runtime::detail::CloudView;
using hjtab::runtime::detail::drifted;
using hjtab::runtime::detail::finite_state;
using hjtab::runtime::detail::scaled_norm;
using hjtab::runtime::detail::transform_point;

// Weighted distance between two states, wrapping the heading of SE(2) clouds.
double state_distance(const hjt_controller* c, const double* a, const double* b) {
  const CloudView& v = c->cloud;
  double h[HJT_MAX_DIMS];  // weighted half differences: neither they nor their norm overflow
  for (std::uint32_t k = 0; k < v.h.state_dim; ++k) {
    double e = 0.5 * a[k] - 0.5 * b[k];
    if (v.h.flags == HJT_CLOUD_SE2 && static_cast<int>(k) == v.h.se2_axes[2])
      e = std::remainder(e, M_PI);
    h[k] = std::sqrt(c->options.ras_weights[k]) * e;
  }
  return 2.0 * scaled_norm(h, v.h.state_dim);
}

double substep_time(const hjt_controller* c) { return c->cloud.h.horizon / c->cloud.h.ras_steps; }

// min over constant controls b of the distance from `target` to w moved by b for k sub-steps.
double forward_miss(const hjt_controller* c, std::uint32_t cloud, const double* w, std::uint32_t k,
                    const double* target) {
  double miss = INFINITY;
  double moved[HJT_MAX_DIMS];
  const double* base = drifted(c, w, k * substep_time(c), moved);
  for (std::uint32_t b = 0; b < c->cloud.h.alphabet_size; ++b) {
    double z[HJT_MAX_DIMS];
    transform_point(c->cloud, base, c->cloud.path(cloud, b, k), z);
    const double d = state_distance(c, z, target);
    if (d < miss) miss = d;
  }
  return miss;
}

// The predicted miss of z* when alphabet control a is applied over sub-step i from `base` (the
// sensed state moved by the current's share), and the endpoint it reaches (into w).
double substep_miss(const hjt_controller* c, std::uint32_t cloud, const double* base,
                    std::uint32_t a, std::uint32_t remaining, const double* zstar, double* w) {
  const CloudView& v = c->cloud;
  const std::uint32_t K = v.h.alphabet_size;
  transform_point(v, base, v.path(cloud, a, 1), w);
  if (remaining == 0) return state_distance(c, w, zstar);
  // Distance from z* to the forward set of w over the remaining time: zero iff w lies in the
  // (cloud-approximated) backward attainable set of z*.
  double miss = forward_miss(c, cloud, w, remaining, zstar);
  // One switch after m sub-steps: b for m, then the best constant control for the rest (the
  // stored sub-step samples compose by the cloud's transform, exact for invariant models).
  for (std::uint32_t m = 1; c->options.ras_switches && m < remaining; ++m)
    for (std::uint32_t b = 0; b < K; ++b) {
      double y[HJT_MAX_DIMS], wm[HJT_MAX_DIMS];
      transform_point(v, drifted(c, w, m * substep_time(c), wm), v.path(cloud, b, m), y);
      const double d = forward_miss(c, cloud, y, remaining - m, zstar);
      if (d < miss) miss = d;
    }
  return miss;
}

// The plan's own alphabet control for sub-step i (of its segment), or K when the plan does not
// name a valid cloud point.
std::uint32_t planned_control(const CloudView& v, const hjt_asmpc_out* plan, std::uint32_t i) {
  if (plan->cloud >= v.h.cloud_count || plan->point >= v.h.point_count) return v.h.alphabet_size;
  const std::uint32_t seg = std::min<std::uint32_t>(
      v.h.segment_count - 1, static_cast<std::uint32_t>(
                                 (std::uint64_t{i - 1} * v.h.segment_count) / v.h.ras_steps));
  return v.sequence(plan->cloud)[std::uint64_t{plan->point} * v.h.segment_count + seg];
}

}  // namespace

extern "C" {

hjt_status hjt_rasmpc_substep(const hjt_controller* c, const hjt_asmpc_out* plan, uint32_t i,
                              const double* state, hjt_ras_out* out) {
  if (!c || !plan || !state || !out) return HJT_ERR_ARGUMENT;
  const CloudView& v = c->cloud;
  const std::uint32_t n = v.h.state_dim, nt = v.h.ras_steps, K = v.h.alphabet_size;
  if (nt == 0 || i < 1 || i > nt || !finite_state(state, n)) return HJT_ERR_ARGUMENT;
  const std::uint32_t cloud = hjtab::runtime::detail::pick_cloud(v, state);
  const std::uint32_t remaining = nt - i;  // sub-steps left after this one
  double best = INFINITY;
  std::uint32_t best_a = 0;
  double best_target[HJT_MAX_DIMS] = {0};
  double moved[HJT_MAX_DIMS];
  const double* base = drifted(c, state, substep_time(c), moved);  // the current's share
  for (std::uint32_t a = 0; a < K; ++a) {
    double w[HJT_MAX_DIMS];
    const double miss = substep_miss(c, cloud, base, a, remaining, plan->predicted, w);
    if (miss < best) {
      best = miss;
      best_a = a;
      std::memcpy(best_target, w, n * sizeof(double));
    }
  }
  // Dead band: a correction that buys less than the sensing noise's scale is noise-chasing.
  const std::uint32_t nominal = planned_control(v, plan, i);
  if (c->options.ras_dead_band > 0 && nominal < K && nominal != best_a) {
    double w[HJT_MAX_DIMS];
    const double miss = substep_miss(c, cloud, base, nominal, remaining, plan->predicted, w);
    if (miss <= best + c->options.ras_dead_band) {
      best = miss;
      best_a = nominal;
      std::memcpy(best_target, w, n * sizeof(double));
    }
  }
  std::memset(out, 0, sizeof *out);
  for (std::uint32_t m = 0; m < v.h.control_dim; ++m)
    out->control[m] = v.alphabet[std::uint64_t{best_a} * v.h.control_dim + m];
  out->alphabet_index = best_a;
  std::memcpy(out->target, best_target, n * sizeof(double));
  out->miss = best;
  return HJT_OK;
}

}  // extern "C"
