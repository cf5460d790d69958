// The obstacle-avoidance automaton: hit association, characterising sweeps, passage decisions,
// penalties pushed to the controller, and the event ring buffer. One malloc'd block, at create.
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hjtab/hjt_automaton.h"

namespace {

struct Obstacle {
  hjt_circle circle;
  uint32_t count;  // hits stored
  int penalised;
  double* xy;  // max_points * 2
};

}  // namespace

struct hjt_automaton {
  hjt_automaton_options o;
  hjt_controller* controller;
  uint32_t mode;
  Obstacle* obstacles;
  uint32_t obstacle_count;
  int32_t current;  // obstacle being characterised (-1 none)
  int32_t closest;  // the one being circumvented when the second was detected
  int seen_low, seen_high;
  double goal[2], origin[2];
  int has_goal;
  double* workspace;  // 2 * max_points, Welzl reorders its input
  hjt_event* events;
  uint32_t event_head, event_count;
  uint64_t dropped;
  // Bridging circles closing unsafe passages: pairs of obstacle indices.
  int32_t* bridges;
  uint32_t bridge_count;
  int32_t pass1, pass2;  // the safe passage being taken (-1 none)
  hjt_obstacle* pushed;  // buffer handed to the controller
};

namespace {

void emit(hjt_automaton* a, double t, uint32_t to, uint32_t cause, int32_t ob, int32_t other,
          double margin = 0, double gap = 0) {
  hjt_event e{t, a->mode, to, cause, ob, other, margin, gap};
  const uint32_t cap = a->o.event_capacity;
  if (a->event_count == cap) {  // overwrite the oldest
    a->event_head = (a->event_head + 1) % cap;
    --a->event_count;
    ++a->dropped;
  }
  a->events[(a->event_head + a->event_count) % cap] = e;
  ++a->event_count;
  a->mode = to;
}

void refit(hjt_automaton* a, Obstacle& ob) {
  memcpy(a->workspace, ob.xy, sizeof(double) * 2 * ob.count);
  hjt_enclosing_circle(a->workspace, ob.count, &ob.circle);
}

void bridge_circle(const hjt_automaton* a, int32_t i, int32_t j, hjt_circle* out) {
  const hjt_circle& c1 = a->obstacles[i].circle;
  const hjt_circle& c2 = a->obstacles[j].circle;
  const double dx = c2.x - c1.x, dy = c2.y - c1.y, d = hypot(dx, dy);
  const double ux = d > 0 ? dx / d : 1, uy = d > 0 ? dy / d : 0;
  // From the facing boundary points: touches both circles, so the penalties leave no way through.
  const double p1x = c1.x + c1.r * ux, p1y = c1.y + c1.r * uy;
  const double p2x = c2.x - c2.r * ux, p2y = c2.y - c2.r * uy;
  out->x = 0.5 * (p1x + p2x);
  out->y = 0.5 * (p1y + p2y);
  out->r = fmax(0.5 * hypot(p2x - p1x, p2y - p1y), 0.0);
}

uint32_t penalty_circles(const hjt_automaton* a, hjt_circle* out, uint32_t cap) {
  uint32_t n = 0;
  for (uint32_t i = 0; i < a->obstacle_count; ++i)
    if (a->obstacles[i].penalised) {
      if (n < cap) out[n] = a->obstacles[i].circle;
      ++n;
    }
  for (uint32_t b = 0; b < a->bridge_count; ++b) {
    if (n < cap) bridge_circle(a, a->bridges[2 * b], a->bridges[2 * b + 1], &out[n]);
    ++n;
  }
  return n;
}

void push(hjt_automaton* a) {
  if (!a->controller) return;
  const uint32_t cap = 2 * a->o.max_obstacles;
  uint32_t n = 0;
  // Reuse the pushed buffer as circles first, then shift into the controller's frame.
  hjt_circle c;
  for (uint32_t i = 0; i < a->obstacle_count && n < cap; ++i)
    if (a->obstacles[i].penalised) {
      c = a->obstacles[i].circle;
      a->pushed[n++] = {c.x - a->origin[0], c.y - a->origin[1], c.r};
    }
  for (uint32_t b = 0; b < a->bridge_count && n < cap; ++b) {
    bridge_circle(a, a->bridges[2 * b], a->bridges[2 * b + 1], &c);
    a->pushed[n++] = {c.x - a->origin[0], c.y - a->origin[1], c.r};
  }
  hjt_controller_set_obstacles(a->controller, a->pushed, n);
}

double boundary_distance(const hjt_circle& c, double x, double y) {
  return hypot(x - c.x, y - c.y) - c.r;
}

// Index of the known obstacle a hit belongs to, or -1.
int32_t associate(const hjt_automaton* a, double x, double y) {
  int32_t best = -1;
  double best_d = a->o.association_gap;
  for (uint32_t i = 0; i < a->obstacle_count; ++i) {
    const double d = boundary_distance(a->obstacles[i].circle, x, y);
    if (d <= best_d) best = static_cast<int32_t>(i), best_d = d;
  }
  return best;
}

void add_point(hjt_automaton* a, int32_t k, double x, double y) {
  Obstacle& ob = a->obstacles[k];
  if (ob.count >= a->o.max_points) return;
  ob.xy[2 * ob.count] = x;
  ob.xy[2 * ob.count + 1] = y;
  ++ob.count;
  refit(a, ob);
}

int32_t new_obstacle(hjt_automaton* a, double x, double y) {
  if (a->obstacle_count >= a->o.max_obstacles) return -1;
  Obstacle& ob = a->obstacles[a->obstacle_count];
  ob.count = 0;
  ob.penalised = 0;
  add_point(a, static_cast<int32_t>(a->obstacle_count), x, y);
  return static_cast<int32_t>(a->obstacle_count++);
}

// The penalised obstacle nearest to the vehicle other than `except`.
int32_t nearest_penalised(const hjt_automaton* a, const double* pose, int32_t except) {
  int32_t best = -1;
  double best_d = INFINITY;
  for (uint32_t i = 0; i < a->obstacle_count; ++i) {
    if (static_cast<int32_t>(i) == except || !a->obstacles[i].penalised) continue;
    const double d = boundary_distance(a->obstacles[i].circle, pose[0], pose[1]);
    if (d < best_d) best = static_cast<int32_t>(i), best_d = d;
  }
  return best;
}

// Every penalised obstacle lies behind the vehicle (seen from the goal direction) or far away.
bool all_clear(const hjt_automaton* a, const double* pose) {
  double gx = cos(pose[2]), gy = sin(pose[2]);
  if (a->has_goal) {
    gx = a->goal[0] - pose[0], gy = a->goal[1] - pose[1];
    const double n = hypot(gx, gy);
    if (n > 0) gx /= n, gy /= n;
  }
  for (uint32_t i = 0; i < a->obstacle_count; ++i) {
    const Obstacle& ob = a->obstacles[i];
    if (!ob.penalised) continue;
    const double dx = ob.circle.x - pose[0], dy = ob.circle.y - pose[1];
    const bool far = hypot(dx, dy) - ob.circle.r > a->o.clear_distance;
    const bool behind = dx * gx + dy * gy < 0;
    if (!far && !behind) return false;
  }
  return true;
}

// The partner of the newly characterised circle c2: of the penalised obstacles, the one nearest to
// c2 whose passage with it the way to the goal crosses. Chosen now, not at detection: while passing
// between two circles, the one nearest the vehicle may be the one just passed, not c2's neighbour.
int32_t passage_partner(const hjt_automaton* a, int32_t c2, const double* pose, const double* pl) {
  const hjt_circle& n = a->obstacles[c2].circle;
  int32_t best = -1;
  double best_d = INFINITY;
  for (uint32_t i = 0; i < a->obstacle_count; ++i) {
    if (static_cast<int32_t>(i) == c2 || !a->obstacles[i].penalised) continue;
    hjt_passage p;
    if (hjt_safe_passage(&a->obstacles[i].circle, &n, pose, pl, a->o.safety_distance, &p) !=
            HJT_OK ||
        !p.crosses)
      continue;
    const double d = boundary_distance(a->obstacles[i].circle, n.x, n.y) - n.r;
    if (d < best_d) best = static_cast<int32_t>(i), best_d = d;
  }
  return best;
}

void decide(hjt_automaton* a, double t, const double* pose) {
  const int32_t c2 = a->current;
  Obstacle& o2 = a->obstacles[c2];
  a->current = -1;
  const double pl[2] = {a->has_goal ? a->goal[0] : pose[0] + cos(pose[2]),
                        a->has_goal ? a->goal[1] : pose[1] + sin(pose[2])};
  const int32_t partner = passage_partner(a, c2, pose, pl);
  const int32_t c1 = partner >= 0 ? partner : a->closest;
  o2.penalised = 1;
  if (c1 < 0) {  // the obstacle being avoided is gone (cleared meanwhile): a plain avoidance
    emit(a, t, HJT_MODE_AVOIDING, HJT_CAUSE_NOT_BETWEEN, c2, -1);
    push(a);
    return;
  }
  hjt_passage p;
  hjt_safe_passage(&a->obstacles[c1].circle, &o2.circle, pose, pl, a->o.safety_distance, &p);
  if (!p.crosses) {
    emit(a, t, HJT_MODE_AVOIDING, HJT_CAUSE_NOT_BETWEEN, c1, c2, p.margin, p.gap);
  } else if (p.safe) {
    a->pass1 = c1, a->pass2 = c2;
    emit(a, t, HJT_MODE_PASSING, HJT_CAUSE_PASSAGE_SAFE, c1, c2, p.margin, p.gap);
  } else {
    if (a->bridge_count < a->o.max_obstacles) {
      a->bridges[2 * a->bridge_count] = c1;
      a->bridges[2 * a->bridge_count + 1] = c2;
      ++a->bridge_count;
    }
    emit(a, t, HJT_MODE_GOING_AROUND, HJT_CAUSE_PASSAGE_UNSAFE, c1, c2, p.margin, p.gap);
  }
  push(a);
}

bool sweep_done(const hjt_automaton* a) {
  return a->seen_low && a->seen_high && a->obstacles[a->current].count >= a->o.min_points;
}

void track_sweep(hjt_automaton* a, double angle) {
  const double tol = 1e-3 + 0.02 * a->o.delta_max;
  if (angle <= -a->o.delta_max + tol) a->seen_low = 1;
  if (angle >= a->o.delta_max - tol) a->seen_high = 1;
}

}  // namespace

extern "C" {

void hjt_automaton_default_options(hjt_automaton_options* o) {
  if (!o) return;
  o->delta_max = M_PI / 3;
  o->safety_distance = 0.3;
  o->association_gap = 0.4;
  o->clear_distance = 3.0;
  o->min_points = 3;
  o->max_obstacles = 16;
  o->max_points = 256;
  o->event_capacity = 64;
}

hjt_automaton* hjt_automaton_create(const hjt_automaton_options* options,
                                    hjt_controller* controller, hjt_status* status) {
  hjt_automaton_options o;
  hjt_automaton_default_options(&o);
  if (options) o = *options;
  hjt_status dummy;
  if (!status) status = &dummy;
  if (!(o.delta_max > 0) || !(o.safety_distance >= 0) || !(o.association_gap > 0) ||
      !(o.clear_distance > 0) || o.max_obstacles == 0 || o.max_points == 0 ||
      o.event_capacity == 0 || o.max_obstacles > (1u << 16) || o.max_points > (1u << 20)) {
    *status = HJT_ERR_ARGUMENT;
    return nullptr;
  }
  const size_t no = o.max_obstacles, np = o.max_points;
  const size_t bytes = sizeof(hjt_automaton) + no * sizeof(Obstacle) +
                       no * np * 2 * sizeof(double) + np * 2 * sizeof(double) +
                       o.event_capacity * sizeof(hjt_event) + no * 2 * sizeof(int32_t) +
                       2 * no * sizeof(hjt_obstacle) + 64;
  unsigned char* block = static_cast<unsigned char*>(calloc(1, bytes));
  if (!block) {
    *status = HJT_ERR_NO_MEMORY;
    return nullptr;
  }
  hjt_automaton* a = reinterpret_cast<hjt_automaton*>(block);
  size_t off = sizeof(hjt_automaton);
  auto take = [&](size_t n) {
    off = (off + 7) & ~static_cast<size_t>(7);
    void* p = block + off;
    off += n;
    return p;
  };
  a->o = o;
  a->controller = controller;
  a->obstacles = static_cast<Obstacle*>(take(no * sizeof(Obstacle)));
  double* pts = static_cast<double*>(take(no * np * 2 * sizeof(double)));
  for (size_t i = 0; i < no; ++i) a->obstacles[i].xy = pts + i * np * 2;
  a->workspace = static_cast<double*>(take(np * 2 * sizeof(double)));
  a->events = static_cast<hjt_event*>(take(o.event_capacity * sizeof(hjt_event)));
  a->bridges = static_cast<int32_t*>(take(no * 2 * sizeof(int32_t)));
  a->pushed = static_cast<hjt_obstacle*>(take(2 * no * sizeof(hjt_obstacle)));
  a->mode = HJT_MODE_TRACKING;
  a->current = a->closest = -1;
  a->pass1 = a->pass2 = -1;
  *status = HJT_OK;
  return a;
}

void hjt_automaton_destroy(hjt_automaton* a) { free(a); }

hjt_status hjt_automaton_set_goal(hjt_automaton* a, const double goal[2]) {
  if (!a || !goal || !isfinite(goal[0]) || !isfinite(goal[1])) return HJT_ERR_ARGUMENT;
  a->goal[0] = goal[0];
  a->goal[1] = goal[1];
  a->has_goal = 1;
  return HJT_OK;
}

hjt_status hjt_automaton_set_origin(hjt_automaton* a, const double origin[2]) {
  if (!a || !origin || !isfinite(origin[0]) || !isfinite(origin[1])) return HJT_ERR_ARGUMENT;
  a->origin[0] = origin[0];
  a->origin[1] = origin[1];
  push(a);
  return HJT_OK;
}

hjt_status hjt_automaton_measure(hjt_automaton* a, double t, const double pose[3], double angle,
                                 double range, int hit) {
  if (!a || !pose || !isfinite(pose[0]) || !isfinite(pose[1]) || !isfinite(pose[2]) ||
      !isfinite(angle) || (hit && !(range >= 0 && isfinite(range))))
    return HJT_ERR_ARGUMENT;
  const uint32_t before_mode = a->mode;
  if (a->mode == HJT_MODE_DETECTED) {
    emit(a, t, HJT_MODE_CHARACTERISING, HJT_CAUSE_SWEEP_STARTED, a->current, -1);
  } else if (a->mode == HJT_MODE_SECOND_DETECTED) {
    emit(a, t, HJT_MODE_CHARACTERISING_SECOND, HJT_CAUSE_SWEEP_STARTED, a->current, a->closest);
  } else if (a->mode == HJT_MODE_DECIDING) {
    decide(a, t, pose);
  }
  if (a->current >= 0) track_sweep(a, angle);
  bool refined = false;
  if (hit) {
    const double hx = pose[0] + range * cos(pose[2] + angle);
    const double hy = pose[1] + range * sin(pose[2] + angle);
    const int32_t k = associate(a, hx, hy);
    if (k >= 0) {
      add_point(a, k, hx, hy);
      refined = a->obstacles[k].penalised != 0;
    } else if (a->mode == HJT_MODE_TRACKING || a->mode == HJT_MODE_AVOIDING ||
               a->mode == HJT_MODE_PASSING || a->mode == HJT_MODE_GOING_AROUND) {
      // While a characterisation runs, other new obstacles wait for a later sweep.
      const int32_t n = new_obstacle(a, hx, hy);
      if (n >= 0) {
        a->current = n;
        a->seen_low = a->seen_high = 0;
        if (a->mode == HJT_MODE_TRACKING) {
          a->closest = -1;
          emit(a, t, HJT_MODE_DETECTED, HJT_CAUSE_NEW_OBSTACLE, n, -1);
        } else {
          a->closest = nearest_penalised(a, pose, n);
          emit(a, t, HJT_MODE_SECOND_DETECTED, HJT_CAUSE_NEW_OBSTACLE, n, a->closest);
        }
      }
    }
  }
  if (a->mode == HJT_MODE_CHARACTERISING && sweep_done(a)) {
    a->obstacles[a->current].penalised = 1;
    emit(a, t, HJT_MODE_AVOIDING, HJT_CAUSE_SWEEP_DONE, a->current, -1);
    a->current = -1;
    push(a);
  } else if (a->mode == HJT_MODE_CHARACTERISING_SECOND && sweep_done(a)) {
    // The second circle is not penalised yet: the current value function is kept while deciding.
    emit(a, t, HJT_MODE_DECIDING, HJT_CAUSE_SWEEP_DONE, a->current, a->closest);
  } else if ((a->mode == HJT_MODE_AVOIDING || a->mode == HJT_MODE_PASSING ||
              a->mode == HJT_MODE_GOING_AROUND) &&
             a->mode == before_mode && all_clear(a, pose)) {
    emit(a, t, HJT_MODE_TRACKING, HJT_CAUSE_CLEAR, -1, -1);
  }
  if (refined) push(a);
  return HJT_OK;
}

int hjt_automaton_poll(hjt_automaton* a, hjt_event* e) {
  if (!a || !e || a->event_count == 0) return 0;
  *e = a->events[a->event_head];
  a->event_head = (a->event_head + 1) % a->o.event_capacity;
  --a->event_count;
  return 1;
}

uint64_t hjt_automaton_dropped_events(const hjt_automaton* a) { return a ? a->dropped : 0; }

uint32_t hjt_automaton_mode(const hjt_automaton* a) {
  return a ? a->mode : static_cast<uint32_t>(HJT_MODE_TRACKING);
}

uint32_t hjt_automaton_obstacles(const hjt_automaton* a, hjt_circle* circles, int* penalised,
                                 uint32_t capacity) {
  if (!a) return 0;
  for (uint32_t i = 0; i < a->obstacle_count && i < capacity; ++i) {
    if (circles) circles[i] = a->obstacles[i].circle;
    if (penalised) penalised[i] = a->obstacles[i].penalised;
  }
  return a->obstacle_count;
}

uint32_t hjt_automaton_penalties(const hjt_automaton* a, hjt_circle* circles, uint32_t capacity) {
  return a ? penalty_circles(a, circles, circles ? capacity : 0) : 0;
}

int hjt_automaton_waypoint(const hjt_automaton* a, const double pose[3], double clearance,
                           double out[2]) {
  if (!a || !pose || !out || !a->has_goal) return 0;  // no penalised circle: no detour below
  const double px = pose[0], py = pose[1];
  double gx = a->goal[0] - px, gy = a->goal[1] - py;
  const double len = hypot(gx, gy);
  if (!(len > 1e-9)) return 0;
  gx /= len, gy /= len;
  if (a->mode == HJT_MODE_PASSING && a->pass1 >= 0) {
    const hjt_circle c1 = a->obstacles[a->pass1].circle, c2 = a->obstacles[a->pass2].circle;
    const double dx = c2.x - c1.x, dy = c2.y - c1.y, d = hypot(dx, dy);
    if (d > 0) {
      const double ux = dx / d, uy = dy / d;
      const double m1 = c1.r + 0.5 * (d - c1.r - c2.r);  // the gap's middle, from C1
      const double wx = c1.x + m1 * ux, wy = c1.y + m1 * uy;
      if ((wx - px) * gx + (wy - py) * gy > 0.5 * clearance) {  // until it is nearly through
        out[0] = wx, out[1] = wy;
        return 1;
      }
    }
  }
  // The nearest circle ahead that blocks the corridor; an unsafe pair counts as one circle.
  double best_t = INFINITY;
  hjt_circle block{0, 0, 0};
  auto consider = [&](const hjt_circle& c) {
    const double t = (c.x - px) * gx + (c.y - py) * gy;
    const double lateral = fabs((c.x - px) * gy - (c.y - py) * gx);
    if (t > 0 && t < len && lateral < c.r + clearance && t < best_t) best_t = t, block = c;
  };
  for (uint32_t i = 0; i < a->obstacle_count; ++i) {
    bool bridged = false;  // a member of an unsafe pair counts only through the pair's circle
    for (uint32_t b = 0; b < a->bridge_count; ++b)
      bridged = bridged || a->bridges[2 * b] == static_cast<int32_t>(i) ||
                a->bridges[2 * b + 1] == static_cast<int32_t>(i);
    if (a->obstacles[i].penalised && !bridged) consider(a->obstacles[i].circle);
  }
  for (uint32_t b = 0; b < a->bridge_count; ++b) {
    const hjt_circle c1 = a->obstacles[a->bridges[2 * b]].circle;
    const hjt_circle c2 = a->obstacles[a->bridges[2 * b + 1]].circle;
    const double dx = c2.x - c1.x, dy = c2.y - c1.y, d = hypot(dx, dy);
    hjt_circle u = c1.r >= c2.r ? c1 : c2;
    if (d + fmin(c1.r, c2.r) > u.r && d > 0) {  // the circle enclosing both
      const double r = 0.5 * (d + c1.r + c2.r);
      const double k = (r - c1.r) / d;
      u = {c1.x + k * dx, c1.y + k * dy, r};
    }
    consider(u);
  }
  if (!isfinite(best_t)) return 0;
  // Leave the centre on the other side: left normal (-gy, gx) when the centre is to the right.
  const double side = (block.x - px) * gy - (block.y - py) * gx > 0 ? 1.0 : -1.0;
  out[0] = block.x - side * gy * (block.r + clearance);
  out[1] = block.y + side * gx * (block.r + clearance);
  return 1;
}

const char* hjt_mode_name(uint32_t m) {
  static const char* const kNames[HJT_MODE_COUNT] = {"tracking",
                                                     "obstacle_detected",
                                                     "characterising",
                                                     "avoiding",
                                                     "second_obstacle_detected",
                                                     "characterising_second",
                                                     "deciding_passage",
                                                     "passing",
                                                     "going_around"};
  return m < HJT_MODE_COUNT ? kNames[m] : "unknown";
}

const char* hjt_cause_name(uint32_t c) {
  static const char* const kNames[HJT_CAUSE_COUNT] = {
      "new_obstacle",   "sweep_started", "sweep_done", "passage_safe",
      "passage_unsafe", "not_between",   "clear"};
  return c < HJT_CAUSE_COUNT ? kNames[c] : "unknown";
}

}  // extern "C"
