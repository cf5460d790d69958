// Smallest enclosing circle against brute force; safe passage against hand-computed cases.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "hjtab/hjt_geometry.h"

namespace {

bool encloses(const hjt_circle& c, const std::vector<double>& xy) {
  for (std::size_t i = 0; i < xy.size() / 2; ++i)
    if (std::hypot(xy[2 * i] - c.x, xy[2 * i + 1] - c.y) > c.r * (1 + 1e-9) + 1e-12) return false;
  return true;
}

// O(n^4): the smallest circle is determined by 2 or 3 of the points.
double brute_force_radius(const std::vector<double>& xy) {
  const std::size_t n = xy.size() / 2;
  double best = INFINITY;
  auto consider = [&](hjt_circle c) {
    if (c.r < best && encloses(c, xy)) best = c.r;
  };
  if (n == 1) return 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      consider({(xy[2 * i] + xy[2 * j]) / 2, (xy[2 * i + 1] + xy[2 * j + 1]) / 2,
                std::hypot(xy[2 * i] - xy[2 * j], xy[2 * i + 1] - xy[2 * j + 1]) / 2});
      for (std::size_t k = j + 1; k < n; ++k) {
        const double ax = xy[2 * i], ay = xy[2 * i + 1];
        const double bx = xy[2 * j] - ax, by = xy[2 * j + 1] - ay, cx = xy[2 * k] - ax, cy = xy[2 * k + 1] - ay;
        const double d = 2 * (bx * cy - by * cx);
        if (std::abs(d) < 1e-12) continue;
        const double ux = (cy * (bx * bx + by * by) - by * (cx * cx + cy * cy)) / d;
        const double uy = (bx * (cx * cx + cy * cy) - cx * (bx * bx + by * by)) / d;
        consider({ax + ux, ay + uy, std::hypot(ux, uy)});
      }
    }
  return best;
}

}  // namespace

TEST_CASE("enclosing circle equals brute force on random point sets", "[runtime][geometry]") {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 3);
  std::uniform_real_distribution<double> ang(-0.6, 0.6);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + trial % 25;
    std::vector<double> xy(2 * n);
    if (trial % 2) {  // arc of an obstacle seen by a range finder: the realistic case
      const double cx = g(rng), cy = g(rng), r = 1 + std::abs(g(rng));
      for (std::size_t i = 0; i < n; ++i) {
        const double a = ang(rng);
        xy[2 * i] = cx + r * std::cos(a);
        xy[2 * i + 1] = cy + r * std::sin(a);
      }
    } else {
      for (auto& v : xy) v = g(rng);
    }
    const auto original = xy;
    hjt_circle c;
    REQUIRE(hjt_enclosing_circle(xy.data(), n, &c) == HJT_OK);
    INFO("trial " << trial << " n " << n);
    CHECK(encloses(c, original));
    CHECK(c.r == Approx(brute_force_radius(original)).epsilon(1e-9).margin(1e-12));
  }
}

TEST_CASE("enclosing circle of known configurations", "[runtime][geometry]") {
  std::vector<double> square = {1, 1, -1, 1, -1, -1, 1, -1, 0, 0.5};
  hjt_circle c;
  REQUIRE(hjt_enclosing_circle(square.data(), 5, &c) == HJT_OK);
  CHECK(c.x == Approx(0).margin(1e-12));
  CHECK(c.r == Approx(std::sqrt(2.0)));
  std::vector<double> collinear = {0, 0, 1, 0, 2, 0, 4, 0};
  REQUIRE(hjt_enclosing_circle(collinear.data(), 4, &c) == HJT_OK);
  CHECK(c.x == Approx(2));
  CHECK(c.r == Approx(2));
  CHECK(hjt_enclosing_circle(collinear.data(), 0, &c) == HJT_ERR_ARGUMENT);
  std::vector<double> bad = {0, NAN};
  CHECK(hjt_enclosing_circle(bad.data(), 1, &c) == HJT_ERR_ARGUMENT);
}

TEST_CASE("safe passage by hand on both sides of the threshold", "[runtime][geometry]") {
  const hjt_circle c1{0, 5, 1}, c2{0, -5, 1};
  hjt_passage p;
  SECTION("far approach: the criterion holds") {
    const double pv[2] = {-10, 0}, pl[2] = {10, 0};
    REQUIRE(hjt_safe_passage(&c1, &c2, pv, pl, 0.5, &p) == HJT_OK);
    CHECK(p.crosses == 1);
    CHECK(p.a[0] == Approx(0).margin(1e-12));
    CHECK(p.l1 == Approx(10 + std::sqrt(1.25)));
    CHECK(p.l2 == Approx(10));
    CHECK(p.h1 == Approx(std::sqrt(1 + std::pow(10 + std::sqrt(1.25), 2))));
    CHECK(p.margin == Approx(p.h1 + std::sqrt(101.0) - 3));
    CHECK(p.gap == Approx(7));
    CHECK(p.safe == 1);
  }
  SECTION("short legs: margin below zero, unsafe") {
    const double pv[2] = {-0.1, 0}, pl[2] = {0.1, 0};
    REQUIRE(hjt_safe_passage(&c1, &c2, pv, pl, 0.5, &p) == HJT_OK);
    // H1 = sqrt(1 + (0.1 + sqrt(1.25))^2) = 1.5763..., H2 = sqrt(1.01) = 1.00499
    CHECK(p.margin == Approx(std::sqrt(1 + std::pow(0.1 + std::sqrt(1.25), 2)) + std::sqrt(1.01) - 3));
    CHECK(p.margin < 0);
    CHECK(p.safe == 0);
  }
  SECTION("circles too close: the gap forbids it even when the criterion holds") {
    const hjt_circle n1{0, 1.2, 1}, n2{0, -1.2, 1};
    const double pv[2] = {-10, 0}, pl[2] = {10, 0};
    REQUIRE(hjt_safe_passage(&n1, &n2, pv, pl, 0.5, &p) == HJT_OK);
    CHECK(p.margin > 0);
    CHECK(p.gap == Approx(2.4 - 2 - 1));
    CHECK(p.safe == 0);
  }
  SECTION("a path that does not go between them") {
    const double pv[2] = {-10, 8}, pl[2] = {10, 8};
    REQUIRE(hjt_safe_passage(&c1, &c2, pv, pl, 0.5, &p) == HJT_OK);
    CHECK(p.crosses == 0);
    CHECK(p.safe == 0);
  }
}
