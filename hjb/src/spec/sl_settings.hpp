// The semi-Lagrangian spec's reading, shared by its entry points (sl_entry.cpp: validate and
// memory estimate; sl_solve.cpp: solve and store): [model], [problem] and [solver] tables read
// into the model type, Problem and SolverOptions with hjb's strict field reader.
#pragma once
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <sstream>

#include "hjtab/hjb/spec_fields.hpp"
#include "hjtab/hjb/custom/sl_instances.hpp"
#include "hjtab/hjb/custom/spec_reader.hpp"
#include "model_reader.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/hjb/toml_limits.hpp"

namespace hjtab::hjb::detail::sl {

// The state names: a custom model's come from its spec (state_names()), the others' are static.
template <class M>
std::vector<std::string> state_names(const M& model) {
  if constexpr (requires { model.state_names(); })
    return model.state_names();
  else
    return {M::kStateNames.begin(), M::kStateNames.end()};
}

template <class M>
std::size_t state_axis(Fields& f, const std::string& key, const std::string& name, const M& model) {
  const std::vector<std::string> names = state_names(model);
  for (std::size_t k = 0; k < M::kStateDim; ++k)
    if (names[k] == name) return k;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "\"" : ", \"") + n + "\"";
  f.fail(key, "\"" + name + "\"", "a state of " + std::string(M::kName) + ": " + list);
}

inline std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A target disk that misses the grid's box is never reached from any node (every value would
// be the time cap): refuse it, showing the box. Periodic axes wrap, so they never miss.
inline void check_target_in_box(const Grid& grid, const Problem& p, const std::string& source) {
  if (p.target_center.empty() || p.kind != ProblemKind::kMinimumTime) return;  // a terminal-cost target may lie anywhere
  double d2 = 0;
  std::string center, box;
  for (std::size_t k = 0; k < p.target_center.size() && k < grid.ndim(); ++k) {
    const Axis& a = grid.axis(k);
    const double c = p.target_center[k];
    if (!a.periodic) d2 += std::pow(std::max({a.lo - c, c - a.hi, 0.0}), 2);
    center += (k ? ", " : "") + short_number(c);
    box += (k ? "x[" : "[") + short_number(a.lo) + "," + short_number(a.hi) + (a.periodic ? ")" : "]");
  }
  if (std::sqrt(d2) > p.target_radius)
    throw Error(ErrorCode::kInvalidSpec,
                source + ": field 'problem.target.center': target center (" + center +
                    ") lies outside the grid box " + box +
                    (p.target_radius > 0 ? " (radius " + short_number(p.target_radius) + ")" : "") +
                    ": no node reaches it");
}

struct Settings {
  Problem problem;
  SolverOptions options;
  std::string store;  // "time", "kruzkov" or "cost"
  double time_cap = 1e3;
};

template <class M>
Settings read_settings(const toml::table& root, const std::string& source, const Grid& grid,
                       const M& model) {
  Settings s;
  Problem& p = s.problem;
  Fields top(root, "", source);
  top.string("solver", "");
  top.string("title", "");
  top.string("description", "");
  top.table("grid");
  top.table("model");
  const toml::table* pt = top.table("problem");
  if (!pt) top.fail("problem", "nothing", "a [problem] table");
  Fields f(*pt, "problem", source);
  p.kind = static_cast<ProblemKind>(
      f.choice("kind", {"minimum_time", "discounted", "finite_horizon"}, 0));
  if (const toml::table* t = f.table("target")) {
    Fields tf(*t, "problem.target", source);
    p.target_center = tf.numbers("center", {});
    if (p.target_center.empty() || p.target_center.size() > M::kStateDim)
      tf.fail("center", "nothing", "1 to " + std::to_string(M::kStateDim) + " coordinates");
    p.target_radius = tf.number("radius", 0.0, 0.0);
    tf.finish();
  } else if (p.kind == ProblemKind::kMinimumTime) {
    f.fail("target", "nothing", "a target {center = [...], radius = r} for minimum time");
  }
  const std::size_t nd = M::kStateDim, nc = M::kControlDim;
  p.q = f.numbers("q", std::vector<double>(nd, 0.0), nd);
  p.r = f.numbers("r", std::vector<double>(nc, 0.0), nc);
  p.x_ref = f.numbers("x_ref", std::vector<double>(nd, 0.0), nd);
  p.u_ref = f.numbers("u_ref", std::vector<double>(nc, 0.0), nc);
  p.discount_rate =
      f.number("discount_rate", p.discount_rate, 0.0, INFINITY, p.kind == ProblemKind::kDiscounted);
  p.horizon = f.number("horizon", p.horizon, 0.0, INFINITY, true);
  p.q_terminal = f.numbers("q_terminal", std::vector<double>(nd, 0.0), nd);
  p.terminal_distance_weight = f.number("terminal_distance_weight", 0.0, 0.0);
  p.out_of_domain = static_cast<OutOfDomain>(f.choice("out_of_domain", {"clamp", "exit_cost"}, 0));
  p.exit_cost = f.number("exit_cost", 1.0);
  s.time_cap = f.number("time_cap", s.time_cap, 0.0, INFINITY, true);
  const std::vector<std::string> stores = p.kind == ProblemKind::kMinimumTime
                                              ? std::vector<std::string>{"time", "kruzkov"}
                                              : std::vector<std::string>{"cost"};
  s.store = stores[f.choice("store", stores, 0)];
  if (const toml::table* t = f.table("penalty")) {
    Fields pf(*t, "problem.penalty", source);
    p.penalty_weight = pf.number("weight", p.penalty_weight, 0.0);
    p.penalty_margin = pf.number("margin", p.penalty_margin, 0.0);
    pf.finish();
  }
  if (const toml::array* a = f.array("obstacles")) {
    for (std::size_t k = 0; k < a->size(); ++k) {
      const std::string path = "problem.obstacles[" + std::to_string(k) + "]";
      const toml::table* t = a->get(k)->as_table();
      if (!t) f.fail("obstacles", Fields::show(*a), "an array of obstacle tables");
      Fields of(*t, path, source);
      if (of.choice("type", {"circle", "box"}, 0) == 0) {
        const auto c = of.numbers("center", {}, 2);
        if (c.empty()) of.fail("center", "nothing", "[x, y]");
        p.circles.push_back({c[0], c[1], of.required_number("radius", 0.0)});
      } else {
        const auto lo = of.numbers("lo", {}, 2), hi = of.numbers("hi", {}, 2);
        if (lo.empty() || hi.empty() || !(hi[0] > lo[0] && hi[1] > lo[1]))
          of.fail("hi", "a box without lo < hi", "lo = [x, y] and hi = [x, y] with lo < hi");
        p.boxes.push_back({lo[0], lo[1], hi[0], hi[1]});
      }
      of.finish();
    }
  }
  if (const toml::array* a = f.array("constraints")) {
    for (std::size_t k = 0; k < a->size(); ++k) {
      const toml::table* t = a->get(k)->as_table();
      if (!t) f.fail("constraints", Fields::show(*a), "an array of {state, lo, hi} tables");
      Fields cf(*t, "problem.constraints[" + std::to_string(k) + "]", source);
      StateConstraint c;
      c.axis = state_axis<M>(cf, "state", cf.string("state", ""), model);
      c.lo = cf.number("lo", -INFINITY);
      c.hi = cf.number("hi", INFINITY, c.lo);
      cf.finish();
      p.constraints.push_back(c);
    }
  }
  f.finish();

  SolverOptions& o = s.options;
  o.tolerance_horizon = s.time_cap;  // minimum time: the seconds bound covers the stored range
  constexpr bool game = game_dim<M>() > 0;  // policy iteration is refused for games
  if (game) o.scheme = Scheme::kValueIteration;
  if (const toml::table* t = top.table("solver_options")) {
    Fields sf(*t, "solver_options", source);
    // order = 2: value iteration with Heun feet and cfl 2 unless set (docs/spec.md).
    o.order = static_cast<int>(sf.count("order", 1, 1));
    if (o.order > 2) sf.fail("order", std::to_string(o.order), "1 or 2");
    const bool order2 = o.order == 2;
    if (order2 && M::kStateDim > 4)
      sf.fail("order", "2 for " + std::string(M::kName) + " (" + std::to_string(M::kStateDim) +
                           " states)",
              "1: order 2's 4^d-node stencils are for models of up to 4 states");
    o.scheme = static_cast<Scheme>(
        sf.choice("scheme", {"value_iteration", "policy_iteration"}, order2 || game ? 0 : 1));
    if (game && o.scheme == Scheme::kPolicyIteration && p.kind != ProblemKind::kFiniteHorizon)
      sf.fail("scheme", "\"policy_iteration\"",
              "\"value_iteration\" for " + std::string(M::kName) +
                  ", a game (its policy evaluation would be a max over disturbances)");
    o.gauss_seidel = sf.choice("sweeps", {"gauss_seidel", "jacobi"}, 0) == 0;
    o.foot = static_cast<FootScheme>(sf.choice("foot", {"euler", "heun"}, order2 ? 1 : 0));
    if (order2 && o.scheme == Scheme::kPolicyIteration)
      sf.fail("scheme", "\"policy_iteration\"",
              "\"value_iteration\" with order = 2 (its limited cubic is not linear in the values)");
    if (order2 && o.foot != FootScheme::kHeun)
      sf.fail("foot", "\"euler\"", "\"heun\" with order = 2");
    o.dt = sf.number("dt", 0.0, 0.0);
    o.cfl = sf.number("cfl", order2 ? 2.0 : o.cfl, 0.0, INFINITY, true);
    if (const toml::node* n = sf.node("controls")) {
      const toml::array* a = n->as_array();
      if (!a || a->size() != nc)
        sf.fail(
            "controls", Fields::show(*n),
            "an array of " + std::to_string(nc) + " sample counts (" + std::string(M::kName) + ")");
      for (const auto& e : *a) {
        if (!e.is_integer() || *e.value<std::int64_t>() < 1)
          sf.fail("controls", Fields::show(*n), "integers >= 1");
        o.control_samples.push_back(static_cast<std::size_t>(*e.value<std::int64_t>()));
      }
    }
    if (const toml::node* n = sf.node("disturbance_samples")) {
      constexpr std::size_t ndist = game_dim<M>();
      const toml::array* a = n->as_array();
      if (ndist == 0)
        sf.fail("disturbance_samples", Fields::show(*n),
                "nothing: model " + std::string(M::kName) + " has no disturbance");
      if (!a || a->size() != ndist)
        sf.fail("disturbance_samples", Fields::show(*n),
                "an array of " + std::to_string(ndist) + " sample counts (" +
                    std::string(M::kName) + ")");
      for (const auto& e : *a) {
        if (!e.is_integer() || *e.value<std::int64_t>() < 1)
          sf.fail("disturbance_samples", Fields::show(*n), "integers >= 1");
        o.disturbance_samples.push_back(static_cast<std::size_t>(*e.value<std::int64_t>()));
      }
    }
    o.tolerance = sf.number("tolerance", o.tolerance, 0.0, INFINITY, true);
    o.tolerance_horizon = sf.number("tolerance_horizon", o.tolerance_horizon, 0.0, INFINITY, true);
    o.max_iterations = sf.count("max_iterations", o.max_iterations, 1);
    o.warm_sweeps = sf.count("warm_sweeps", o.warm_sweeps);
    o.linear_solver =
        static_cast<LinearSolver>(sf.choice("linear_solver", {"auto", "umfpack", "bicgstab"}, 0));
    o.direct_memory_limit =
        sf.number("direct_memory_limit_gb", o.direct_memory_limit / 1e9, 0.0) * 1e9;
    o.direct_flop_limit = sf.number("direct_flop_limit", o.direct_flop_limit, 0.0);
    o.linear_tolerance = sf.number("linear_tolerance", o.linear_tolerance, 0.0, 1.0, true);
    sf.finish();
  }
  top.finish();
  if (grid.ndim() != nd)
    throw Error(ErrorCode::kInvalidSpec, source + ": field 'grid.axes': found " +
                                             std::to_string(grid.ndim()) + " axes, expected " +
                                             std::to_string(nd) + " for model " +
                                             std::string(M::kName));
  check_target_in_box(grid, p, source);
  return s;
}

template <class Fn>
void with_model(const toml::table& root, const std::string& source, Fn&& fn) {
  Fields top(root, "", source);
  const toml::table* mt = top.table("model");
  if (!mt) top.fail("model", "nothing", "a [model] table with name = ...");
  Fields mf(*mt, "model", source);
  const std::string name = mf.string("name", "");
  if (name == "custom") {  // dynamics written in the spec (docs/spec.md "Custom models")
    with_custom_model(read_custom_model_spec(root, *mt, source), fn, source + ": field 'model'");
    return;
  }
  std::string list;
  for (auto n : kModelNames) list += (list.empty() ? "\"" : ", \"") + std::string(n) + "\"";
  list += ", \"custom\"";
  const bool known = visit_model_type(name, [&](auto tag) {
    auto model = read_model(mf, tag);
    mf.finish();
    fn(model);
  });
  if (!known) mf.fail("name", "\"" + name + "\"", "one of " + list);
}

inline toml::table parse(const std::string& text, const std::string& source) {
  check_toml_depth(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw Error(ErrorCode::kInvalidSpec, source + ": " + std::string(e.description()));
  }
}

}  // namespace hjtab::hjb::detail::sl
