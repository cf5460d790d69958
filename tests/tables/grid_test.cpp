// Grid location and multilinear interpolation against hand-computed values, periodic wrap included.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "hjtab/error.hpp"
#include "hjtab/tables/grid.hpp"

using hjtab::Axis;
using hjtab::Grid;

TEST_CASE("axis spacing follows the periodic convention", "[tables][grid]") {
  const Axis line{"x", 0.0, 1.0, 5, false, "m"};
  const Axis ring{"psi", 0.0, 2 * M_PI, 4, true, "rad"};
  CHECK(line.spacing() == Approx(0.25));
  CHECK(line.coordinate(4) == Approx(1.0));
  CHECK(ring.spacing() == Approx(M_PI / 2));
  CHECK(ring.coordinates().back() == Approx(1.5 * M_PI));  // hi itself is excluded
}

TEST_CASE("bad axes are refused by name", "[tables][grid]") {
  CHECK_THROWS_WITH(Grid({{"x", 1.0, 0.0, 5}}), Catch::Contains("axis 'x'") && Catch::Contains("less than hi"));
  CHECK_THROWS_WITH(Grid({{"y", 0.0, 1.0, 1}}), Catch::Contains("axis 'y'") && Catch::Contains("n = 1"));
  CHECK_THROWS_AS(Grid(std::vector<Axis>{}), hjtab::Error);
  CHECK_THROWS_AS(Grid(std::vector<Axis>(9, Axis{"a", 0, 1, 2})), hjtab::Error);
}

TEST_CASE("strides are row-major with the last axis fastest", "[tables][grid]") {
  const Grid g({{"x", 0, 1, 3}, {"y", 0, 1, 4}, {"z", 0, 1, 5}});
  CHECK(g.size() == 60);
  CHECK(g.stride(0) == 20);
  CHECK(g.stride(1) == 5);
  CHECK(g.stride(2) == 1);
  std::size_t idx[3];
  g.multi_index(37, idx);
  CHECK(idx[0] == 1);
  CHECK(idx[1] == 3);
  CHECK(idx[2] == 2);
  CHECK(g.flat_index(idx) == 37);
  double x[3];
  g.node_coordinates(37, x);
  CHECK(x[0] == Approx(0.5));
  CHECK(x[1] == Approx(1.0));
  CHECK(x[2] == Approx(0.5));
}

TEST_CASE("locate: cell index and weight by hand", "[tables][grid]") {
  const Grid g({{"x", 0.0, 1.0, 5}, {"psi", 0.0, 2 * M_PI, 4, true}});
  SECTION("interior") {
    const double x[2] = {0.3, 0.25 * M_PI};
    const auto loc = g.locate(x);
    CHECK(loc.lower[0] == 1);
    CHECK(loc.upper[0] == 2);
    CHECK(loc.weight[0] == Approx(0.2));
    CHECK(loc.lower[1] == 0);
    CHECK(loc.upper[1] == 1);
    CHECK(loc.weight[1] == Approx(0.5));
    CHECK(loc.outside_distance == 0.0);
  }
  SECTION("periodic wrap below lo and above hi") {
    const double below[2] = {0.0, -0.25 * M_PI};  // = 1.75 pi: between node 3 (1.5 pi) and node 0 (2 pi)
    auto loc = g.locate(below);
    CHECK(loc.lower[1] == 3);
    CHECK(loc.upper[1] == 0);
    CHECK(loc.weight[1] == Approx(0.5));
    const double above[2] = {0.0, 2 * M_PI + 0.1 * M_PI};  // 5 turns later is the same cell
    loc = g.locate(above);
    CHECK(loc.lower[1] == 0);
    CHECK(loc.weight[1] == Approx(0.2));
    const double far[2] = {0.0, 10 * M_PI + 0.1 * M_PI};
    CHECK(g.locate(far).weight[1] == Approx(0.2));
  }
  SECTION("upper boundary of a closed axis is the last cell at weight 1") {
    const double x[2] = {1.0, 0.0};
    const auto loc = g.locate(x);
    CHECK(loc.lower[0] == 3);
    CHECK(loc.weight[0] == Approx(1.0));
  }
  SECTION("outside a closed axis: clamped, distance reported") {
    const double x[2] = {1.5, 0.0};
    const auto loc = g.locate(x);
    CHECK(loc.lower[0] == 3);
    CHECK(loc.weight[0] == Approx(1.0));
    CHECK(loc.outside_distance == Approx(0.5));
  }
}

TEST_CASE("periodic interpolation blends the last node with the first", "[tables][grid]") {
  const Grid g({{"theta", 0.0, 4.0, 4, true}});
  const std::vector<double> v = {0.0, 1.0, 2.0, 3.0};
  const double at[1] = {3.5};
  CHECK(g.interpolate(v, at) == Approx(1.5));  // halfway from 3 (node 3) to 0 (node 0 = 4)
  const double wrapped[1] = {-0.5};
  CHECK(g.interpolate(v, wrapped) == Approx(1.5));
}

TEST_CASE("multilinear interpolation reproduces multilinear functions exactly", "[tables][grid]") {
  const Grid g({{"x", -1.0, 2.0, 7}, {"y", 0.0, 1.0, 4}, {"z", -3.0, 3.0, 5}});
  auto f = [](const double* p) {
    return 1.0 + 2.0 * p[0] - 3.0 * p[1] + 0.5 * p[0] * p[1] + 0.25 * p[0] * p[1] * p[2] - p[2] * p[1];
  };
  std::vector<double> v(g.size());
  double x[3];
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    v[i] = f(x);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-1, 2), uy(0, 1), uz(-3, 3);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double p[3] = {ux(rng), uy(rng), uz(rng)};
    worst = std::max(worst, std::abs(g.interpolate(v, p) - f(p)));
  }
  CHECK(worst < 1e-12);
}

TEST_CASE("a quadratic is interpolated with error at most h^2/8 |f''|", "[tables][grid]") {
  const Grid g({{"x", 0.0, 1.0, 11}});
  std::vector<double> v(11);
  for (std::size_t i = 0; i < 11; ++i) v[i] = std::pow(g.axis(0).coordinate(i), 2);
  double worst = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const double x[1] = {k / 1000.0};
    worst = std::max(worst, std::abs(g.interpolate(v, x) - x[0] * x[0]));
  }
  CHECK(worst <= 0.01 / 8 * 2 + 1e-15);
  CHECK(worst > 0.9 * 0.01 / 8 * 2);  // the bound is attained at cell midpoints
}
