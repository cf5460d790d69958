// Table and TableSet invariants: sizes, finiteness, shared grid, nearest situation.
#include <catch2/catch.hpp>
#include <cmath>

#include "hjtab/error.hpp"
#include "hjtab/tables/table.hpp"

using namespace hjtab;

TEST_CASE("a table checks its values against its grid", "[tables][table]") {
  const Grid g({{"x", 0, 1, 3}});
  CHECK_THROWS_WITH(Table(g, {1.0, 2.0}), Catch::Contains("2 values") && Catch::Contains("3 nodes"));
  CHECK_THROWS_WITH(Table(g, {1.0, NAN, 2.0}), Catch::Contains("node 1"));
  const Table t(g, {0.0, 1.0, 4.0});
  const double x[1] = {0.75};
  CHECK(t(x) == Approx(2.5));
}

TEST_CASE("a table set holds one table per situation on one grid", "[tables][table]") {
  const Grid g({{"x", 0, 1, 3}});
  TableSet set(g, {"current", "heading"});
  set.add({0.0, 0.0}, Table(g, {0, 0, 0}));
  set.add({0.5, 1.0}, Table(g, {1, 1, 1}));
  set.add({0.5, 3.0}, Table(g, {2, 2, 2}));
  CHECK(set.size() == 3);
  const double q[2] = {0.4, 2.5};
  CHECK(set.nearest(q) == 2);
  CHECK_THROWS_WITH(set.add({1.0}, Table(g, {0, 0, 0})), Catch::Contains("1 parameters"));
  CHECK_THROWS_WITH(set.add({1.0, 1.0}, Table(Grid({{"x", 0, 2, 3}}), {0, 0, 0})), Catch::Contains("grid"));
  CHECK_THROWS_AS(TableSet(g, {""}), Error);
}
