// Semi-Lagrangian solver against closed forms: minimum time to a disk (order of convergence),
// Zermelo with a current, discounted LQ (Riccati), finite horizon; VI vs PI; thread independence.
#include <omp.h>

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"

using namespace hjtab;
using namespace hjtab::hjb;
using Catch::Detail::Approx;

namespace {

Grid square(std::size_t n, double half) {
  return Grid({{"x", -half, half, n, false, "m"}, {"y", -half, half, n, false, "m"}});
}

// L-inf error of the minimum time to a disk of radius r about the origin (vmax = 1).
double disk_error(std::size_t n, Scheme scheme, FootScheme foot, std::size_t* sweeps = nullptr) {
  const Grid g = square(n, 1.0);
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.25;
  SolverOptions o;
  o.scheme = scheme;
  o.foot = foot;
  o.control_samples = {2, 64};  // speeds 0 and vmax, 64 headings
  o.tolerance = 1e-10;
  SolveSummary s;
  const auto v = solve_semi_lagrangian(Integrator2{.vmax = 1.0}, g, p, o, s);
  if (sweeps) *sweeps = s.iterations;
  double err = 0.0;
  std::array<double, 2> x;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    const double exact = std::max(std::hypot(x[0], x[1]) - 0.25, 0.0);
    err = std::max(err, std::abs(kruzkov_to_time(v[i], 1e3) - exact));
  }
  return err;
}

}  // namespace

TEST_CASE("control samples: ends included, a full turn omits its upper end", "[hjb][sl]") {
  const auto s = control_samples({0.0, -std::numbers::pi}, {1.0, std::numbers::pi}, {3, 4});
  REQUIRE(s.size() == 12);
  CHECK(s[0][0] == 0.0);
  CHECK(s[4][0] == 0.5);
  CHECK(s[1][1] == Approx(-std::numbers::pi / 2));
  CHECK(s[3][1] == Approx(std::numbers::pi / 2));
}

TEST_CASE("min time to a disk: first-order convergence with Euler feet", "[hjb][sl]") {
  const double e1 = disk_error(25, Scheme::kPolicyIteration, FootScheme::kEuler);
  const double e2 = disk_error(49, Scheme::kPolicyIteration, FootScheme::kEuler);
  const double e3 = disk_error(97, Scheme::kPolicyIteration, FootScheme::kEuler);
  const double order1 = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
  INFO("errors " << e1 << " " << e2 << " " << e3 << " orders " << order1 << " " << order2);
  CHECK(e3 < 0.03);
  CHECK(order1 > 0.7);
  CHECK(order2 > 0.7);
  CHECK(order2 < 1.5);
}
