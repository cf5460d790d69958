// Report computations: Hausdorff distance vs brute force, the attainable-set distance against the
// Proposition 2 bound, the Proposition 3 estimate and bound, refined grids.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/report/attainable.hpp"
#include "hjtab/hjb/report/errors.hpp"
#include "hjtab/hjb/report/hausdorff.hpp"
#include "hjtab/hjb/report/refine.hpp"

using namespace hjtab;
namespace rep = hjtab::hjb::report;

namespace {

rep::PointCloud random_cloud(std::size_t dim, std::size_t n, std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> g(0.0, scale);
  rep::PointCloud c{dim, std::vector<double>(dim * n)};
  for (double& v : c.coords) v = g(rng);
  return c;
}

}  // namespace

TEST_CASE("Hausdorff distance: k-d tree equals brute force", "[hjb][report]") {
  std::mt19937_64 rng(5);
  for (std::size_t dim : {1, 2, 3, 6}) {
    for (int trial = 0; trial < 5; ++trial) {
      const auto a = random_cloud(dim, 40 + 17 * trial, rng, 1.0);
      const auto b = random_cloud(dim, 90 - 11 * trial, rng, 0.5 + trial);
      const double brute = rep::hausdorff_brute_force(a, b);
      CHECK(rep::hausdorff(a, b) == Approx(brute).epsilon(1e-14));
      CHECK(rep::hausdorff(b, a) == Approx(brute).epsilon(1e-14));
      CHECK(rep::directed_hausdorff(a, b) <= brute * (1 + 1e-14));
    }
  }
  // By hand: A = {(0,0)}, B = {(3,4), (0,1)}: A->B is 1, B->A is 5.
  const rep::PointCloud a{2, {0, 0}}, b{2, {3, 4, 0, 1}};
  CHECK(rep::directed_hausdorff(a, b) == Approx(1.0));
  CHECK(rep::directed_hausdorff(b, a) == Approx(5.0));
  CHECK(rep::hausdorff(a, b) == Approx(5.0));
  CHECK(rep::hausdorff(a, a) == 0.0);
  CHECK_THROWS_AS(rep::hausdorff(a, rep::PointCloud{3, {1, 2, 3}}), Error);
  CHECK_THROWS_AS(rep::hausdorff(a, rep::PointCloud{2, {}}), Error);
}

TEST_CASE("attainable sets: measured distance below Prop. 2 and shrinking with the alphabet",
          "[hjb][report]") {
  rep::AttainableOptions o;
  o.horizons = {0.25, 0.5, 1.0};
  o.levels = {2, 3, 5, 9};
  o.reference_levels = 17;
  o.reference_sequences = 3000;
  o.reference_switches = 2;
  auto check_study = [&](const rep::AttainableStudy& s) {
    REQUIRE(s.rows.size() == 12);
    for (const auto& r : s.rows) {
      INFO(s.model << " Delta " << r.horizon << " levels " << r.levels << " d_H " << r.hausdorff
                   << " bound " << r.bound);
      CHECK(r.hausdorff <= r.bound * (1 + 1e-12));  // integrator2d, 2 levels: equality
      CHECK(r.hausdorff > 0.0);
      CHECK(r.reference_points == 17 * 17 + 3000);
    }
    for (std::size_t h = 0; h < 3; ++h) {
      for (std::size_t l = 1; l < 4; ++l)
        CHECK(s.rows[h * 4 + l].hausdorff <= s.rows[h * 4 + l - 1].hausdorff + 1e-12);
      CHECK(s.rows[h * 4 + 3].hausdorff < 0.5 * s.rows[h * 4].hausdorff);
    }
  };
  const rep::AttainableStudy uni = rep::attainable_study(hjb::Unicycle{}, o);
  CHECK(uni.lipschitz_bound == 1.0);
  CHECK(uni.speed_bound == Approx(std::sqrt(2.0)));
  // Unicycle: f linear in (v, omega), so eps is half the cell diagonal of the control grid.
  CHECK(uni.rows[0].eps == Approx(0.5 * std::hypot(1.0, 2.0)));
  CHECK(uni.rows[3].eps == Approx(0.5 * std::hypot(1.0 / 8, 2.0 / 8)));
  check_study(uni);
  check_study(rep::attainable_study("integrator2d", o));
  CHECK_THROWS_AS(rep::attainable_study("nope", o), Error);
}

TEST_CASE("Proposition 3: simplex estimate exact on affine V, error within its bound",
          "[hjb][report]") {
  const Grid g({{"x", -1.0, 1.0, 11, false, "m"},
                {"y", 0.0, 2.0, 9, false, "m"},
                {"psi", -M_PI, M_PI, 12, true, "rad"}});
  std::vector<double> affine(g.size()), smooth(g.size());
  std::vector<double> x(3);
  const auto f = [](std::span<const double> p) {
    return std::sin(2 * p[0]) * std::cos(p[1]) + std::cos(p[2]);
  };
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    affine[i] = 1 + 2 * x[0] - 3 * x[1];
    smooth[i] = f(x);
  }
  const std::vector<double> pts = rep::random_points(g, 3000, 3);
  for (std::size_t i = 0; i < 3000; ++i) {
    const std::span<const double> p(&pts[3 * i], 3);
    CHECK(rep::simplex_estimate(g, affine, p) == Approx(1 + 2 * p[0] - 3 * p[1]).margin(1e-12));
  }
  const rep::InterpolationStudy s = rep::interpolation_study(g, smooth, f, pts);
  INFO("multilinear max " << s.multilinear.max << ", simplex max " << s.simplex.max << ", c "
                          << s.c);
  CHECK(s.bound_violations == 0);
  CHECK(s.c <= std::sqrt(4.0 + 1.0 + 1.0));  // |grad f| components bounded by 2, 1, 1
  CHECK(s.c >= 1.5);
  CHECK(s.delta == Approx(std::sqrt(0.2 * 0.2 + 0.25 * 0.25 + std::pow(2 * M_PI / 12, 2))));
  CHECK(s.multilinear.max < 0.12);  // h^2 M / 8 per axis: 0.04 * 4 / 8 + 0.0625 / 8 + 0.27 / 8
  CHECK(s.simplex.max < 0.2);
  CHECK(s.multilinear.rms < s.multilinear.max);
  const auto h = rep::histogram(s.simplex_errors, 10, s.simplex.max);
  std::size_t total = 0;
  for (auto c : h) total += c;
  CHECK(total == 3000);
}

TEST_CASE("refined grids contain the coarse nodes", "[hjb][report]") {
  const Grid g({{"x", 0.0, 4.0, 5, false, "m"}, {"psi", -M_PI, M_PI, 8, true, "rad"}});
  const Grid f = rep::refined_grid(g, 3);
  CHECK(f.axis(0).n == 13);
  CHECK(f.axis(1).n == 24);
  CHECK(f.axis(0).spacing() == Approx(g.axis(0).spacing() / 3));
  CHECK(f.axis(1).spacing() == Approx(g.axis(1).spacing() / 3));
}
