// Coordinates near the double range (issue 23, F6a): periodic wrap and outside distance stay
// finite, a value that overflows is refused, and the controller never answers OK with inf.
#include <catch2/catch.hpp>
#include <cfloat>
#include <cmath>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"
#include "support/fields.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {

// The kinked (x, y, heading) field with a periodic heading, outside_slope 2, raw or TILED, with
// a unicycle CLOUD section.
void write_field(const std::filesystem::path& path, bool tiled) {
  const Table t = test::min_time_field(21, 21, 16);
  TableSet set(t.grid, {});
  set.add({}, t);
  set.outside_slope = 2.0;
  auto sections = formats::table_set_sections(set);
  if (tiled) {
    compress::EncodeOptions o;
    o.codec = compress::Codec::kTiled;
    o.tolerance = 1e-3;
    o.tile = 8;
    const compress::Encoded e = compress::encode(t.grid, t.values, o);
    for (auto& s : sections)
      if (s.type == HJT_SECTION_VALUES) {
        s.codec = e.codec_id;
        s.payload = e.payload;
        s.decoded_length = t.values.size() * sizeof(double);
      }
  }
  hjb::CloudOptions co;
  co.horizon = 0.3;
  co.levels = {3, 5};
  co.max_step = 0.05;
  formats::HjtSection cloud;
  cloud.type = HJT_SECTION_CLOUD;
  cloud.codec = HJT_CODEC_NONE;
  cloud.payload = hjb::make_cloud_section(hjb::Unicycle{}, co);
  sections.push_back(std::move(cloud));
  formats::write_container(path, sections);
}

}  // namespace

TEST_CASE("hjt_value wraps periodic coordinates near 1e308 to finite values", "[runtime][huge]") {
  test::TempDir dir;
  const bool tiled = GENERATE(false, true);
  write_field(dir / "t.hjt", tiled);
  const auto h = formats::open_hjt(dir / "t.hjt");
  hjt_axis_info a;
  REQUIRE(hjt_axis(h.get(), 2, &a) == HJT_OK);
  REQUIRE(a.periodic == 1);
  const double period = a.n * a.spacing;
  for (const double psi : {1e308, -1e308, DBL_MAX, -DBL_MAX, 1.7e308, 1e300, -3e17, 0x1p60}) {
    INFO("psi = " << psi << (tiled ? " (TILED)" : " (raw)"));
    const double x[3] = {1.0, -2.0, psi};
    double v = -1;
    REQUIRE(hjt_value(h.get(), 0, x, &v) == HJT_OK);
    CHECK(std::isfinite(v));
    // The same node cell as the exactly reduced heading.
    const double r[3] = {1.0, -2.0, std::fmod(psi, period) - std::fmod(a.lo, period) + a.lo};
    double w = -2;
    REQUIRE(hjt_value(h.get(), 0, r, &w) == HJT_OK);
    CHECK(v == Approx(w).margin(1e-9));
  }
}

TEST_CASE("the outside penalty stays finite beyond 1e154 and overflow is refused",
          "[runtime][huge]") {
  test::TempDir dir;
  write_field(dir / "t.hjt", false);
  const auto h = formats::open_hjt(dir / "t.hjt");
  const double inside[3] = {5.0, 5.0, 0.3};
  double v0;
  REQUIRE(hjt_value(h.get(), 0, inside, &v0) == HJT_OK);
  for (const double far : {1e155, 1e200, 1e300, 5e307}) {
    INFO("x = y = " << far);
    const double x[3] = {far, far, 0.3};
    double v = -1;
    REQUIRE(hjt_value(h.get(), 0, x, &v) == HJT_OUTSIDE);
    REQUIRE(std::isfinite(v));
    // Clamped to the corner (5, 5), plus 2 times the distance to it.
    CHECK(v == Approx(v0 + 2.0 * std::hypot(far - 5.0, far - 5.0)).epsilon(1e-12));
  }
  // 2 * hypot(1.5e308, 1.5e308) is more than DBL_MAX: refused, nothing written.
  const double beyond[3] = {1.5e308, -1.5e308, 0.3};
  double vb = 123.0;
  CHECK(hjt_value(h.get(), 0, beyond, &vb) == HJT_ERR_ARGUMENT);
  CHECK(vb == 123.0);
}

TEST_CASE("the controller step at headings near 1e308 returns finite values", "[runtime][huge]") {
  test::TempDir dir;
  const bool tiled = GENERATE(false, true);
  write_field(dir / "t.hjt", tiled);
  hjt_status st;
  hjt_table* t = hjt_open((dir / "t.hjt").c_str(), &st);
  REQUIRE(st == HJT_OK);
  hjt_controller* c = hjt_controller_create(t, nullptr, &st);
  REQUIRE(st == HJT_OK);
  for (const double psi : {1e308, -1.7e308, DBL_MAX, 1e300}) {
    INFO("psi = " << psi << (tiled ? " (TILED)" : " (raw)"));
    const double s[3] = {1.0, -2.0, psi};
    hjt_asmpc_out out;
    REQUIRE(hjt_asmpc_step(c, s, &out) == HJT_OK);
    CHECK(std::isfinite(out.value));
    CHECK(std::isfinite(out.table_value));
    // z*'s heading is psi + e (e lost at this magnitude); its value describes that point.
    double v = -1;
    REQUIRE(hjt_value(t, 0, out.predicted, &v) == HJT_OK);
    CHECK(out.table_value == Approx(v).margin(1e-9));
    double cv = -1;
    CHECK(hjt_controller_value(c, s, &cv) == HJT_OK);
    CHECK(std::isfinite(cv));
  }
  // Far outside the box: the outside policy, finite, as a warning.
  const double far[3] = {1e200, -1e200, 1e308};
  hjt_asmpc_out out;
  CHECK(hjt_asmpc_step(c, far, &out) == HJT_OUTSIDE);
  CHECK(std::isfinite(out.value));
  // So far that every point's value overflows: refused instead of OK or OUTSIDE with inf.
  const double beyond[3] = {1.6e308, 1.6e308, 0.0};
  out.value = 42.0;
  CHECK(hjt_asmpc_step(c, beyond, &out) == HJT_ERR_ARGUMENT);
  CHECK(out.value == 42.0);
  double cv = 7.0;
  CHECK(hjt_controller_value(c, beyond, &cv) == HJT_ERR_ARGUMENT);
  CHECK(cv == 7.0);
  hjt_controller_destroy(c);
  hjt_close(t);
}

TEST_CASE("the controller values a table of +-1e308 checkerboard values finitely",
          "[runtime][huge]") {
  // Neighbouring nodes 2e308 apart: a lerp a + w (c - a) overflows there, the weights do not.
  Grid g({{"x", 0.0, 10.0, 11, false, "m"}, {"y", 0.0, 10.0, 11, false, "m"}});
  std::vector<double> v(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) v[i] = (i % 2 ? -1.0 : 1.0) * 1e308;
  TableSet set(g, {});
  set.add({}, Table(g, std::move(v)));
  auto sections = formats::table_set_sections(set);
  hjb::CloudOptions co;
  co.horizon = 0.1;
  co.levels = {2, 8};
  formats::HjtSection cloud;
  cloud.type = HJT_SECTION_CLOUD;
  cloud.codec = HJT_CODEC_NONE;
  cloud.payload = hjb::make_cloud_section(hjb::Integrator2{}, co);
  sections.push_back(std::move(cloud));
  test::TempDir dir;
  formats::write_container(dir / "c.hjt", sections);
  hjt_status st;
  hjt_table* t = hjt_open((dir / "c.hjt").c_str(), &st);
  REQUIRE(st == HJT_OK);
  hjt_controller* c = hjt_controller_create(t, nullptr, &st);
  REQUIRE(st == HJT_OK);
  for (const double x0 : {5.3, 2.05, 7.77}) {
    INFO("x0 = " << x0);
    const double s[2] = {x0, 4.7};
    hjt_asmpc_out out;
    REQUIRE(hjt_asmpc_step(c, s, &out) == HJT_OK);
    CHECK(std::isfinite(out.value));
    double q = 0;
    REQUIRE(hjt_value(t, 0, out.predicted, &q) == HJT_OK);
    CHECK(std::isfinite(q));
    CHECK(out.table_value == Approx(q).epsilon(1e-12));
  }
  hjt_controller_destroy(c);
  hjt_close(t);
}
