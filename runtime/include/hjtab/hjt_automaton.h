/* The obstacle-avoidance mode automaton of the seed's section V (Figs. 2-4) for the onboard
 * runtime: range-finder hits -> obstacle circles -> penalties in the controller, every transition
 * logged. */
#ifndef HJTAB_HJT_AUTOMATON_H
#define HJTAB_HJT_AUTOMATON_H

#include <stdint.h>

#include "hjtab/hjt_controller.h"
#include "hjtab/hjt_geometry.h"
#include "hjtab/hjtab.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hjt_mode {
  HJT_MODE_TRACKING = 0,        /* no obstacle near: follow the mission's value function */
  HJT_MODE_DETECTED = 1,        /* a hit that no known obstacle explains */
  HJT_MODE_CHARACTERISING = 2,  /* sweeping -delta_max..+delta_max to bound the obstacle */
  HJT_MODE_AVOIDING = 3,        /* its circle is penalised in the controller */
  HJT_MODE_SECOND_DETECTED = 4, /* a new obstacle while circumventing another */
  HJT_MODE_CHARACTERISING_SECOND = 5,
  HJT_MODE_DECIDING = 6,     /* safe-passage test between the closest and the new obstacle */
  HJT_MODE_PASSING = 7,      /* passage safe: both penalised, the path may go between */
  HJT_MODE_GOING_AROUND = 8, /* passage unsafe: the gap is closed by a bridging circle */
  HJT_MODE_COUNT = 9
} hjt_mode;

typedef enum hjt_cause {
  HJT_CAUSE_NEW_OBSTACLE = 0, /* a hit farther than association_gap from every known circle */
  HJT_CAUSE_SWEEP_STARTED = 1,
  HJT_CAUSE_SWEEP_DONE = 2, /* the beam reached both -delta_max and +delta_max */
  HJT_CAUSE_PASSAGE_SAFE = 3,
  HJT_CAUSE_PASSAGE_UNSAFE = 4,
  HJT_CAUSE_NOT_BETWEEN = 5, /* the way to the goal does not cross the segment C1C2 */
  HJT_CAUSE_CLEAR = 6,       /* every penalised obstacle is behind or far */
  HJT_CAUSE_COUNT = 7
} hjt_cause;

typedef struct hjt_automaton_options {
  double delta_max;        /* beam limit either side of the heading [rad] */
  double safety_distance;  /* d_s of the safe-passage test */
  double association_gap;  /* a hit this close to an obstacle's circle belongs to it [m] */
  double clear_distance;   /* obstacles farther than this from the vehicle no longer matter [m] */
  uint32_t min_points;     /* hits needed, besides a full sweep, to close a characterisation */
  uint32_t max_obstacles;  /* capacity, reserved at create */
  uint32_t max_points;     /* hits kept per obstacle (later ones are dropped) */
  uint32_t event_capacity; /* ring buffer; when full the oldest event is overwritten */
} hjt_automaton_options;

/* delta_max 60 deg, d_s 0.3, gap 0.4, clear 3, min_points 3, 16 obstacles, 256 points, 64 events.
 */
void hjt_automaton_default_options(hjt_automaton_options* options);

typedef struct hjt_automaton hjt_automaton;

/* Allocates everything; later calls never allocate. `controller` (may be NULL) receives the
 * penalised circles through hjt_controller_set_obstacles; its max_obstacles must be at least
 * 2 * max_obstacles (bridging circles included). */
hjt_automaton* hjt_automaton_create(const hjt_automaton_options* options,
                                    hjt_controller* controller, hjt_status* status);
void hjt_automaton_destroy(hjt_automaton* automaton);

/* The point the vehicle is heading for (P_L of the passage test). */
hjt_status hjt_automaton_set_goal(hjt_automaton* automaton, const double goal[2]);

/* Controller frame: penalties are passed as circles minus `origin` (for tables relative to a
 * moving reference). Pushes the current penalties again. */
hjt_status hjt_automaton_set_origin(hjt_automaton* automaton, const double origin[2]);

/* One range-finder sample at `time` from `pose` (x, y, psi): beam at `angle` from the heading,
 * `range` [m] to the hit when `hit` is nonzero. Drives every transition. */
hjt_status hjt_automaton_measure(hjt_automaton* automaton, double time, const double pose[3],
                                 double angle, double range, int hit);

typedef struct hjt_event {
  double time;
  uint32_t from, to, cause; /* hjt_mode, hjt_mode, hjt_cause */
  int32_t obstacle, other;  /* obstacle indices involved (-1 when none) */
  double margin, gap;       /* passage test numbers (DECIDING transitions only, else 0) */
} hjt_event;

/* Pops the oldest undelivered event: returns 1 and fills *event, or 0 when none. */
int hjt_automaton_poll(hjt_automaton* automaton, hjt_event* event);
uint64_t hjt_automaton_dropped_events(const hjt_automaton* automaton);

uint32_t hjt_automaton_mode(const hjt_automaton* automaton);
/* Obstacles known so far (characterised or being characterised), circles in world frame.
 * Returns the count; writes min(count, capacity). `penalised` (may be NULL) gets 0/1 each. */
uint32_t hjt_automaton_obstacles(const hjt_automaton* automaton, hjt_circle* circles,
                                 int* penalised, uint32_t capacity);
/* The circles currently sent to the controller (world frame, bridges included). */
uint32_t hjt_automaton_penalties(const hjt_automaton* automaton, hjt_circle* circles,
                                 uint32_t capacity);

/* Where to head now instead of the goal, so a vehicle on a value function that does not know
 * the obstacles leaves the penalties' local minima: in passing, the middle of the safe gap while
 * it lies ahead; else (in any mode), when a penalised circle (or an unsafe pair, as one enclosing
 * circle) lies in the corridor of half-width `clearance` to the goal, the point beside it at radius
 * + clearance on the side away from its centre. Returns 1 and writes `out`, or 0 (head for the
 * goal). */
int hjt_automaton_waypoint(const hjt_automaton* automaton, const double pose[3], double clearance,
                           double out[2]);

const char* hjt_mode_name(uint32_t mode);
const char* hjt_cause_name(uint32_t cause);

#ifdef __cplusplus
}
#endif

#endif /* HJTAB_HJT_AUTOMATON_H */
