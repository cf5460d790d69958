// TILED on values near the double range (issue 23, F6c): every decoded node stays within the
// tolerance (no NaN from overflowing predictions), plain and layered, through the C API.
#include <catch2/catch.hpp>
#include <cfloat>
#include <cmath>
#include <string>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjtab.h"
#include "support/compressed_file.hpp"
#include "support/fields.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {

// A smooth field scaled to `scale`, with the sign flipping on every `flip`-th node when > 0.
std::vector<double> huge_field(const Grid& g, double scale, std::size_t flip) {
  std::vector<double> v(g.size()), x(g.ndim());
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    const double s = 0.5 + 0.5 * std::sin(0.9 * x[0] + 0.2) * std::cos(0.7 * x[1]);
    v[i] = scale * s * (flip > 0 && i % flip == 0 ? -1.0 : 1.0);
  }
  return v;
}

}  // namespace

TEST_CASE("tiled: values near +-1.7e308 decode within the tolerance, no NaN",
          "[compress][tiled_huge]") {
  // Node coordinates that are exact integers on the non-periodic grid: hjt_value there reads one
  // node with weight 1 and the others with weight 0 (a decoded NaN would still show).
  const bool periodic = GENERATE(false, true);
  const Grid g = periodic ? test::field_grid(19, 17, 12)
                          : Grid({{"x", 0.0, 18.0, 19, false, ""},
                                  {"y", 0.0, 16.0, 17, false, ""},
                                  {"z", 0.0, 11.0, 12, false, ""}});
  const auto layout =
      GENERATE(compress::EncodeOptions::Layout::kPlain, compress::EncodeOptions::Layout::kLayered);
  struct Case {
    const char* name;
    double scale;
    std::size_t flip;
  };
  const Case c = GENERATE(Case{"near DBL_MAX", 1.7e308, 0}, Case{"alternating signs", 1.7e308, 2},
                          Case{"a sign flip every 7th node", DBL_MAX, 7},
                          Case{"constant -DBL_MAX", -DBL_MAX, 0}, Case{"1e307", 1e307, 3});
  std::vector<double> v = huge_field(g, c.scale, c.flip);
  if (c.scale == -DBL_MAX) std::fill(v.begin(), v.end(), -DBL_MAX);
  compress::EncodeOptions o;
  o.codec = compress::Codec::kTiled;
  o.tolerance = 1e-3;
  o.tile = 8;
  o.tiled_layout = layout;
  INFO(c.name << (periodic ? ", periodic" : "")
              << (layout == compress::EncodeOptions::Layout::kPlain ? ", plain" : ", layered"));
  const compress::Encoded e = compress::encode(g, v, o);
  std::vector<double> out(g.size());
  std::uint32_t shape[3];
  for (std::size_t k = 0; k < 3; ++k) shape[k] = static_cast<std::uint32_t>(g.axis(k).n);
  REQUIRE(hjt_decode_payload(e.codec_id, e.payload.data(), e.payload.size(), 3, shape,
                             out.data()) == HJT_OK);
  // The decoded nodes hold the bound exactly (escaped verbatim where a residual overflows).
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(std::fabs(out[i] - v[i]) <= o.tolerance)) {
      if (bad == 0) first = i;
      ++bad;
    }
  {
    INFO("first bad node " << first << ": " << v[first] << " decoded as " << out[first]
                           << "; the encoder measured " << e.max_error);
    CHECK(bad == 0);
  }
  if (periodic) return;
  // hjt_value at the nodes answers the stored value, as on the raw table, up to the rounding of
  // the interpolation (a few ulps of the value: w = 1 at the upper edge is a lerp, not a copy).
  test::TempDir dir;
  test::write_compressed(dir / "h.hjt", Table(g, v), e);
  const auto h = formats::open_hjt(dir / "h.hjt");
  std::vector<double> x(3);
  std::size_t bad_values = 0;
  for (std::size_t i = 0; i < v.size(); i += 5) {
    g.node_coordinates(i, x);
    double q = 0;
    REQUIRE(hjt_value(h.get(), 0, x.data(), &q) == HJT_OK);
    if (!(std::fabs(q - v[i]) <= o.tolerance + 4 * DBL_EPSILON * std::fabs(v[i]))) ++bad_values;
  }
  CHECK(bad_values == 0);
}
