// hjb::levelset::Custom: a hand-written CompiledModel (what the expression compiler produces) flown
// by the level-set solver gives the built-in models' numbers, a game's closed form with its
// observed order, and the spec's `model = "custom"` end to end.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "../../hjb/src/levelset/build_entry.hpp"
#include "hjtab/error.hpp"
#include "hjtab/hjb/distributed/levelset_slab.hpp"
#include "hjtab/hjb/levelset/custom_model.hpp"
#include "hjtab/hjb/levelset/models.hpp"
#include "hjtab/hjb/levelset/solver.hpp"
#include "hjtab/hjb/levelset/spec.hpp"

using namespace hjtab;
using namespace hjtab::hjb::levelset;
using hjb::CompiledModel;
using hjb::CustomBox;

namespace {

CompiledModel air3d_model(double a_max = 1.0, double b_max = 1.0) {
  CompiledModel m;
  m.info.states = {{"x", "", -6, 20}, {"y", "", -10, 10}, {"psi", "rad", 0, 2 * M_PI}};
  m.info.controls = {{"b", "", -b_max, b_max}};
  m.info.disturbances = {{"a", "", -a_max, a_max}};
  m.info.parameter_names = {"v_a", "v_b"};
  m.info.parameter_values = {5.0, 5.0};
  m.info.dynamics = {"-v_a + v_b*cos(psi) + a*y", "v_b*sin(psi) - a*x", "b - a"};
  m.info.translation = {false, false, false};
  m.info.affine_in_u = m.info.affine_in_d = true;
  m.f = [](const double* x, const double* u, const double* d, const double* p, double* dx) {
    dx[0] = -p[0] + p[1] * std::cos(x[2]) + d[0] * x[1];
    dx[1] = p[1] * std::sin(x[2]) - d[0] * x[0];
    dx[2] = u[0] - d[0];
  };
  return m;
}

CompiledModel unicycle_model(double v_min, double v_max, double w_max) {
  CompiledModel m;
  m.info.states = {{"x", "", 0, 0}, {"y", "", 0, 0}, {"th", "rad", 0, 0}};
  m.info.controls = {{"v", "", v_min, v_max}, {"omega", "", -w_max, w_max}};
  m.info.dynamics = {"v*cos(th)", "v*sin(th)", "omega"};
  m.info.translation = {true, true, false};
  m.info.affine_in_u = m.info.affine_in_d = true;
  m.f = [](const double* x, const double* u, const double*, const double*, double* dx) {
    dx[0] = u[0] * std::cos(x[2]);
    dx[1] = u[0] * std::sin(x[2]);
    dx[2] = u[1];
  };
  return m;
}

// Dubins: speed a parameter, the turn rate the one control.
CompiledModel dubins_model(double v, double w_max) {
  CompiledModel m;
  m.info.states = {{"x", "", 0, 0}, {"y", "", 0, 0}, {"th", "rad", 0, 0}};
  m.info.controls = {{"omega", "", -w_max, w_max}};
  m.info.parameter_names = {"v"};
  m.info.parameter_values = {v};
  m.info.translation = {true, true, false};
  m.info.affine_in_u = m.info.affine_in_d = true;
  m.f = [](const double* x, const double* u, const double*, const double* p, double* dx) {
    dx[0] = p[0] * std::cos(x[2]);
    dx[1] = p[0] * std::sin(x[2]);
    dx[2] = u[0];
  };
  return m;
}

// The game x' = u + d (|u| <= a, |d| <= b) on the x axis of an (x, y) grid; y' = 0, a
// translation axis on which nothing moves. `affine` false flies the sampled kernel.
CompiledModel game_model(double a, double b, bool affine = true) {
  CompiledModel m;
  m.info.states = {{"x", "", 0, 0}, {"y", "", 0, 0}};
  m.info.controls = {{"u", "", -a, a}};
  m.info.disturbances = {{"d", "", -b, b}};
  m.info.translation = {false, true};
  m.info.affine_in_u = m.info.affine_in_d = affine;
  m.f = [](const double*, const double* u, const double* d, const double*, double* dx) {
    dx[0] = u[0] + d[0];
    dx[1] = 0.0;
  };
  return m;
}

// The built-in Air3D kernel with one product regrouped as a table model sums it: p_y (v_b sin psi)
// where the built-in has (p_y v_b) sin psi. A one-ulp change of H (the custom kernel's H differs
// from the built-in's by at most a few ulps: the products' grouping, and FMA contraction, which
// differs between the table build and the built-in's AVX-512 loop) that WENO5's weights amplify
// over 392 steps to ~1e-10; first order stays at 1e-14. The WENO5 test bounds the custom
// model's distance to the built-in by what this regrouping alone gives.
struct Air3DTableOrder : Air3D {
  template <class R>
  struct Kernel : Air3D::Kernel<R> {
    R hamiltonian(const R* x, const std::size_t* idx, const R* p) const {
      const R c = this->h.c[idx[2]], s = this->h.s[idx[2]];
      const R sigma = p[0] * x[1] - p[1] * x[0] - p[2];
      return p[0] * (-this->v_a + this->v_b * c) + p[1] * (this->v_b * s) +
             this->sign * this->b_max * std::abs(p[2]) - this->sign * this->a_max * std::abs(sigma);
    }
  };
  template <class R>
  Kernel<R> kernel(const Grid& g) const {
    return {Air3D::kernel<R>(g)};
  }
};

LevelSetProblem air3d_problem() {
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -6, 20, 51, false, ""}, Axis{"y", -10, 10, 40, false, ""},
                    Axis{"psi", 0, 2 * M_PI, 50, true, "rad"}});
  std::vector<double> x(3);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 5.0);
  }
  return prob;
}

LevelSetProblem car_problem(std::size_t n, std::size_t nth) {
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -3, 3, n, false, ""}, Axis{"y", -3, 3, n, false, ""},
                    Axis{"th", -M_PI, M_PI, nth, true, "rad"}});
  std::vector<double> x(3);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0] - 0.5, x[1]) - 1.0);
  }
  return prob;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

LevelSetOptions air3d_options(Scheme s, Integrator i, Dissipation d) {
  LevelSetOptions opt;
  opt.scheme = s;
  opt.integrator = i;
  opt.dissipation = d;
  opt.final_time = 2.8;
  for (int k = 1; k <= 8; ++k) opt.output_times.push_back(0.35 * k);
  opt.output_times.back() = 2.8;
  opt.threads = 1;
  return opt;
}

}  // namespace

TEST_CASE("custom air3D equals the built-in (first order, every dissipation)",
          "[hjb][levelset][custom]") {
  const LevelSetProblem prob = air3d_problem();
  const Custom c = make_custom(air3d_model(), ControlMode::kMin);
  for (Dissipation d : {Dissipation::kGlobal, Dissipation::kLocal, Dissipation::kGlobalMax}) {
    const LevelSetOptions opt = air3d_options(Scheme::kUpwind1, Integrator::kEuler, d);
    const LevelSetResult b = solve_levelset(Air3D{}, prob, opt);
    const LevelSetResult r = solve_levelset(c, prob, opt);
    CHECK(r.summary.model == "custom");
    CHECK(r.summary.steps == b.summary.steps);
    for (std::size_t k = 0; k < 3; ++k) CHECK(r.summary.alpha[k] == Approx(b.summary.alpha[k]).epsilon(1e-14));
    for (std::size_t t = 0; t < r.values.size(); ++t) CHECK(max_diff(r.values[t], b.values[t]) <= 1e-12);
    std::printf("custom air3d upwind1/euler %s: max |V - V_builtin| = %.3g\n",
                std::string(to_string(d)).c_str(), max_diff(r.values.back(), b.values.back()));
  }
}

TEST_CASE("custom air3D, WENO5 / TVD-RK3: the built-in's and ToolboxLS's numbers",
          "[hjb][levelset][custom][slow]") {
  const LevelSetProblem prob = air3d_problem();
  const LevelSetOptions opt = air3d_options(Scheme::kWeno5, Integrator::kRk3, Dissipation::kGlobal);
  const LevelSetResult b = solve_levelset(Air3D{}, prob, opt);
  const LevelSetResult o = solve_levelset(Air3DTableOrder{}, prob, opt);
  const LevelSetResult r = solve_levelset(make_custom(air3d_model(), ControlMode::kMin), prob, opt);
  CHECK(r.summary.min_value == Approx(-4.817860).margin(1e-4));
  CHECK(std::abs(static_cast<double>(r.summary.negative_nodes) - 26460.0) <= 5.0);
  CHECK(r.summary.steps == 392);
  CHECK(r.summary.negative_nodes == b.summary.negative_nodes);
  CHECK(r.summary.min_value == Approx(b.summary.min_value).margin(1e-12));
  const double diff = max_diff(r.values.back(), o.values.back());
  const double regroup = max_diff(o.values.back(), b.values.back());
  const double builtin = max_diff(r.values.back(), b.values.back());
  CHECK(regroup > 0);  // the sensitivity is real, not a copy of the built-in
  CHECK(builtin <= 5 * regroup + 1e-12);
  CHECK(builtin <= 1e-9);
  CHECK(diff <= 1e-9);
  std::printf("custom air3d weno5/rk3: min %.6f negative %zu steps %zu, max |V - V_builtin| = %.3g, "
              "|V - V_regrouped| = %.3g, |V_regrouped - V_builtin| = %.3g; "
              "%.2f vs %.2f M node-steps/s (built-in)\n",
              r.summary.min_value, r.summary.negative_nodes, r.summary.steps, builtin, diff, regroup,
              r.summary.node_steps_per_second * 1e-6, b.summary.node_steps_per_second * 1e-6);
  // float: the same sets up to round-off, as the built-in's float solve.
  LevelSetOptions f = opt;
  f.precision = Precision::kFloat;
  const LevelSetResult rf = solve_levelset(make_custom(air3d_model(), ControlMode::kMin), prob, f);
  CHECK(std::abs(static_cast<double>(rf.summary.negative_nodes) - 26460.0) <= 20.0);
}

TEST_CASE("custom Dubins and unicycle equal the built-ins", "[hjb][levelset][custom]") {
  const LevelSetProblem prob = car_problem(31, 24);
  LevelSetOptions opt;
  opt.scheme = Scheme::kWeno5;
  opt.integrator = Integrator::kRk3;
  opt.final_time = 1.0;
  opt.threads = 1;
  for (ControlMode mode : {ControlMode::kMin, ControlMode::kMax}) {
    for (Dissipation d : {Dissipation::kGlobal, Dissipation::kLocalLocal}) {
      opt.dissipation = d;
      const LevelSetResult b = solve_levelset(Dubins{1.0, 1.5, mode}, prob, opt);
      const LevelSetResult r = solve_levelset(make_custom(dubins_model(1.0, 1.5), mode), prob, opt);
      CHECK(r.summary.steps == b.summary.steps);
      CHECK(max_diff(r.values.back(), b.values.back()) <= 1e-12);
      // The unicycle's bound depends on the costate: the costate kernel matches the built-in.
      CustomLevelSetOptions co;
      co.alpha = CustomAlpha::kCostate;
      const LevelSetResult bu = solve_levelset(Unicycle{0.2, 1.0, 1.0, mode}, prob, opt);
      const LevelSetResult ru =
          solve_levelset(make_custom(unicycle_model(0.2, 1.0, 1.0), mode, co), prob, opt);
      CHECK(ru.summary.steps == bu.summary.steps);
      const double du = max_diff(ru.values.back(), bu.values.back());
      CHECK(du <= 1e-12);
      // kAuto sees the sum v cos(th) = centre + column and picks the costate kernel too.
      co.alpha = CustomAlpha::kAuto;
      const LevelSetResult ra =
          solve_levelset(make_custom(unicycle_model(0.2, 1.0, 1.0), mode, co), prob, opt);
      CHECK(ra.values.back() == ru.values.back());
      std::printf("custom dubins/unicycle %s %s: max diff %.3g / %.3g\n",
                  mode == ControlMode::kMin ? "reach" : "avoid", std::string(to_string(d)).c_str(),
                  max_diff(r.values.back(), b.values.back()), du);
    }
  }
  // The state bound (the default) dissipates more than the costate one under LLLF: both are
  // valid Lax-Friedrichs bounds, the solutions agree to the scheme's error, not to the bit.
  opt.dissipation = Dissipation::kLocalLocal;
  const LevelSetResult bu = solve_levelset(Unicycle{0.2, 1.0, 1.0, ControlMode::kMin}, prob, opt);
  const LevelSetResult rs =
      solve_levelset(make_custom(unicycle_model(0.2, 1.0, 1.0), ControlMode::kMin), prob, opt);
  const double ds = max_diff(rs.values.back(), bu.values.back());
  CHECK(ds > 1e-9);
  CHECK(ds < 0.05);
  // Optimal controls at a point from the costate: the vertices of the boxes.
  const Custom u = make_custom(unicycle_model(0.2, 1.0, 1.0), ControlMode::kMin);
  const double x[3] = {1.0, 0.0, 0.3}, p[3] = {0.5, -0.2, -0.7};
  const std::vector<double> cu = u.optimal_control(x, p);
  const std::vector<double> bu_ctrl = Unicycle{0.2, 1.0, 1.0, ControlMode::kMin}.optimal_control(x, p);
  REQUIRE(cu.size() == 2);
  CHECK(cu[0] == bu_ctrl[0]);
  CHECK(cu[1] == bu_ctrl[1]);
  const Custom a = make_custom(air3d_model(), ControlMode::kMin);
  const double xa[3] = {8.0, 1.0, 3.0}, pa[3] = {0.3, 0.4, -0.2};
  CHECK(a.optimal_control(xa, pa) == Air3D{}.optimal_control(xa, pa));
  CHECK(a.optimal_disturbance(xa, pa) == Air3D{}.optimal_disturbance(xa, pa));
}

// x' = u + d, |u| <= a, |d| <= b < a, target |x| <= r: the pursuer closes at a - b whatever d
// does, so V(x, t) = max(|x| - (a - b) t, 0) - r (the BRT is |x| <= r + (a - b) t) and the
// time to reach T = (|x| - r) / (a - b). On three grids: the zero level of V at the final time
// (interpolated between nodes), the time to reach, and V itself (max and mean error; V has a
// kink at |x| = (a - b) t, which bounds the max-norm order below 1).
struct GameErrors {
  double zero = 0, ttr = 0, vmax = 0, vmean = 0;
};

TEST_CASE("custom game x' = u + d: closed form, observed order, avoid mode",
          "[hjb][levelset][custom]") {
  const double a = 1.0, b = 0.4, r = 0.5, T = 1.0;
  auto solve = [&](std::size_t n, ControlMode mode, double ua, double db, bool affine,
                   LevelSetResult* out) {
    LevelSetProblem prob;
    prob.grid = Grid({Axis{"x", -3, 3, n, false, ""}, Axis{"y", -1, 1, 5, false, ""}});
    std::vector<double> x(2);
    for (std::size_t f = 0; f < prob.grid.size(); ++f) {
      prob.grid.node_coordinates(f, x);
      prob.target.push_back(std::abs(x[0]) - r);
    }
    LevelSetOptions opt;
    opt.final_time = T;
    opt.time_to_reach = true;
    opt.threads = 1;
    CustomLevelSetOptions co;
    co.samples_per_axis = 3;
    *out = solve_levelset(make_custom(game_model(ua, db, affine), mode, co), prob, opt);
    GameErrors e;
    const double c = std::abs(ua - db), w = c * T;
    const std::vector<double>& v = out->values.back();
    for (std::size_t f = 0; f < prob.grid.size(); ++f) {
      prob.grid.node_coordinates(f, x);
      const double exact = std::max(std::abs(x[0]) - w, 0.0) - r;
      e.vmax = std::max(e.vmax, std::abs(v[f] - exact));
      e.vmean += std::abs(v[f] - exact) / static_cast<double>(prob.grid.size());
      const double t = (std::abs(x[0]) - r) / c;
      if (t > 0.05 && t < T - 0.05) e.ttr = std::max(e.ttr, std::abs(out->time_to_reach[f] - t));
    }
    // The zero level on the row y = 0, x > 0: the first sign change of V.
    const std::size_t row = 2, ny = 5;
    for (std::size_t i = n / 2; i + 1 < n; ++i) {
      const double v0 = v[i * ny + row], v1 = v[(i + 1) * ny + row];
      if (v0 < 0 && v1 >= 0) {
        const double x0 = prob.grid.axis(0).coordinate(i), h = prob.grid.axis(0).spacing();
        e.zero = std::abs(x0 + h * v0 / (v0 - v1) - (r + w));
        break;
      }
    }
    return e;
  };
  LevelSetResult res;
  std::vector<GameErrors> e;
  const std::size_t grids[] = {61, 121, 241};
  for (std::size_t n : grids) e.push_back(solve(n, ControlMode::kMin, a, b, true, &res));
  auto order = [&](double GameErrors::*m, std::size_t k) {
    return std::log2(e[k - 1].*m / e[k].*m) / std::log2(static_cast<double>(grids[k] - 1) /
                                                      static_cast<double>(grids[k - 1] - 1));
  };
  for (std::size_t k = 0; k < e.size(); ++k) {
    std::printf("game reach n=%zu: zero level %.3e, T %.3e, max |V - V*| %.3e, mean %.3e",
                grids[k], e[k].zero, e[k].ttr, e[k].vmax, e[k].vmean);
    if (k)
      std::printf("; orders %.2f %.2f %.2f %.2f", order(&GameErrors::zero, k),
                  order(&GameErrors::ttr, k), order(&GameErrors::vmax, k),
                  order(&GameErrors::vmean, k));
    std::printf("\n");
  }
  CHECK(e.back().zero < 1e-6);
  CHECK(e.back().ttr < 1e-6);
  CHECK(e.back().vmax < 0.03);
  for (std::size_t k = 1; k < e.size(); ++k) {
    CHECK(order(&GameErrors::ttr, k) > 1.5);
    CHECK(order(&GameErrors::vmax, k) > 0.6);
    CHECK(order(&GameErrors::vmean, k) > 1.0);
  }
  // The sampled kernel (the same dynamics declared non-affine, 3 samples a box: the ends are
  // among them) gives the same numbers to round-off.
  LevelSetResult sampled, affine;
  solve(121, ControlMode::kMin, a, b, true, &affine);
  solve(121, ControlMode::kMin, a, b, false, &sampled);
  CHECK(max_diff(sampled.values.back(), affine.values.back()) < 1e-12);
  CHECK(sampled.summary.steps == affine.summary.steps);
  // Over the memory bound the sampled Hamiltonian calls f (the same numbers, slower).
  {
    LevelSetProblem prob;
    prob.grid = Grid({Axis{"x", -3, 3, 61, false, ""}, Axis{"y", -1, 1, 5, false, ""}});
    std::vector<double> x(2);
    for (std::size_t f = 0; f < prob.grid.size(); ++f) {
      prob.grid.node_coordinates(f, x);
      prob.target.push_back(std::abs(x[0]) - r);
    }
    LevelSetOptions opt;
    opt.final_time = 0.3;
    opt.threads = 1;
    CustomLevelSetOptions co;
    co.samples_per_axis = 3;
    const LevelSetResult stored =
        solve_levelset(make_custom(game_model(a, b, false), ControlMode::kMin, co), prob, opt);
    co.table_memory_bytes = 0;
    const LevelSetResult called =
        solve_levelset(make_custom(game_model(a, b, false), ControlMode::kMin, co), prob, opt);
    CHECK(max_diff(stored.values.back(), called.values.back()) == 0.0);
  }
  // Avoid (the control maximises): with a > b it escapes, the tube stays the target; with the
  // disturbance stronger (b' = 1.6 > a) the target grows at b' - a as a reach set does at a - b.
  solve(121, ControlMode::kMax, a, b, true, &res);
  std::size_t target_nodes = 0;
  std::vector<double> x(2);
  for (std::size_t f = 0; f < res.grid.size(); ++f) {
    res.grid.node_coordinates(f, x);
    target_nodes += std::abs(x[0]) - r < 0;
  }
  CHECK(res.summary.negative_nodes == target_nodes);
  const GameErrors eb = solve(121, ControlMode::kMax, a, a + 0.6, true, &res);
  std::printf("game avoid, d stronger (n=121): zero level %.3e, T %.3e, max |V - V*| %.3e\n",
              eb.zero, eb.ttr, eb.vmax);
  CHECK(eb.zero < 1e-4);
  CHECK(eb.ttr < 1e-4);
  CHECK(res.summary.negative_nodes > target_nodes);
}

TEST_CASE("custom model through the slab engine (one rank)", "[hjb][levelset][custom]") {
  LevelSetProblem prob = car_problem(15, 10);
  LevelSetOptions opt;
  opt.final_time = 0.5;
  opt.dissipation = Dissipation::kLocal;
  const Custom c = make_custom(unicycle_model(0.2, 1.0, 1.0), ControlMode::kMin);
  const LevelSetResult a = solve_levelset(c, prob, opt);
  hjb::SerialSlabComm comm;
  hjb::SlabLayout layout;
  const LevelSetResult b = solve_levelset_slab(c, prob, opt, comm, &layout);
  CHECK(layout.halo == 3);
  REQUIRE(b.values.size() == 1);
  CHECK(max_diff(a.values.back(), b.values[0]) <= 1e-12);
  CHECK(b.summary.model == "custom");
}

TEST_CASE("custom model refusals name the field", "[hjb][levelset][custom]") {
  CompiledModel m = game_model(1, 0.5);
  m.info.controls[0].lo = 2.0;
  CHECK_THROWS_WITH(make_custom(m, ControlMode::kMin),
                    Catch::Contains("controls[0] 'u'") && Catch::Contains("empty box"));
  m = game_model(1, 0.5);
  m.info.states.push_back({"z", "", 0, 0});
  m.info.states.insert(m.info.states.end(), 5, CustomBox{"w", "", 0, 0});
  CHECK_THROWS_WITH(make_custom(m, ControlMode::kMin), Catch::Contains("8 states"));
  // NaN at a node: the expression and the node.
  m = game_model(1, 0.5);
  m.info.dynamics = {"sqrt(x) + u + d", "0"};
  m.f = [](const double* x, const double* u, const double* d, const double*, double* dx) {
    dx[0] = std::sqrt(x[0]) + u[0] + d[0];
    dx[1] = 0;
  };
  m.info.translation = {false, false};
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -1, 1, 9, false, ""}, Axis{"y", -1, 1, 5, false, ""}});
  prob.target.assign(prob.grid.size(), 1.0);
  LevelSetOptions opt;
  CHECK_THROWS_WITH(solve_levelset(make_custom(m, ControlMode::kMin), prob, opt),
                    Catch::Contains("dynamics.x ('sqrt(x) + u + d') is NaN") &&
                        Catch::Contains("x = -1"));
  // A translation axis f does vary along.
  m = game_model(1, 0.5);
  m.f = [](const double* x, const double* u, const double* d, const double*, double* dx) {
    dx[0] = u[0] + d[0] + x[1];
    dx[1] = 0;
  };
  CHECK_THROWS_WITH(solve_levelset(make_custom(m, ControlMode::kMin), prob, opt),
                    Catch::Contains("state 'y' is marked a translation axis"));
  // The grid's axes are the states.
  prob.grid = Grid({Axis{"x", -1, 1, 9, false, ""}, Axis{"z", -1, 1, 5, false, ""}});
  CHECK_THROWS_WITH(solve_levelset(make_custom(game_model(1, 0.5), ControlMode::kMin), prob, opt),
                    Catch::Contains("grid axis 1 is 'z', the model's state 1 is 'y'"));
}

TEST_CASE("custom model through the [levelset] spec and the build entry's table",
          "[hjb][levelset][custom][spec]") {
  const char* text = R"(
[levelset]
model = "custom"
final_time = 0.5
threads = 1
[levelset.model_params]
mode = "min"
[[levelset.axes]]
name = "x"
lo = -3.0
hi = 3.0
n = 41
[[levelset.axes]]
name = "y"
lo = -3.0
hi = 3.0
n = 41
[[levelset.axes]]
name = "th"
lo = -3.141592653589793
hi = 3.141592653589793
n = 16
periodic = true
[levelset.target]
shape = "cylinder"
center = [0.0, 0.0, 0.0]
radius = 1.0
ignore = ["th"]
)";
  const toml::table root = toml::parse(text);
  const CompiledModel m = dubins_model(1.0, 1.0);
  const LevelSetSpec spec =
      parse_levelset_spec(*root["levelset"].as_table(), "car.toml", 0, 0, &m);
  REQUIRE(std::holds_alternative<Custom>(spec.model));
  const LevelSetResult r = run_levelset_spec(spec);
  LevelSetProblem prob = spec.problem;
  const LevelSetResult b = solve_levelset(Dubins{1.0, 1.0, ControlMode::kMin}, prob, spec.options);
  CHECK(max_diff(r.values.back(), b.values.back()) <= 1e-12);
  const Table t = hjb::detail::levelset_table(spec, r);
  const nlohmann::json meta = nlohmann::json::parse(t.metadata_json);
  CHECK(meta["model"] == "custom");
  CHECK(meta["solver"] == "levelset");
  CHECK(meta["steps"] == b.summary.steps);
  // Without the compiled [model] the section is refused, naming the field.
  CHECK_THROWS_WITH(parse_levelset_spec(*root["levelset"].as_table(), "car.toml"),
                    Catch::Contains("car.toml: field 'levelset.model'") &&
                        Catch::Contains("[model] table"));
  // Axes that are not the model's states.
  toml::table bad = *root["levelset"].as_table();
  bad["axes"].as_array()->get(2)->as_table()->insert_or_assign("name", "psi");
  CHECK_THROWS_WITH(parse_levelset_spec(bad, "car.toml", 0, 0, &m),
                    Catch::Contains("car.toml: field 'levelset.axes'") && Catch::Contains("'psi'"));
}
