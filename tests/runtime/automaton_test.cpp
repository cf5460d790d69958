// The mode automaton on scripted straight runs past circles seen by a sweeping beam: the exact
// transition sequences (one obstacle, a safe and an unsafe passage), circle estimates, the ring.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "hjtab/hjt_automaton.h"

namespace {

struct Run {
  std::vector<hjt_event> events;
  std::vector<hjt_circle> circles;
  std::vector<hjt_circle> penalties_at_end;
  uint32_t max_penalties = 0;
};

// Ray from (x, y) along angle th against circle c: distance to the first crossing, or INFINITY.
double ray_circle(double x, double y, double th, const hjt_circle& c) {
  const double dx = std::cos(th), dy = std::sin(th);
  const double fx = x - c.x, fy = y - c.y;
  const double b = fx * dx + fy * dy, cc = fx * fx + fy * fy - c.r * c.r;
  const double disc = b * b - cc;
  if (disc < 0) return INFINITY;
  const double t = -b - std::sqrt(disc);
  return t >= 0 ? t : INFINITY;
}

// The vehicle drives along +y at x = 0 from y = 0 to y_end at 0.5 m/s, heading toward (0, 8); the
// beam sweeps +-60 deg at 2 rad/s, 50 samples per second, range 2.5 m.
Run drive(const std::vector<hjt_circle>& truth, double y_end, double ds = 0.3) {
  hjt_automaton_options o;
  hjt_automaton_default_options(&o);
  o.safety_distance = ds;
  o.association_gap = 0.5;
  hjt_status st;
  hjt_automaton* a = hjt_automaton_create(&o, nullptr, &st);
  REQUIRE(st == HJT_OK);
  const double goal[2] = {0, 8};
  REQUIRE(hjt_automaton_set_goal(a, goal) == HJT_OK);
  Run run;
  const double dt = 0.02, rate = 2.0;
  double angle = -o.delta_max, dir = 1;
  for (double t = 0; t <= y_end / 0.5; t += dt) {
    const double pose[3] = {0, 0.5 * t, M_PI / 2};
    double r = INFINITY;
    for (const auto& c : truth) r = std::min(r, ray_circle(pose[0], pose[1], pose[2] + angle, c));
    REQUIRE(hjt_automaton_measure(a, t, pose, angle, r, r <= 2.5) == HJT_OK);
    hjt_circle pen[32];
    run.max_penalties = std::max(run.max_penalties, hjt_automaton_penalties(a, pen, 32));
    hjt_event e;
    while (hjt_automaton_poll(a, &e)) run.events.push_back(e);
    angle += dir * rate * dt;
    if (angle > o.delta_max) angle = 2 * o.delta_max - angle, dir = -1;
    if (angle < -o.delta_max) angle = -2 * o.delta_max - angle, dir = 1;
  }
  run.circles.resize(hjt_automaton_obstacles(a, nullptr, nullptr, 0));
  hjt_automaton_obstacles(a, run.circles.data(), nullptr,
                          static_cast<uint32_t>(run.circles.size()));
  run.penalties_at_end.resize(hjt_automaton_penalties(a, nullptr, 0));
  hjt_automaton_penalties(a, run.penalties_at_end.data(),
                          static_cast<uint32_t>(run.penalties_at_end.size()));
  CHECK(hjt_automaton_dropped_events(a) == 0);
  hjt_automaton_destroy(a);
  return run;
}

std::string sequence(const Run& r) {
  std::string s = hjt_mode_name(HJT_MODE_TRACKING);
  for (const auto& e : r.events)
    s += std::string(" -") + hjt_cause_name(e.cause) + "-> " + hjt_mode_name(e.to);
  return s;
}

void check_estimate(const hjt_circle& est, const hjt_circle& truth) {
  // Hits lie on the true circle, so the smallest circle enclosing them is no larger and its
  // centre lies within R of the true one; the sweeps see enough of the arc to get close.
  CHECK(est.r <= truth.r + 1e-6);
  CHECK(est.r >= 0.6 * truth.r);
  CHECK(std::hypot(est.x - truth.x, est.y - truth.y) <= 0.6 * truth.r);
}

}  // namespace

TEST_CASE("automaton: one obstacle, tracking -> characterise -> avoid -> tracking",
          "[runtime][automaton]") {
  const hjt_circle o1{0.6, 3.0, 0.4};
  const Run r = drive({o1}, 5.0);
  INFO(sequence(r));
  REQUIRE(r.events.size() == 4);
  CHECK(sequence(r) ==
        "tracking -new_obstacle-> obstacle_detected -sweep_started-> characterising "
        "-sweep_done-> avoiding -clear-> tracking");
  // The obstacle is first hit at about 2.5 m; characterising takes at most one full sweep.
  CHECK(r.events[0].time < 3.0);
  CHECK(r.events[2].time - r.events[0].time <= 2 * (2 * M_PI / 3) / 2.0 + 0.05);
  // Clear when the estimated centre passes abeam (at 0.5 m/s); it lies short of the true one.
  CHECK(0.5 * r.events[3].time == Approx(r.circles[0].y).margin(0.02));
  REQUIRE(r.circles.size() == 1);
  check_estimate(r.circles[0], o1);
  CHECK(r.penalties_at_end.size() == 1);
}

TEST_CASE("automaton: a safe passage between two obstacles is taken", "[runtime][automaton]") {
  const hjt_circle o1{0.6, 3.0, 0.4}, o2{-0.9, 4.2, 0.4};
  const Run r = drive({o1, o2}, 6.0);
  INFO(sequence(r));
  CHECK(sequence(r) ==
        "tracking -new_obstacle-> obstacle_detected -sweep_started-> characterising "
        "-sweep_done-> avoiding -new_obstacle-> second_obstacle_detected "
        "-sweep_started-> characterising_second -sweep_done-> deciding_passage "
        "-passage_safe-> passing -clear-> tracking");
  REQUIRE(r.events.size() == 8);
  const hjt_event& d = r.events[6];
  CHECK(d.obstacle == 0);
  CHECK(d.other == 1);
  // True gap |C1C2| - R1 - R2 - 2 ds = 1.921 - 0.8 - 0.6 = 0.521; the estimates see front arcs.
  CHECK(d.gap == Approx(0.521).margin(0.3));
  REQUIRE(r.circles.size() == 2);
  check_estimate(r.circles[0], o1);
  check_estimate(r.circles[1], o2);
  CHECK(r.max_penalties == 2);  // no bridge
}

TEST_CASE("automaton: an unsafe passage is closed and the vehicle goes around",
          "[runtime][automaton]") {
  // Boundaries 0.7 m apart (more than the association gap), less than 2 ds = 1.0.
  const hjt_circle o1{0.6, 3.0, 0.4}, o2{-0.6, 3.9, 0.4};
  const Run r = drive({o1, o2}, 5.0, 0.5);
  INFO(sequence(r));
  REQUIRE(r.events.size() >= 7);
  CHECK(hjt_mode_name(r.events[6].to) == std::string("going_around"));
  CHECK(r.events[6].cause == HJT_CAUSE_PASSAGE_UNSAFE);
  CHECK(r.events[6].gap < 0);
  // True gap 1.5 - 0.8 - 1.0 = -0.3.
  CHECK(r.events[6].gap == Approx(-0.3).margin(0.25));
  CHECK(sequence(r) ==
        "tracking -new_obstacle-> obstacle_detected -sweep_started-> characterising "
        "-sweep_done-> avoiding -new_obstacle-> second_obstacle_detected "
        "-sweep_started-> characterising_second -sweep_done-> deciding_passage "
        "-passage_unsafe-> going_around -clear-> tracking");
  CHECK(r.max_penalties == 3);  // two circles and the bridge across the gap
}

TEST_CASE("automaton: the event ring keeps the newest and counts the dropped",
          "[runtime][automaton]") {
  hjt_automaton_options o;
  hjt_automaton_default_options(&o);
  o.event_capacity = 2;
  o.min_points = 1;  // the sweep alone closes the characterisation
  hjt_status st;
  hjt_automaton* a = hjt_automaton_create(&o, nullptr, &st);
  REQUIRE(a);
  const double pose[3] = {0, 0, 0};
  // A hit starts a detection; the beam then reaches both limits (the far hit is ignored).
  REQUIRE(hjt_automaton_measure(a, 0.0, pose, 0.0, 1.0, 1) == HJT_OK);  // -> detected
  REQUIRE(hjt_automaton_measure(a, 0.1, pose, 0.0, 1.0, 1) == HJT_OK);  // -> characterising
  REQUIRE(hjt_automaton_measure(a, 0.2, pose, -o.delta_max, 1.0, 1) == HJT_OK);
  REQUIRE(hjt_automaton_measure(a, 0.3, pose, o.delta_max, 1.0, 0) == HJT_OK);  // -> avoiding
  CHECK(hjt_automaton_mode(a) == HJT_MODE_AVOIDING);
  CHECK(hjt_automaton_dropped_events(a) == 1);
  hjt_event e;
  REQUIRE(hjt_automaton_poll(a, &e) == 1);
  CHECK(e.to == HJT_MODE_CHARACTERISING);
  REQUIRE(hjt_automaton_poll(a, &e) == 1);
  CHECK(e.to == HJT_MODE_AVOIDING);
  CHECK(e.time == Approx(0.3));
  CHECK(hjt_automaton_poll(a, &e) == 0);
  CHECK(hjt_automaton_measure(a, 0.4, pose, NAN, 1.0, 1) == HJT_ERR_ARGUMENT);
  hjt_automaton_destroy(a);
  o.max_points = 0;
  CHECK(hjt_automaton_create(&o, nullptr, &st) == nullptr);
  CHECK(st == HJT_ERR_ARGUMENT);
}

TEST_CASE("automaton: detour point beside a circle in the corridor, none once past",
          "[runtime][automaton]") {
  hjt_automaton_options o;
  hjt_automaton_default_options(&o);
  hjt_status st;
  hjt_automaton* a = hjt_automaton_create(&o, nullptr, &st);
  REQUIRE(a);
  const double goal[2] = {0, 8};
  REQUIRE(hjt_automaton_set_goal(a, goal) == HJT_OK);
  double w[2];
  const double pose[3] = {0, 0, M_PI / 2};
  CHECK(hjt_automaton_waypoint(a, pose, 0.9, w) == 0);  // nothing known
  // Sweep a circle at (0.2, 2.5), r 0.5, seen from the origin.
  const hjt_circle truth{0.2, 2.5, 0.5};
  // Out to +delta_max and back to -delta_max: a full sweep after the first hit.
  for (int k = 0; k <= 240; ++k) {
    const double ang = o.delta_max * (k <= 120 ? -1 + k / 60.0 : 3 - k / 60.0);
    const double r = ray_circle(0, 0, M_PI / 2 + ang, truth);
    REQUIRE(hjt_automaton_measure(a, 0.01 * k, pose, ang, std::isfinite(r) ? r : 0,
                                  std::isfinite(r)) == HJT_OK);
  }
  REQUIRE(hjt_automaton_mode(a) == HJT_MODE_AVOIDING);
  hjt_circle c;
  REQUIRE(hjt_automaton_obstacles(a, &c, nullptr, 1) == 1);
  check_estimate(c, truth);
  REQUIRE(hjt_automaton_waypoint(a, pose, 0.9, w) == 1);
  // The centre lies right of the way to the goal: pass it on the left at radius + clearance.
  CHECK(w[0] == Approx(c.x - (c.r + 0.9)));
  CHECK(w[1] == Approx(c.y));
  const double past[3] = {-1.5, 3.5, M_PI / 2};
  CHECK(hjt_automaton_waypoint(a, past, 0.9, w) == 0);
  hjt_automaton_destroy(a);
}
