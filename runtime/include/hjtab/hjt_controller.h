/* hjtab attainable-set MPC (AS-MPC, RAS-MPC) over a .hjt table and its CLOUD section.
 * C99; all memory is taken at hjt_controller_create, the step functions never allocate. */
#ifndef HJTAB_HJT_CONTROLLER_H
#define HJTAB_HJT_CONTROLLER_H

#include <stddef.h>
#include <stdint.h>

#include "hjtab/hjt_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hjt_controller hjt_controller;

enum { HJT_INTERP_MULTILINEAR = 0, HJT_INTERP_SIMPLEX = 1 }; /* simplex: seed Proposition 3 */
enum { HJT_SITUATION_NEAREST = 0, HJT_SITUATION_INTERPOLATED = 1 };

typedef struct hjt_controller_options {
  uint32_t cloud;          /* which CLOUD section of the file (0 = the first) */
  uint32_t interpolation;  /* HJT_INTERP_* */
  uint32_t situation_mode; /* HJT_SITUATION_*, used by hjt_controller_set_params */
  uint32_t situation;      /* the situation used until hjt_controller_set_params is called */
  /* State index that feeds table axis k; table_axes_count = 0 means axis k <- state k. */
  uint32_t table_axes_count;
  uint32_t table_axes[HJT_MAX_DIMS];
  double value_weight;     /* J = cost_weight * running cost + value_weight * V + penalties */
  double cost_weight;
  uint32_t max_obstacles;  /* capacity reserved at create for hjt_controller_set_obstacles */
  double obstacle_weight;  /* penalty at the obstacle's boundary (distance 0) */
  double safety_distance;  /* d_s: the penalty is zero, its minimum, from d_s outward */
  /* RAS-MPC metric: weight of each state coordinate in re-steering distances (0 drops it). */
  double ras_weights[HJT_MAX_DIMS];
  /* RAS-MPC backward set of z*: 0 = constant controls over the remaining sub-steps (K^2 work per
   * sub-step); 1 = also piecewise-constant ones with one switch at a sub-step boundary
   * (K^2 (1 + K (N_T - i - 1)) transforms at sub-step i). */
  uint32_t ras_switches;
  /* TILED tables: decoded tiles the fast path's cache keeps (allocated at create). 0 = as many
   * as fill a quarter of the raw bytes of all situations (at most 512); never fewer than one
   * step needs. More keeps a region's tiles across revisits (a long mission in one area) at the
   * cost of memory. */
  uint32_t tile_cache_tiles;
  /* RAS-MPC dead band (weighted distance, >= 0; 0 = off): a sub-step keeps the plan's own
   * control unless another one is predicted to miss z* by more than this much less. Set it to
   * the sensing noise's scale (a few sigma of the weighted state noise) so the sub-steps correct
   * drifts and disturbances but do not steer at the noise. */
  double ras_dead_band;
} hjt_controller_options;

/* Defaults: first cloud, multilinear, nearest, situation 0, identity axes, weights 1, no
 * obstacles (capacity 16, weight 10, d_s = 0.5), RAS weights 1, no RAS dead band. */
void hjt_controller_default_options(hjt_controller_options* options);

/* Validates the cloud against the table and allocates everything the controller will ever use.
 * The table must outlive the controller. Returns NULL with *status set on error. */
hjt_controller* hjt_controller_create(const hjt_table* table, const hjt_controller_options* options,
                                      hjt_status* status);
void hjt_controller_destroy(hjt_controller* controller);

/* Picks the situation (or blend of situations) for sensed parameters (hjt_param_count values):
 * NEAREST takes the closest situation in parameter space; INTERPOLATED blends the
 * min(param_count + 1, situation_count) closest by inverse distance. A parameter outside the
 * swept range is clamped to it first (the edge situations, no extrapolation) and HJT_OUTSIDE
 * (a warning: the selection is made) says so. Not to be called while a
 * step on the same controller runs in another thread. */
hjt_status hjt_controller_set_params(hjt_controller* controller, const double* params);
hjt_status hjt_controller_set_situation(hjt_controller* controller, uint32_t situation);
/* A uniform world-frame drift (a current), state_dim rates, that every step adds to the states
 * it reaches: z* = transform(x, z) + drift * Delta, RAS samples + drift * k Delta / N_T. By
 * default the drift follows the situation blend (the cloud's per-situation drifts, written by
 * hjtab cloud from the table's own model); a measured or estimated current set here overrides
 * that until hjt_controller_set_drift(controller, NULL). The heading of SE(2) clouds and family
 * axes must not drift (HJT_ERR_ARGUMENT). hjt_controller_drift reads the drift in use. */
hjt_status hjt_controller_set_drift(hjt_controller* controller, const double* velocity);
hjt_status hjt_controller_drift(const hjt_controller* controller, double* velocity);


typedef struct hjt_obstacle {
  double x, y, radius;
} hjt_obstacle;
/* Replaces the obstacle list (count <= max_obstacles, else HJT_ERR_ARGUMENT). Same threading rule. */
hjt_status hjt_controller_set_obstacles(hjt_controller* controller, const hjt_obstacle* obstacles,
                                        uint32_t count);

/* The penalty added to J at distance d from an obstacle's boundary (d < 0 inside). */
double hjt_obstacle_penalty(double weight, double safety_distance, double d);

typedef struct hjt_asmpc_out {
  double control[HJT_CLOUD_MAX_CONTROLS]; /* to apply now (the first segment's control) */
  double controls[HJT_CLOUD_MAX_SEGMENTS * HJT_CLOUD_MAX_CONTROLS]; /* every segment */
  uint32_t control_dim, segment_count;
  double predicted[HJT_MAX_DIMS]; /* z*: the chosen point, at t + horizon */
  double value;                   /* J at z*: running cost + V + penalties (weighted) */
  double running_cost, table_value, penalty;
  uint32_t point;                 /* index of z* in the cloud */
  uint32_t cloud;                 /* family member used */
  double start[HJT_MAX_DIMS];     /* the state the step started from (for RAS-MPC) */
  hjt_status status;              /* HJT_OUTSIDE when z* lies outside the table's box */
} hjt_asmpc_out;

/* One AS-MPC step: transform the cloud to `state` (hjt_cloud state_dim entries), evaluate
 * running cost + V + penalties at every point, take the argmin (ties: lowest index). Work is
 * a fixed function of the cloud size; it reads the controller only, so concurrent steps on one
 * controller are safe. Returns HJT_OK, HJT_OUTSIDE (z* outside the grid) or an error. */
hjt_status hjt_asmpc_step(const hjt_controller* controller, const double* state, hjt_asmpc_out* out);

/* A current estimate from the observed drift: `plan` is the last step's output (z* predicted with
 * the drift in use), `measured` the state observed one horizon later. Writes
 * drift + gain * (measured - z*) / Delta to `estimate` (state_dim values; zero on the heading and
 * family axes), a first-order filter with gain in (0, 1]; pass it to hjt_controller_set_drift.
 * Measured states lag or noise pass into the estimate scaled by gain / Delta. */
hjt_status hjt_controller_estimate_drift(const hjt_controller* controller, const hjt_asmpc_out* plan,
                                         const double* measured, double gain, double* estimate);

typedef struct hjt_ras_out {
  double control[HJT_CLOUD_MAX_CONTROLS]; /* to apply over [t + (i-1) D/N_T, t + i D/N_T] */
  uint32_t alphabet_index;
  double target[HJT_MAX_DIMS]; /* z*_i: predicted state at the end of the sub-step */
  double miss;                 /* weighted distance by which z* is predicted to be missed */
} hjt_ras_out;

/* RAS-MPC sub-step i (1..ras_steps) of the plan made by hjt_asmpc_step: from the sensed `state`,
 * picks the alphabet control whose sub-step endpoint z_i lies closest to the backward attainable
 * set of z* (the distance from z* to the forward set of z_i over the remaining time, under
 * constant controls or, with options.ras_switches = 1, also controls switching once at a
 * sub-step boundary); at i = ras_steps it is the endpoint closest to z*. With
 * options.ras_dead_band > 0 the plan's own control for sub-step i (its segment's) is kept unless
 * the best one misses z* by more than the band less. Work: alphabet_size^2 per call (times
 * 1 + alphabet_size (ras_steps - i - 1) with one switch). */
hjt_status hjt_rasmpc_substep(const hjt_controller* controller, const hjt_asmpc_out* plan,
                              uint32_t i, const double* state, hjt_ras_out* out);

/* Shape of the controller's cloud. */
typedef struct hjt_cloud_info {
  uint32_t state_dim, control_dim, point_count, segment_count, alphabet_size, ras_steps;
  uint32_t family_dim, cloud_count, flags;
  double horizon;
} hjt_cloud_info;
hjt_status hjt_controller_cloud(const hjt_controller* controller, hjt_cloud_info* info);

/* The cloud transformed to `state` (hjt_cloud state_dim entries): the attainable set the step
 * scores, point_count rows of state_dim values into `out` (capacity >= point_count x state_dim). */
hjt_status hjt_controller_attainable(const hjt_controller* controller, const double* state, double* out,
                                     uint64_t capacity);

/* The value the controller uses at a state (situation blend, interpolation option, penalties not
 * included); same outside policy as hjt_value. */
hjt_status hjt_controller_value(const hjt_controller* controller, const double* state, double* value);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* HJTAB_HJT_CONTROLLER_H */
