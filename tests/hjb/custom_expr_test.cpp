// The custom-model expression language: parsing (precedence, errors with column and caret),
// dependencies, affinity, symbolic derivatives against finite differences, interval
// containment, and the derived K_f and K against the built-in models' analytic values.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "hjtab/error.hpp"
#include "hjtab/hjb/custom/analysis.hpp"
#include "hjtab/hjb/custom/expr.hpp"

using namespace hjtab::hjb::custom;
using Catch::Matchers::Contains;

namespace {

const Names kNames{{"x", "y", "psi"}, {"v", "omega"}, {"w"}, {"L"}};
const std::string kWhere = "spec.toml: field 'model.dynamics.x'";

double eval(const std::string& text, std::vector<double> x = {0.5, -0.25, 1.0},
            std::vector<double> u = {2.0, -1.0}, std::vector<double> d = {0.1},
            std::vector<double> p = {2.5}) {
  return evaluate(*parse(text, kNames, kWhere), x.data(), u.data(), d.data(), p.data());
}

std::vector<ExprPtr> trees(const Names& n, const std::vector<std::string>& f) {
  std::vector<ExprPtr> out;
  for (const auto& s : f) out.push_back(parse(s, n, kWhere));
  return out;
}

}  // namespace

TEST_CASE("custom expressions: precedence, functions and the conditional", "[hjb][custom]") {
  CHECK(eval("1 + 2*3") == 7.0);
  CHECK(eval("-2^2") == -4.0);          // -(2^2)
  CHECK(eval("2^3^2") == 512.0);        // right-associative
  CHECK(eval("2^-1") == 0.5);
  CHECK(eval("(1 + 2) * 3 - 4 / 8") == 8.5);
  CHECK(eval("v*cos(psi)") == 2.0 * std::cos(1.0));
  CHECK(eval("v/L*tan(omega)") == 2.0 / 2.5 * std::tan(-1.0));
  CHECK(eval("atan2(y, x) + hypot(x, y)") == std::atan2(-0.25, 0.5) + std::hypot(0.5, -0.25));
  CHECK(eval("min(x, y) + max(x, y) + abs(y) + sign(y) + sign(0)") == -0.25 + 0.5 + 0.25 - 1.0);
  CHECK(eval("exp(x) * log(v) + sqrt(v) + tanh(y) + pow(v, 0.5)") ==
        std::exp(0.5) * std::log(2.0) + std::sqrt(2.0) + std::tanh(-0.25) + std::pow(2.0, 0.5));
  CHECK(eval("if(x < 1, 10, 20)") == 10.0);
  CHECK(eval("if(x >= 1, 10, 20)") == 20.0);
  CHECK(eval("if(v == 2, 1, 0) + if(v != 2, 1, 0) + if(y <= -0.25, 100, 0) + if(w > 0, 1000, 0)") ==
        1101.0);
  CHECK(eval("pi") == std::numbers::pi);
  CHECK(eval("1.5e-1 + .5 + 2.") == 0.15 + 0.5 + 2.0);
  CHECK(eval("w") == 0.1);
}

TEST_CASE("custom expressions: syntax errors give the column and a caret", "[hjb][custom]") {
  CHECK_THROWS_WITH(parse("v*cos(psi +", kNames, kWhere),
                    "spec.toml: field 'model.dynamics.x': syntax error at column 12: expected a "
                    "number, a name or '(', found the end of the text\n  v*cos(psi +\n"
                    "             ^");
  CHECK_THROWS_WITH(parse("v*cos(psi", kNames, kWhere),
                    "spec.toml: field 'model.dynamics.x': syntax error at column 10: expected ')' "
                    "to close cos(...), found the end of the text\n  v*cos(psi\n           ^");
  CHECK_THROWS_WITH(parse("v * * x", kNames, kWhere),
                    Contains("syntax error at column 5: expected a number, a name or '(', found "
                             "'*'\n  v * * x\n      ^"));
  CHECK_THROWS_WITH(parse("x < 1", kNames, kWhere),
                    Contains("column 3: a comparison is allowed only as the first argument of if"));
  CHECK_THROWS_WITH(parse("atan2(x)", kNames, kWhere),
                    Contains("column 1: atan2(...) takes 2 arguments, found 1"));
  CHECK_THROWS_WITH(parse("2x", kNames, kWhere), Contains("column 2: a name right after the number"));
  CHECK_THROWS_WITH(parse("", kNames, kWhere), Contains("column 1: empty expression"));
  CHECK_THROWS_WITH(parse("1e999", kNames, kWhere), Contains("out of range of a double"));
  CHECK_THROWS_WITH(parse("if(x, 1, 2)", kNames, kWhere), Contains("expected a comparison"));
  CHECK_THROWS_WITH(parse("x )", kNames, kWhere), Contains("column 3: unexpected ')'"));
}

TEST_CASE("custom expressions: an unknown name lists the allowed ones", "[hjb][custom]") {
  CHECK_THROWS_WITH(parse("v*cos(theta)", kNames, kWhere),
                    "spec.toml: field 'model.dynamics.x': unknown name 'theta' at column 7; "
                    "allowed: states x, y, psi; controls v, omega; disturbances w; parameters L; "
                    "constant pi; functions if, sin, cos, tan, atan2, exp, log, sqrt, abs, min, "
                    "max, tanh, hypot, sign, pow\n  v*cos(theta)\n        ^");
  CHECK_THROWS_WITH(parse("cosh(x)", kNames, kWhere), Contains("unknown function 'cosh' at column 1"));
  CHECK_THROWS_WITH(parse("sin + 1", kNames, kWhere), Contains("'sin' needs its arguments"));
}

TEST_CASE("custom expressions: dependencies give the translation axes", "[hjb][custom]") {
  const auto f = trees(kNames, {"v*cos(psi)", "v*sin(psi)", "omega"});
  const Dependencies d = dependencies(f, 3, 2, 1);
  CHECK(d.states == std::vector<bool>{false, false, true});  // x, y translation axes
  CHECK(d.controls == std::vector<bool>{true, true});
  CHECK(d.disturbances == std::vector<bool>{false});
}

TEST_CASE("custom expressions: affinity in controls and disturbances", "[hjb][custom]") {
  auto affine = [](const std::vector<std::string>& f, VarKind k) {
    return affine_in(trees(kNames, f), k);
  };
  // Unicycle, Dubins with wind, air3d-like: affine in u and in d.
  CHECK(affine({"v*cos(psi)", "v*sin(psi)", "omega"}, VarKind::kControl));
  CHECK(affine({"L*cos(psi) + w", "L*sin(psi)", "omega"}, VarKind::kDisturbance));
  CHECK(affine({"-v + w*cos(x) + omega*y", "w*sin(x) - omega*x", "w - omega"}, VarKind::kControl));
  CHECK(affine({"-v + w*cos(x) + omega*y", "w*sin(x) - omega*x", "w - omega"}, VarKind::kDisturbance));
  CHECK(affine({"(x + v)/L - 2*(omega - v)", "if(x > 0, v, -v)", "v^1"}, VarKind::kControl));
  // Not affine: integrator2d's speed/heading, squares, products, functions and conditions of u.
  CHECK_FALSE(affine({"v*cos(omega)", "v*sin(omega)", "0"}, VarKind::kControl));
  CHECK_FALSE(affine({"v^2", "0", "0"}, VarKind::kControl));
  CHECK_FALSE(affine({"v*omega", "0", "0"}, VarKind::kControl));
  CHECK_FALSE(affine({"x/v", "0", "0"}, VarKind::kControl));
  CHECK_FALSE(affine({"abs(v)", "0", "0"}, VarKind::kControl));
  CHECK_FALSE(affine({"sign(v)", "0", "0"}, VarKind::kControl));
  CHECK_FALSE(affine({"if(v > 0, 1, 0)", "0", "0"}, VarKind::kControl));
  CHECK_FALSE(affine({"min(v, 1)", "0", "0"}, VarKind::kControl));
  CHECK_FALSE(affine({"x", "w*w", "0"}, VarKind::kDisturbance));
}

TEST_CASE("custom expressions: symbolic derivatives match finite differences", "[hjb][custom]") {
  const std::vector<std::string> exprs = {
      "v*cos(psi) + x*y", "x^3 - 2*y^2 + psi^-1", "exp(x)*sin(y) / (1 + psi^2)",
      "atan2(y, x) + hypot(x, psi)", "sqrt(x + 2) * log(psi + 3) + tanh(y)", "tan(x) - abs(y)",
      "min(x, y) + max(x*y, psi)", "if(x < y, x^2, y*psi)", "pow(psi + 2, x) + pow(x + 2, 1.5)",
      "-(x - y) / (psi + 4)"};
  const std::vector<double> x = {0.3, -0.7, 1.1}, u = {2.0, -1.0}, d = {0.1}, p = {2.5};
  for (const auto& s : exprs) {
    const ExprPtr e = parse(s, kNames, kWhere);
    for (int j = 0; j < 3; ++j) {
      const ExprPtr de = derivative(e, VarKind::kState, j);
      const double h = 1e-6;
      std::vector<double> xp = x, xm = x;
      xp[j] += h, xm[j] -= h;
      const double fd = (evaluate(*e, xp.data(), u.data(), d.data(), p.data()) -
                         evaluate(*e, xm.data(), u.data(), d.data(), p.data())) / (2 * h);
      const double sym = evaluate(*de, x.data(), u.data(), d.data(), p.data());
      INFO(s << " d/dx" << j);
      CHECK(sym == Approx(fd).epsilon(1e-6).margin(1e-7));
    }
  }
}

TEST_CASE("custom expressions: intervals contain every point value", "[hjb][custom]") {
  const std::vector<std::string> exprs = {
      "v*cos(psi) + x*y", "x^3 - 2*y^2 + x*x", "exp(x)*sin(y) / (3 + psi)",
      "atan2(y, x) + hypot(x, psi)", "sqrt(x + 2) * log(psi + 3) + tanh(y)", "tan(x/2) - abs(y)",
      "min(x, y) + max(x*y, psi)", "if(x < y, x^2, y*psi)", "pow(psi + 2.5, x) + sign(y) * v",
      "cos(3*psi) - sin(omega*psi) + w"};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (const auto& s : exprs) {
    const ExprPtr e = parse(s, kNames, kWhere);
    for (int trial = 0; trial < 200; ++trial) {
      Interval bx[3], bu[2], bd[1];
      auto box = [&](Interval& b) {
        const double a = -2 + 4 * U(rng), w = 2 * U(rng) * U(rng);
        b = {a, a + w};
      };
      for (auto& b : bx) box(b);
      for (auto& b : bu) box(b);
      box(bd[0]);
      const double p[1] = {2.5};
      const Interval r = evaluate(*e, bx, bu, bd, p);
      for (int k = 0; k < 20; ++k) {
        double x[3], u[2], d[1];
        auto pick = [&](const Interval& b) { return b.lo + (b.hi - b.lo) * U(rng); };
        for (int i = 0; i < 3; ++i) x[i] = pick(bx[i]);
        for (int i = 0; i < 2; ++i) u[i] = pick(bu[i]);
        d[0] = pick(bd[0]);
        const double v = evaluate(*e, x, u, d, p);
        if (!std::isfinite(v)) continue;
        INFO(s << " at x = " << x[0] << ", " << x[1] << ", " << x[2]);
        CHECK(r.lo <= v);
        CHECK(v <= r.hi);
      }
    }
  }
}

namespace {

Bounds bounds_of(const Names& n, const std::vector<std::string>& f, std::vector<Interval> x,
                 std::vector<Interval> u, std::vector<double> p = {}) {
  return derive_bounds(bound_problem(trees(n, f), std::move(x), std::move(u), {}, std::move(p)));
}

void check_ratio(double derived, double analytic) {
  INFO("derived " << derived << ", analytic " << analytic);
  if (analytic == 0.0) {
    CHECK(derived == 0.0);
    return;
  }
  CHECK(derived >= analytic);
  CHECK(derived <= 1.5 * analytic);
}

constexpr double kPi = std::numbers::pi;

}  // namespace

TEST_CASE("custom expressions: derived K_f and K against the built-ins", "[hjb][custom]") {
  const Names uni{{"x", "y", "psi"}, {"v", "omega"}, {}, {}};
  const Interval heading{-kPi, kPi};
  {  // unicycle: K_f = max|v|, K = hypot(vmax, wmax)
    const Bounds b = bounds_of(uni, {"v*cos(psi)", "v*sin(psi)", "omega"},
                               {{0, 4}, {0, 10}, heading}, {{0.0, 1.0}, {-1.0, 1.0}});
    WARN("unicycle K_f " << b.lipschitz << " (analytic 1), K " << b.speed << " (analytic "
                         << std::hypot(1.0, 1.0) << ")");
    check_ratio(b.lipschitz, 1.0);
    check_ratio(b.speed, std::hypot(1.0, 1.0));
  }
  {  // unicycle with reverse: vmin = -0.5, vmax = 2, wmax = 0.5
    const Bounds b = bounds_of(uni, {"v*cos(psi)", "v*sin(psi)", "omega"},
                               {{0, 4}, {0, 10}, heading}, {{-0.5, 2.0}, {-0.5, 0.5}});
    check_ratio(b.lipschitz, 2.0);
    check_ratio(b.speed, std::hypot(2.0, 0.5));
  }
  {  // dubins v = 1.5 (a parameter), wmax = 1
    const Names n{{"x", "y", "psi"}, {"omega"}, {}, {"V"}};
    const Bounds b = bounds_of(n, {"V*cos(psi)", "V*sin(psi)", "omega"},
                               {{-1, 1}, {-1, 1}, heading}, {{-1.0, 1.0}}, {1.5});
    WARN("dubins K_f " << b.lipschitz << " (analytic 1.5), K " << b.speed << " (analytic "
                       << std::hypot(1.5, 1.0) << ")");
    check_ratio(b.lipschitz, 1.5);
    check_ratio(b.speed, std::hypot(1.5, 1.0));
  }
  {  // double integrator, |v| <= 2 on the grid, umax = 1: K_f = 1, K = hypot(2, 1)
    const Names n{{"p", "v"}, {"a"}, {}, {}};
    const Bounds b = bounds_of(n, {"v", "a"}, {{-1, 1}, {-2, 2}}, {{-1.0, 1.0}});
    WARN("double integrator K_f " << b.lipschitz << " (analytic 1), K " << b.speed
                                  << " (analytic " << std::hypot(2.0, 1.0) << ")");
    check_ratio(b.lipschitz, 1.0);
    check_ratio(b.speed, std::hypot(2.0, 1.0));
  }
  {  // integrator2d with a current (0.3, -0.2), vmax = 1: K_f = 0, K = vmax + |w|
    const Names n{{"x", "y"}, {"speed", "heading"}, {}, {"wx", "wy"}};
    const Bounds b = bounds_of(n, {"speed*cos(heading) + wx", "speed*sin(heading) + wy"},
                               {{-1, 1}, {-1, 1}}, {{0.0, 1.0}, {-kPi, kPi}}, {0.3, -0.2});
    WARN("integrator2d K_f " << b.lipschitz << " (analytic 0), K " << b.speed << " (analytic "
                             << 1.0 + std::hypot(0.3, -0.2) << ")");
    check_ratio(b.lipschitz, 0.0);
    check_ratio(b.speed, 1.0 + std::hypot(0.3, -0.2));
  }
  {  // a state-dependent Jacobian: f = (sin(x) y, -y): ||J|| <= sup over the box, found tight
    const Names n{{"x", "y"}, {"u"}, {}, {}};
    const Bounds b = bounds_of(n, {"sin(x)*y", "-y + u"}, {{0, 1}, {0, 2}}, {{-1.0, 1.0}});
    CHECK(b.lipschitz >= b.lipschitz_lower);
    CHECK(b.lipschitz <= 1.05 * b.lipschitz_lower);
    CHECK(b.speed >= std::hypot(2 * std::sin(1.0), 3.0) * (1 - 1e-12));
    CHECK(b.speed <= 1.05 * std::hypot(2 * std::sin(1.0), 3.0));
  }
}
