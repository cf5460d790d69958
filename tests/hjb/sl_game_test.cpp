// Games in the semi-Lagrangian solver (the upper value min_u max_d): x' = u + d against its
// closed form in 1-D and 2-D with the observed order, the game value against the value without
// disturbance (>= everywhere, equal when b = 0, every scheme), min-max not max-min, thread-count
// independence, the summary's counts and the refusals.
#include <omp.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <string_view>

#include "hjtab/error.hpp"
#include "hjtab/hjb/distributed/sl_slab.hpp"
#include "hjtab/hjb/model.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"
#include "hjtab/hjb/spec.hpp"

using namespace hjtab;
using namespace hjtab::hjb;
using Catch::Detail::Approx;
using Catch::Matchers::Contains;

namespace {

// x' = u (+ d) in N dimensions, u in the box [-a, a]^N; every state a translation axis.
template <std::size_t N>
struct Additive {
  static constexpr std::size_t kStateDim = N, kControlDim = N;
  static constexpr bool kSe2Invariant = false;
  static constexpr std::array<int, 3> kSe2Axes = kNoSe2Axes;
  static constexpr auto kStateNames = [] {
    std::array<std::string_view, N> a{};
    for (std::size_t k = 0; k < N; ++k) a[k] = k == 0 ? "x" : "y";
    return a;
  }();
  static constexpr auto kControlNames = [] {
    std::array<std::string_view, N> a{};
    for (std::size_t k = 0; k < N; ++k) a[k] = k == 0 ? "ux" : "uy";
    return a;
  }();
  static constexpr auto kTranslationAxes = [] {
    std::array<bool, N> a{};
    a.fill(true);
    return a;
  }();
  double a = 1.0, b = 0.0;
  void dynamics(const double*, const double* u, double* dx) const {
    for (std::size_t k = 0; k < N; ++k) dx[k] = u[k];
  }
  std::array<double, N> control_lower() const { return filled(-a); }
  std::array<double, N> control_upper() const { return filled(a); }
  double lipschitz_bound() const { return 0.0; }
  double speed_bound() const { return std::sqrt(static_cast<double>(N)) * (a + b); }
  bool se2_invariant() const { return false; }
  static std::array<double, N> filled(double v) {
    std::array<double, N> r{};
    r.fill(v);
    return r;
  }
};

// The no-disturbance model: x' = u.
template <std::size_t N>
struct Plain : Additive<N> {
  static constexpr std::string_view kName = "plain";
};

// The game: x' = u + d, d in the box [-b, b]^N (the contract of model.hpp).
template <std::size_t N>
struct Game : Additive<N> {
  static constexpr std::string_view kName = "additive_game";
  static constexpr std::size_t kDisturbanceDim = N;
  using Additive<N>::dynamics;
  void dynamics(const double*, const double* u, const double* d, double* dx) const {
    for (std::size_t k = 0; k < N; ++k) dx[k] = u[k] + d[k];
  }
  std::array<double, N> disturbance_lower() const { return this->filled(-this->b); }
  std::array<double, N> disturbance_upper() const { return this->filled(this->b); }
};

// The same game declaring no translation axis: no foot table, every foot computed per node.
template <std::size_t N>
struct GameNoTable : Game<N> {
  static constexpr std::array<bool, N> kTranslationAxes{};
};

// x' = u d, u and d in [-1, 1]: min_u max_d never reaches the target (d reverses any u), while
// max_d min_u would (u follows d).
struct Product {
  static constexpr std::string_view kName = "product_game";
  static constexpr std::size_t kStateDim = 1, kControlDim = 1, kDisturbanceDim = 1;
  static constexpr bool kSe2Invariant = false;
  static constexpr std::array<int, 3> kSe2Axes = kNoSe2Axes;
  static constexpr std::array<std::string_view, 1> kStateNames{"x"};
  static constexpr std::array<std::string_view, 1> kControlNames{"u"};
  static constexpr std::array<bool, 1> kTranslationAxes{true};
  void dynamics(const double*, const double* u, double* dx) const { dx[0] = u[0]; }
  void dynamics(const double*, const double* u, const double* d, double* dx) const {
    dx[0] = u[0] * d[0];
  }
  std::array<double, 1> control_lower() const { return {-1.0}; }
  std::array<double, 1> control_upper() const { return {1.0}; }
  std::array<double, 1> disturbance_lower() const { return {-1.0}; }
  std::array<double, 1> disturbance_upper() const { return {1.0}; }
  double lipschitz_bound() const { return 0.0; }
  double speed_bound() const { return 1.0; }
  bool se2_invariant() const { return false; }
};

static_assert(Model<Game<1>> && Model<Game<2>> && Model<Plain<2>> && Model<Product> &&
              Model<GameNoTable<2>>);

// kR puts no node of the test grids on the target's edge.
constexpr double kA = 1.0, kB = 0.5, kR = 0.53, kHalf = 2.0;

Grid box(std::size_t n, std::size_t dim) {
  std::vector<Axis> axes;
  for (std::size_t k = 0; k < dim; ++k)
    axes.push_back({k == 0 ? "x" : "y", -kHalf, kHalf, n, false, "m"});
  return Grid(axes);
}

Problem ball(std::size_t dim) {
  Problem p;
  p.target_center.assign(dim, 0.0);
  p.target_radius = kR;
  return p;
}

SolverOptions value_iteration(std::size_t dim, bool gauss_seidel = true) {
  SolverOptions o;
  o.scheme = Scheme::kValueIteration;
  o.gauss_seidel = gauss_seidel;
  o.control_samples.assign(dim, 3);
  o.disturbance_samples.assign(dim, 3);
  o.tolerance = 1e-12;
  return o;
}

// The l-inf distance from x to the disk |y| <= r: the half side t of the smallest square about
// x that meets the disk. With p >= q the sorted |x_k|: t = p - r while q <= p - r (only the
// square's near side touches), else (p - t)^2 + (q - t)^2 = r^2.
double linf_distance_to_disk(double x, double y, double r) {
  const double p = std::max(std::abs(x), std::abs(y)), q = std::min(std::abs(x), std::abs(y));
  if (std::hypot(p, q) <= r) return 0.0;
  if (q <= p - r) return p - r;
  return 0.5 * ((p + q) - std::sqrt(2.0 * r * r - (p - q) * (p - q)));
}

// The upper value of x' = u + d, u in [-a, a]^N, d in [-b, b]^N, to the ball of radius r:
// H(p) = min_u max_d p.(u + d) = -(a - b)|p|_1, the minimum time of the velocity box
// [-(a - b), a - b]^N, i.e. the l-inf distance to the target over a - b. In 1-D (|x| - r)/(a - b).
double exact_time(const double* x, std::size_t dim) {
  const double d = dim == 1 ? std::max(std::abs(x[0]) - kR, 0.0)
                            : linf_distance_to_disk(x[0], x[1], kR);
  return d / (kA - kB);
}

template <std::size_t N>
double game_error(std::size_t n, SolveSummary* out = nullptr) {
  const Grid g = box(n, N);
  SolveSummary s;
  const auto v = solve_semi_lagrangian(Game<N>{{kA, kB}}, g, ball(N), value_iteration(N), s);
  if (out) *out = s;
  double err = 0.0;
  std::array<double, N> x;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    err = std::max(err, std::abs(kruzkov_to_time(v[i], 1e3) - exact_time(x.data(), N)));
  }
  return err;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

// First-order minimum time errors step with the target edge's place between nodes (an entry
// costs a whole step), so the order over several halvings is asserted, each halving's loosely.
TEST_CASE("game x' = u + d in 1-D: (|x| - r) / (a - b), first order", "[hjb][sl][game]") {
  const std::size_t ns[] = {41, 81, 161, 321, 641};
  double e[5];
  for (int k = 0; k < 5; ++k) e[k] = game_error<1>(ns[k]);
  for (int k = 0; k < 4; ++k) {
    const double order = std::log2(e[k] / e[k + 1]);
    INFO("dx " << 2 * kHalf / (ns[k] - 1) << ": error " << e[k] << " -> " << e[k + 1]
               << ", observed order " << order);
    CHECK(order > 0.4);
  }
  const double order = std::log2(e[0] / e[4]) / 4;
  INFO("errors " << e[0] << " .. " << e[4] << ", observed order over 4 halvings " << order);
  CHECK(order > 0.85);
  CHECK(order < 1.2);
  CHECK(e[4] < 1e-2);
}

TEST_CASE("game x' = u + d in 2-D boxes: l-inf distance / (a - b), first order",
          "[hjb][sl][game]") {
  const std::size_t ns[] = {41, 81, 161};
  double e[3];
  SolveSummary s, s81;
  for (int k = 0; k < 3; ++k) e[k] = game_error<2>(ns[k], &s), s81 = k == 1 ? s : s81;
  for (int k = 0; k < 2; ++k) {
    const double order = std::log2(e[k] / e[k + 1]);
    INFO("dx " << 2 * kHalf / (ns[k] - 1) << ": error " << e[k] << " -> " << e[k + 1]
               << ", observed order " << order);
    CHECK(order > 0.4);
  }
  const double order = std::log2(e[0] / e[2]) / 2;
  INFO("errors " << e[0] << " .. " << e[2] << ", observed order over 2 halvings " << order);
  CHECK(order > 0.75);
  CHECK(e[2] < 5e-2);
  s = s81;
  // The summary counts every (node, control, disturbance) of every sweep.
  CHECK(s.controls == 9);
  CHECK(s.disturbances == 9);
  CHECK(s.termination == "converged");
  const Grid g = box(81, 2);
  std::size_t target = 0;
  std::array<double, 2> x;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    target += std::sqrt(x[0] * x[0] + x[1] * x[1]) - kR <= 0.0;  // the solver's test
  }
  CHECK(s.node_control_updates ==
        static_cast<double>(s.iterations) * static_cast<double>(g.size() - target) * 81.0);
}

TEST_CASE("game value >= the value without disturbance, equal when b = 0", "[hjb][sl][game]") {
  const Grid g = box(41, 2);
  const Problem p = ball(2);
  SolveSummary s;
  // Without disturbance: policy iteration, the exact discrete fixed point.
  SolverOptions o0 = value_iteration(2);
  o0.disturbance_samples.clear();
  o0.scheme = Scheme::kPolicyIteration;
  SolverOptions o = value_iteration(2);
  o.dt = 0.05;
  o0.dt = o.dt;
  const auto v0 = solve_semi_lagrangian(Plain<2>{{kA, 0.0}}, g, p, o0, s);
  for (bool gs : {true, false}) {
    o.gauss_seidel = gs;
    // Value iteration decreases to its fixed point from v = 1, and the game's operator is above
    // the plain one (d = 0 is a sample): every iterate is >= the plain fixed point.
    const auto v = solve_semi_lagrangian(Game<2>{{kA, kB}}, g, p, o, s);
    double below = 0.0, above = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      below = std::max(below, v0[i] - v[i]);
      above = std::max(above, v[i] - v0[i]);
    }
    INFO((gs ? "gauss_seidel" : "jacobi") << ": game below plain by " << below << ", above by "
                                          << above);
    CHECK(below <= 1e-12);
    CHECK(above > 0.1);  // the disturbance costs time
  }
}

TEST_CASE("game with b = 0 equals the model without disturbance in every scheme",
          "[hjb][sl][game]") {
  const Grid g = box(25, 2);
  struct Case {
    const char* name;
    ProblemKind kind;
    int order;
    bool gauss_seidel;
  };
  const Case cases[] = {
      {"minimum time, Gauss-Seidel", ProblemKind::kMinimumTime, 1, true},
      {"minimum time, Jacobi", ProblemKind::kMinimumTime, 1, false},
      {"discounted", ProblemKind::kDiscounted, 1, true},
      {"finite horizon", ProblemKind::kFiniteHorizon, 1, false},
      {"minimum time, order 2", ProblemKind::kMinimumTime, 2, true},
      {"discounted, order 2", ProblemKind::kDiscounted, 2, false},
  };
  for (const Case& c : cases) {
    Problem p = ball(2);
    p.kind = c.kind;
    p.q = {1.0, 1.0};
    p.r = {0.1, 0.2};
    p.q_terminal = {1.0, 0.5};
    p.horizon = 0.5;
    SolverOptions o = value_iteration(2, c.gauss_seidel);
    o.order = c.order;
    o.tolerance = 1e-7;  // both take the same sweeps: their values agree to rounding
    SolverOptions o0 = o;
    o0.disturbance_samples.clear();
    SolveSummary s, s0;
    const auto v = solve_semi_lagrangian(Game<2>{{kA, 0.0}}, g, p, o, s);
    const auto v0 = solve_semi_lagrangian(Plain<2>{{kA, 0.0}}, g, p, o0, s0);
    INFO(c.name << ": sweeps " << s.iterations << " / " << s0.iterations);
    CHECK(max_difference(v, v0) <= 1e-12);
    CHECK(s.disturbances == 9);
    CHECK(s0.disturbances == 0);
    CHECK(s.node_control_updates == Approx(9.0 * s0.node_control_updates));
  }
}

TEST_CASE("game: per-node feet give the foot table's (order 1) and displacements' (order 2)",
          "[hjb][sl][game]") {
  const Grid g = box(31, 2);
  for (int order : {1, 2}) {
    SolverOptions o = value_iteration(2, false);
    o.order = order;
    o.tolerance = 1e-9;
    SolveSummary s, s0;
    const auto v = solve_semi_lagrangian(Game<2>{{kA, kB}}, g, ball(2), o, s);
    o.gauss_seidel = order == 1;  // order 1 falls back to Jacobi without the table
    const auto w = solve_semi_lagrangian(GameNoTable<2>{{{kA, kB}}}, g, ball(2), o, s0);
    INFO("order " << order << ": sweeps " << s.iterations << " / " << s0.iterations);
    CHECK(s0.sweeps == "jacobi");
    CHECK(max_difference(v, w) <= 1e-10);
  }
}

TEST_CASE("game: min over controls of the max over disturbances, not max-min", "[hjb][sl][game]") {
  const Grid g({{"x", -1.0, 1.0, 41, false, "m"}});
  Problem p;
  p.target_center = {0.0};
  p.target_radius = 0.21;
  SolverOptions o = value_iteration(1);
  o.control_samples = {2};  // u = -1, 1: d = -sign(u) x sign(x) always pushes away
  o.disturbance_samples = {2};
  SolveSummary s;
  const auto v = solve_semi_lagrangian(Product{}, g, p, o, s);
  std::array<double, 1> x;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    INFO("x = " << x[0]);
    CHECK(v[i] == (std::abs(x[0]) <= 0.21 ? 0.0 : 1.0));  // Kruzkov 1: never reached
  }
  // The stored policy is the argmin control: in 1-D x' = u + d it heads for the target.
  const Grid g1({{"x", -2.0, 2.0, 41, false, "m"}});
  detail::SlSolver<Game<1>> solver(Game<1>{{kA, kB}}, g1, ball(1), value_iteration(1));
  std::vector<double> w = solver.initial_values(), next(w.size());
  for (int k = 0; k < 2000; ++k) {
    solver.sweep(w, next, nullptr);
    w.swap(next);
  }
  std::vector<int> policy(w.size());
  solver.sweep(w, next, &policy);
  for (std::size_t i = 0; i < g1.size(); ++i) {
    g1.node_coordinates(i, x);
    INFO("x = " << x[0]);
    if (x[0] > kR) CHECK(policy[i] == 0);             // u = -a
    if (x[0] < -kR) CHECK(policy[i] == 2);            // u = +a
    if (std::abs(x[0]) <= kR) CHECK(policy[i] == -1);  // target
  }
}

TEST_CASE("game: 1 and 2 threads give identical values", "[hjb][sl][game]") {
  const Grid g = box(25, 2);
  for (int order : {1, 2})
    for (bool gs : {true, false}) {
      SolverOptions o = value_iteration(2, gs);
      o.order = order;
      o.tolerance = 1e-7;
      SolveSummary s;
      omp_set_num_threads(1);
      const auto v1 = solve_semi_lagrangian(Game<2>{{kA, kB}}, g, ball(2), o, s);
      omp_set_num_threads(2);
      const auto v2 = solve_semi_lagrangian(Game<2>{{kA, kB}}, g, ball(2), o, s);
      INFO("order " << order << (gs ? ", gauss_seidel" : ", jacobi"));
      CHECK(v1 == v2);
    }
}

TEST_CASE("game refusals: policy iteration, sample counts, disturbances on a plain model",
          "[hjb][sl][game]") {
  const Grid g = box(11, 2);
  SolveSummary s;
  SolverOptions o = value_iteration(2);
  o.scheme = Scheme::kPolicyIteration;
  CHECK_THROWS_WITH(solve_semi_lagrangian(Game<2>{{kA, kB}}, g, ball(2), o, s),
                    Contains("policy iteration: model additive_game is a game (2 disturbances)") &&
                        Contains("use scheme = value_iteration"));
  Problem horizon = ball(2);
  horizon.kind = ProblemKind::kFiniteHorizon;  // the backward march ignores the scheme
  CHECK_NOTHROW(solve_semi_lagrangian(Game<2>{{kA, kB}}, g, horizon, o, s));
  o = value_iteration(2);
  o.disturbance_samples = {3};
  CHECK_THROWS_WITH(solve_semi_lagrangian(Game<2>{{kA, kB}}, g, ball(2), o, s),
                    "disturbance_samples has 1 entries, expected 2 for model additive_game");
  o.disturbance_samples = {3, 0};
  CHECK_THROWS_WITH(solve_semi_lagrangian(Game<2>{{kA, kB}}, g, ball(2), o, s),
                    "disturbance_samples[1] is 0: expected >= 1");
  o.disturbance_samples = {3, 3};
  CHECK_THROWS_WITH(solve_semi_lagrangian(Plain<2>{{kA, 0.0}}, g, ball(2), o, s),
                    "disturbance_samples given for model plain, which has no disturbance");
  SerialSlabComm comm;  // --decompose: the slab solver has no inner max
  o.gauss_seidel = false;
  CHECK_THROWS_WITH(solve_semi_lagrangian_slab(Game<2>{{kA, kB}}, g, ball(2), o, comm, s),
                    Contains("--decompose: model additive_game is a game"));
}

TEST_CASE("spec: solver_options.disturbance_samples for a model without disturbance",
          "[hjb][sl][game][spec_refusal]") {
  const std::string spec = R"(
[model]
name = "integrator2d"
[grid]
axes = [ { name = "x", lo = -1.0, hi = 1.0, n = 11 }, { name = "y", lo = -1.0, hi = 1.0, n = 11 } ]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.25 }
[solver_options]
controls = [2, 8]
disturbance_samples = [3, 3]
)";
  CHECK_THROWS_WITH(
      plan_build(spec, "s.toml"),
      Contains("s.toml: field 'solver_options.disturbance_samples': found [ 3, 3 ]") &&
          Contains("expected nothing: model integrator2d has no disturbance"));
}
