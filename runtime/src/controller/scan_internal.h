// Pieces shared by the AS-MPC step (controller_step.cpp), RAS-MPC (ras.cpp) and the fast 3-D scan:
// the cloud-to-state transform as affine forms, obstacle penalties, the argmin record.
#pragma once
#include <cmath>
#include <cstdint>

#include "controller/cloud_internal.h"

namespace hjtab::runtime::detail {

// z_j = a + b e1[j] + c e2[j]: one coordinate of a transformed cloud point.
struct Form {
  double a, b, c;
  const double* e1;
  const double* e2;
};

struct Frame {
  Form table[HJT_MAX_DIMS];
  Form ox, oy;  // the planar position, for obstacle penalties
  bool planar;
};

struct Best {
  double value = INFINITY;
  std::uint32_t index = 0;
  double table_value = 0.0;  // V at the chosen point (set by the fast path)
  bool outside = false;      // the chosen point lies outside the grid (set by the fast path)
};

inline int pose_axis(const CloudView& v, int which) {
  return v.h.flags == HJT_CLOUD_SE2 ? v.h.se2_axes[which]
                                    : (static_cast<int>(v.h.state_dim) > which ? which : -1);
}

// The affine form of state coordinate k of the cloud transformed to `state`.
inline Form coordinate_form(const CloudView& v, std::uint32_t cloud, const double* state,
                            std::uint32_t k, double cs, double sn) {
  const double* e = v.endpoints(cloud, k);
  if (v.h.flags == HJT_CLOUD_TRANSLATE) return {state[k], 1.0, 0.0, e, e};
  const auto& ax = v.h.se2_axes;
  const double* ex = v.endpoints(cloud, ax[0]);
  const double* ey = v.endpoints(cloud, ax[1]);
  if (static_cast<int>(k) == ax[0]) return {state[ax[0]], cs, -sn, ex, ey};
  if (static_cast<int>(k) == ax[1]) return {state[ax[1]], sn, cs, ex, ey};
  if (static_cast<int>(k) == ax[2]) return {state[ax[2]], 1.0, 0.0, e, e};
  return {0.0, 1.0, 0.0, e, e};  // body-frame coordinates (u, v, r) are stored absolute
}

// Same transform applied to one stored state p (cloud frame) -> out (world frame).
inline void transform_point(const CloudView& v, const double* state, const double* p, double* out) {
  const std::uint32_t n = v.h.state_dim;
  if (v.h.flags == HJT_CLOUD_TRANSLATE) {
    for (std::uint32_t k = 0; k < n; ++k) out[k] = state[k] + p[k];
    return;
  }
  const auto& ax = v.h.se2_axes;
  const double cs = std::cos(state[ax[2]]), sn = std::sin(state[ax[2]]);
  for (std::uint32_t k = 0; k < n; ++k) out[k] = p[k];
  out[ax[0]] = state[ax[0]] + cs * p[ax[0]] - sn * p[ax[1]];
  out[ax[1]] = state[ax[1]] + sn * p[ax[0]] + cs * p[ax[1]];
  out[ax[2]] = state[ax[2]] + p[ax[2]];
}

// `state` carried by the controller's uniform drift for time t (a current moves the whole
// attainable set); `state` itself when there is no drift.
inline const double* drifted(const hjt_controller* c, const double* state, double t, double* out) {
  if (!c->drifting) return state;
  for (std::uint32_t k = 0; k < c->cloud.h.state_dim; ++k) out[k] = state[k] + c->drift[k] * t;
  return out;
}

inline bool finite_state(const double* x, std::uint32_t n) {
  for (std::uint32_t k = 0; k < n; ++k)
    if (!std::isfinite(x[k])) return false;
  return true;
}

inline double penalties(const hjt_controller* c, double px, double py) {
  double p = 0.0;
  for (std::uint32_t i = 0; i < c->obstacle_count; ++i) {
    const hjt_obstacle& o = c->obstacles[i];
    // Surely beyond radius + d_s (a margin over hypot's rounding): P is exactly 0, no hypot.
    const double dx = px - o.x, dy = py - o.y, reach = o.radius + c->options.safety_distance;
    if (dx * dx + dy * dy > reach * reach * (1.0 + 1e-12)) continue;
    const double d = std::hypot(dx, dy) - o.radius;
    p += hjt_obstacle_penalty(c->options.obstacle_weight, c->options.safety_distance, d);
  }
  return p;
}

// Fast path for 3-D multilinear tables (scan3.cpp): per-cloud bounds and patch buffers made at
// create; fast3_create returns HJT_OK also when the fast path does not apply (it stays off).
hjt_status fast3_create(hjt_controller* c);
void fast3_destroy(hjt_controller* c);
// Scores every point of `cloud` for frame f and takes the argmin (lowest index on ties); when
// `scores` is non-null it also stores each point's score. Returns the path taken, kFastNone when
// the fast path does not apply to this step (nothing written; the caller uses the general scan).
enum FastPath { kFastNone = 0, kFastDirect = 1, kFastPatch = 2 };
int fast3_scan(const hjt_controller* c, std::uint32_t cloud, const Frame& f, Best& best,
               double* scores);
// Whether the controller's clouds have heading groups (the AVX-512F kernel scans by group).
bool fast3_grouped(const hjt_controller* c);
// The fast path's per-point scores at `state` (tests compare them with a reference evaluation).
int asmpc_fast_scores(const hjt_controller* c, const double* state, double* scores);

}  // namespace hjtab::runtime::detail
