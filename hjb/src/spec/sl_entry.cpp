// The semi-Lagrangian solver behind a spec: [model], [problem] and [solver] tables read into
// the model type, Problem and SolverOptions, then solved and stored with the solve summary.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>

#include "hjtab/hjb/spec_fields.hpp"
#include "hjtab/hjb/custom/sl_instances.hpp"
#include "hjtab/hjb/custom/spec_reader.hpp"
#include "hjtab/hjb/distributed/sl_slab.hpp"
#include "hjtab/hjb/distributed/slab_spec.hpp"
#include "model_reader.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/hjb/toml_limits.hpp"

namespace hjtab::hjb::detail {
namespace {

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

std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A target disk that misses the grid's box is never reached from any node (every value would
// be the time cap): refuse it, showing the box. Periodic axes wrap, so they never miss.
void check_target_in_box(const Grid& grid, const Problem& p, const std::string& source) {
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

// Discrete Lipschitz constant of node values over the non-periodic axes: L_k the largest
// |V_i - V_j| / spacing between neighbours along axis k, combined as sqrt(sum L_k^2), so that
// |V_i - V_j| <= L |x_i - x_j| for any two nodes that differ only along non-periodic axes.
double lipschitz_estimate(const Grid& grid, const std::vector<double>& v) {
  double sum = 0.0;
  for (std::size_t k = 0; k < grid.ndim(); ++k) {
    const Axis& a = grid.axis(k);
    if (a.periodic) continue;
    const std::size_t st = grid.stride(k);
    double lk = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if ((i / st) % a.n + 1 < a.n) lk = std::max(lk, std::abs(v[i + st] - v[i]));
    lk /= a.spacing();
    sum += lk * lk;
  }
  return std::sqrt(sum);
}

toml::table parse(const std::string& text, const std::string& source) {
  check_toml_depth(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw Error(ErrorCode::kInvalidSpec, source + ": " + std::string(e.description()));
  }
}

}  // namespace

void validate_semi_lagrangian(const std::string& text, const std::string& source) {
  const toml::table root = parse(text, source);
  with_model(root, source, [&](const auto& model) {
    using M = std::decay_t<decltype(model)>;
    std::size_t nd = 0;
    const toml::array* grid_axes = nullptr;
    if (const toml::node* g = root.get("grid"))
      if (const toml::node* a = g->as_table() ? g->as_table()->get("axes") : nullptr)
        grid_axes = a->as_array(), nd = grid_axes ? grid_axes->size() : 0;
    // The axes' box as the spec gives it (plan_build has checked it), so that the target is
    // checked against it before any situation is solved; 2 nodes stand for any n.
    std::vector<Axis> axes(nd);
    for (std::size_t k = 0; k < nd; ++k) {
      axes[k] = Axis{"a" + std::to_string(k), 0, 1, 2, false, ""};
      const toml::table* t = grid_axes->get(k)->as_table();
      const std::optional<double> lo = t ? t->get("lo") ? t->get("lo")->value<double>() : std::nullopt : std::nullopt;
      const std::optional<double> hi = t ? t->get("hi") ? t->get("hi")->value<double>() : std::nullopt : std::nullopt;
      if (lo && hi && *hi > *lo && std::isfinite(*hi - *lo)) {
        axes[k].lo = *lo, axes[k].hi = *hi;
        axes[k].periodic = t->get("periodic") && t->get("periodic")->value<bool>().value_or(false);
      }
    }
    read_settings<M>(root, source, nd ? Grid(axes) : Grid(), model);
  });
}

// The solver's arrays (semi_lagrangian.hpp): per node the values and the next sweep's, the
// coordinates, the node flags, costs, discounts and terminal values, the foot table's layer index
// and, for policy iteration, the policies and the sparse system's triplets (2^D + 1 a row); per
// control its sample and costs; the foot table itself at most 64 MB. Computed in double, so a
// product of sizes cannot wrap.
MemoryEstimate memory_semi_lagrangian(const std::string& text, const std::string& source,
                                      const Grid& grid) {
  const toml::table root = parse(text, source);
  MemoryEstimate m;
  with_model(root, source, [&](const auto& model) {
    using M = std::decay_t<decltype(model)>;
    const Settings s = read_settings<M>(root, source, grid, model);
    constexpr double d = static_cast<double>(M::kStateDim);
    constexpr double corners = static_cast<double>(std::size_t{1} << M::kStateDim);
    double per_node = 16 + 8 * d + 1 + 24 + 4;
    if (s.problem.kind != ProblemKind::kFiniteHorizon &&
        s.options.scheme == Scheme::kPolicyIteration)
      per_node += 8 + 16 * (corners + 1) + 8;
    if (s.options.order == 2) per_node += 16;  // the target extension and per-node penalty
    double controls = 1;
    for (std::size_t k = 0; k < M::kControlDim; ++k)
      controls *= s.options.control_samples.empty()
                      ? 5.0
                      : static_cast<double>(s.options.control_samples[k]);
    const double per_control = 8.0 * static_cast<double>(M::kControlDim) + 3 * 8.0 + 24.0;
    const double nodes = static_cast<double>(grid.size());
    m.bytes = nodes * per_node + controls * per_control + 64e6;
    std::ostringstream o;
    o << "grid " << nodes << " nodes x " << per_node << " B + " << controls << " controls x "
      << per_control << " B + 64 MB of precomputed feet";
    m.detail = o.str();
  });
  return m;
}

namespace {

// Values in the stored unit (minimum time from the Kruzkov transform, or as solved).
void to_stored_unit(const Settings& s, std::vector<double>& v) {
  if (s.store == "time")
    for (double& x : v) x = kruzkov_to_time(x, s.time_cap);
}

// The stop rule's record (docs/spec.md "Stop rule"): tolerance and achieved bound in the table's
// units; null for the finite horizon, which does not iterate. A non-finite bound is null too.
nlohmann::json stop_rule_metadata(const SolveSummary& sum) {
  if (sum.tolerance_unit.empty()) return nullptr;
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  nlohmann::json bounds = nlohmann::json::array();
  for (double b : sum.error_bounds) bounds.push_back(num(b));
  nlohmann::json j = {
      {"unit", sum.tolerance_unit},
      {"tolerance", sum.tolerance},
      {"error_bound", num(sum.error_bound)},
      {"error_bounds", bounds},
      {"contraction", sum.contraction},
      {"rigorous", sum.bound_rigorous},
  };
  if (sum.tolerance_unit == "s") {
    j["horizon"] = sum.bound_horizon;
    j["nodes_beyond_horizon"] = sum.nodes_beyond_horizon;
  }
  return j;
}

// The metadata of a solved situation; `lipschitz` is the stored values' (cost tables only).
template <class M>
std::string sl_metadata(const M& model, const Grid& grid, const Settings& s,
                        const SolveSummary& sum, double lipschitz) {
  // Out-of-domain slope (docs/format.md): a time needs at least d / K to cover a distance d
  // (|f| <= K); a cost table extends with its own Lipschitz constant.
  const double k_speed = model.speed_bound();
  const double slope = s.store == "cost" ? lipschitz
                       : k_speed > 0.0   ? 1.0 / k_speed
                                         : 0.0;
  nlohmann::json meta = {
      {"values", s.store == "time" ? "minimum time T [s]"
                 : s.store == "kruzkov" ? "Kruzkov transform v = 1 - exp(-T)"
                                        : "cost"},
      {"store", s.store},
      {"solver", "semi_lagrangian"},
      {"scheme", sum.scheme},
      {"sweeps", sum.sweeps},
      {"termination", sum.termination},
      {"iterations", sum.iterations},
      {"linear_solves", sum.linear_solves},
      {"linear_solvers", sum.linear_solvers},
      {"residuals", sum.residuals},
      {"wall_seconds", sum.wall_seconds},
      {"dt", sum.dt},
      {"foot", s.options.foot == FootScheme::kEuler ? "euler" : "heun"},
      {"controls", sum.controls},
      {"nodes", sum.nodes},
      {"node_control_updates", sum.node_control_updates},
      {"shape", grid.shape()},
      {"model", std::string(M::kName)},
      {"lipschitz_bound", model.lipschitz_bound()},
      {"speed_bound", model.speed_bound()},
      {"se2_invariant", model.se2_invariant()},
      {"outside_slope", slope},
  };
  if (s.store == "time") meta["time_cap"] = s.time_cap;
  meta["converged"] = sum.converged;
  meta["stop_rule"] = stop_rule_metadata(sum);
  if constexpr (requires { model.metadata_json(); })  // a custom model: enough to rebuild it
    meta["custom_model"] = nlohmann::json::parse(model.metadata_json());
  if (s.options.order != 1) meta["order"] = s.options.order;  // order-1 metadata unchanged
  if (sum.disturbances > 0) {  // a game: the upper value over these disturbance samples
    meta["disturbances"] = sum.disturbances;
    std::vector<std::size_t> counts = s.options.disturbance_samples;
    if (counts.empty()) counts.assign(game_dim<M>(), SolverOptions::kDefaultDisturbanceSamples);
    meta["disturbance_samples"] = counts;
  }
  return meta.dump();
}

// The table of a solved situation: values in the stored unit and the solve summary.
template <class M>
Table sl_table(const M& model, const Grid& grid, const Settings& s, const SolveSummary& sum,
               std::vector<double> v) {
  to_stored_unit(s, v);
  const double lip = s.store == "cost" ? lipschitz_estimate(grid, v) : 0.0;
  return Table(grid, std::move(v), sl_metadata(model, grid, s, sum, lip));
}

// lipschitz_estimate over slabs: each rank's owned differences, the one across its lower slab
// boundary from the left neighbour's last slab, combined by max-reductions (the same number).
double lipschitz_estimate_slab(const Grid& grid, const std::vector<double>& v,
                               const SlabLayout& l, SlabComm& comm) {
  const Axis& a0 = grid.axis(0);
  std::vector<unsigned char> last;
  if (!a0.periodic && !v.empty()) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data() + v.size() - l.slab);
    last.assign(p, p + l.slab * sizeof(double));
  }
  const std::vector<unsigned char> left = a0.periodic ? std::vector<unsigned char>{}
                                                      : comm.shift_right(last);
  double sum = 0.0;
  for (std::size_t k = 0; k < grid.ndim(); ++k) {
    const Axis& a = grid.axis(k);
    if (a.periodic) continue;
    const std::size_t st = grid.stride(k);
    const std::size_t first = l.begin * l.slab;
    double lk = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (((first + i) / st) % a.n + 1 < a.n && i + st < v.size())
        lk = std::max(lk, std::abs(v[i + st] - v[i]));
    if (k == 0 && left.size() == l.slab * sizeof(double)) {
      const auto* prev = reinterpret_cast<const double*>(left.data());
      for (std::size_t i = 0; i < l.slab; ++i) lk = std::max(lk, std::abs(v[i] - prev[i]));
    }
    lk = comm.max(lk);
    lk /= a.spacing();
    sum += lk * lk;
  }
  return std::sqrt(sum);
}

}  // namespace

Table solve_semi_lagrangian_spec(const std::string& text, const std::string& source,
                                 const Grid& grid, const SolveObserver& observer) {
  const toml::table root = parse(text, source);
  Table table;
  with_model(root, source, [&](const auto& model) {
    using M = std::decay_t<decltype(model)>;
    const Settings s = read_settings<M>(root, source, grid, model);
    SolveSummary sum;
    std::vector<double> v = solve_semi_lagrangian(model, grid, s.problem, s.options, sum, observer);
    table = sl_table(model, grid, s, sum, std::move(v));
  });
  return table;
}

// The decomposed solve (distributed/ calls it through solve_situation_slab): this rank's owned
// values in the stored unit and the situation's metadata (reduced over the ranks).
SlabTable solve_semi_lagrangian_slab_spec(const std::string& text, const std::string& source,
                                          const Grid& grid, SlabComm& comm, SlabLayout& layout,
                                          const SolveObserver& observer) {
  const toml::table root = parse(text, source);
  SlabTable table;
  with_model(root, source, [&](const auto& model) {
    using M = std::decay_t<decltype(model)>;
    const Settings s = read_settings<M>(root, source, grid, model);
    SolveSummary sum;
    table.owned = solve_semi_lagrangian_slab(model, grid, s.problem, s.options, comm, sum,
                                             &layout, observer);
    to_stored_unit(s, table.owned);
    const double lip =
        s.store == "cost" ? lipschitz_estimate_slab(grid, table.owned, layout, comm) : 0.0;
    table.metadata_json = sl_metadata(model, grid, s, sum, lip);
  });
  return table;
}

}  // namespace hjtab::hjb::detail
