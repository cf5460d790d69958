// hjt_value agrees with the offline Grid interpolation, wraps periodic axes, applies the outside policy.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjtab.h"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {
TableSet periodic_set() {
  Grid g({{"x", -2.0, 3.0, 11, false, "m"}, {"y", 0.0, 1.0, 6, false, "m"}, {"psi", -M_PI, M_PI, 16, true, "rad"}});
  TableSet set(g, {"w"});
  for (double w : {0.0, 0.5}) {
    std::vector<double> v(g.size());
    double x[3];
    for (std::size_t i = 0; i < g.size(); ++i) {
      g.node_coordinates(i, x);
      v[i] = std::sin(x[0] + w) * std::cos(2 * x[1]) + std::cos(x[2]) * (1 + w);
    }
    set.add({w}, Table(g, std::move(v)));
  }
  set.outside_slope = 2.0;
  return set;
}
}  // namespace

TEST_CASE("runtime values equal the offline interpolation", "[runtime][value]") {
  test::TempDir dir;
  const TableSet set = periodic_set();
  formats::write_hjt(dir / "t.hjt", set);
  hjt_status st;
  hjt_table* t = hjt_open((dir / "t.hjt").c_str(), &st);
  REQUIRE(st == HJT_OK);
  REQUIRE(hjt_ndim(t) == 3);
  REQUIRE(hjt_situation_count(t) == 2);
  CHECK(std::string(hjt_param_name(t, 0)) == "w");
  double w = -1;
  CHECK(hjt_situation_params(t, 1, &w) == HJT_OK);
  CHECK(w == 0.5);
  hjt_axis_info a;
  REQUIRE(hjt_axis(t, 2, &a) == HJT_OK);
  CHECK(a.periodic == 1);
  CHECK(a.spacing == Approx(2 * M_PI / 16));
  CHECK(std::string(a.unit) == "rad");

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-2.5, 3.5), uy(-0.2, 1.2), upsi(-10, 10);
  for (int k = 0; k < 5000; ++k) {
    const double x[3] = {ux(rng), uy(rng), upsi(rng)};
    for (std::uint32_t s = 0; s < 2; ++s) {
      double v = 0;
      const hjt_status q = hjt_value(t, s, x, &v);
      const auto loc = set.grid().locate(x);
      const double expect = set.grid().interpolate(set.table(s).values, loc) + 2.0 * loc.outside_distance;
      CHECK(q == (loc.outside_distance > 0 ? HJT_OUTSIDE : HJT_OK));
      CHECK(v == Approx(expect).margin(1e-12));
    }
  }
  const double bad[3] = {NAN, 0, 0};
  double v;
  CHECK(hjt_value(t, 0, bad, &v) == HJT_ERR_ARGUMENT);
  const double ok[3] = {0, 0, 0};
  CHECK(hjt_value(t, 2, ok, &v) == HJT_ERR_ARGUMENT);
  CHECK(hjt_value(nullptr, 0, ok, &v) == HJT_ERR_ARGUMENT);
  hjt_close(t);
}

TEST_CASE("float32 tables are read as float32", "[runtime][value]") {
  test::TempDir dir;
  const TableSet set = periodic_set();
  formats::write_hjt(dir / "f.hjt", set, {formats::ValueType::kFloat32, ""});
  hjt_status st;
  hjt_table* t = hjt_open((dir / "f.hjt").c_str(), &st);
  REQUIRE(st == HJT_OK);
  const double x[3] = {0.3, 0.4, 1.0};
  double v;
  CHECK(hjt_value(t, 1, x, &v) == HJT_OK);
  CHECK(v == Approx(set.grid().interpolate(set.table(1).values, x)).margin(1e-6));
  hjt_close(t);
}
