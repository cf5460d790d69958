// TILED tile shapes (per axis, wrap-around on whole periodic axes) and the refusal of any encoding
// whose measured error exceeds its tolerance.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"
#include "support/compressed_file.hpp"
#include "support/fields.hpp"
#include "support/random_access.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;

namespace {

hjt_tiled_header header_of(const compress::Encoded& e) {
  hjt_tiled_header h;
  std::memcpy(&h, e.payload.data(), sizeof h);
  return h;
}

}  // namespace

TEST_CASE("tiled: per-axis and wrap-around tile shapes keep the bound, random access = full decode",
          "[compress][tiled]") {
  const std::size_t nth =
      GENERATE(16, 12);  // 2^4 headings wrap inside a whole-axis tile; 12 cannot
  const Table t = min_time_field(25, 27, nth);
  const auto shape = GENERATE(std::vector<std::uint32_t>{}, std::vector<std::uint32_t>{8, 8, 16},
                              std::vector<std::uint32_t>{9, 5, 3}, std::vector<std::uint32_t>{64});
  const double rel = GENERATE(1e-2, 1e-3, 1e-4);
  using Layout = compress::EncodeOptions::Layout;
  const Layout layout = GENERATE(Layout::kPlain, Layout::kAuto);
  compress::EncodeOptions o;
  o.codec = compress::Codec::kTiled;
  o.tolerance = rel * range_of(t.values);
  o.tile_shape = shape;
  o.tiled_layout = layout;
  const auto e = compress::encode(t.grid, t.values, o);
  const hjt_tiled_header h = header_of(e);
  INFO("nth " << nth << " shape size " << shape.size() << " rel " << rel << " layout "
              << (layout == Layout::kPlain ? "plain" : "auto") << " bytes " << e.payload.size());
  CHECK(h.wrap_axes == 4u);  // the heading is periodic
  // auto is layered wherever the edges are even or whole axes (not 9 x 5 x 3)
  const bool layered = layout == Layout::kAuto && !(shape.size() == 3 && shape[0] == 9);
  CHECK(((h.flags & HJT_TILED_LAYERED) != 0) == layered);
  if (shape.empty()) {  // default: 17 (plain) or 8 (layered) per planar axis, the whole heading
    CHECK(h.tile[0] == (layered ? 8u : 17u));
    CHECK(h.tile[1] == (layered ? 8u : 17u));
    CHECK(h.tile[2] == nth);
  }
  const auto back = compress::decode(t.grid, e.codec_id, e.payload);
  CHECK(max_abs_diff(back, t.values) <= o.tolerance);  // the strict bound at every node
  CHECK(max_abs_diff(back, t.values) == e.max_error);
  check_random_access(t, e, back, o.tolerance, 7, 5000, 17);
}

TEST_CASE("tiled: the default shape compresses the kinked field over twice as well as 8^3 tiles",
          "[compress][tiled]") {
  // 49x49x32 kinked field at 1e-3 of the range; measured 2026-12-13: 8^3 tiles 34.0, default
  // (17x17x32, wrapping heading) 82.1. The floors keep the gain from quietly regressing.
  const Table t = min_time_field(49, 49, 32);
  compress::EncodeOptions o;
  o.codec = compress::Codec::kTiled;
  o.tolerance = 1e-3 * range_of(t.values);
  o.tiled_layout = compress::EncodeOptions::Layout::kPlain;
  const auto def = compress::encode(t.grid, t.values, o);
  o.tile = 8;
  const auto small = compress::encode(t.grid, t.values, o);
  const double raw = static_cast<double>(t.values.size() * 8);
  INFO("default " << raw / def.payload.size() << " 8^3 " << raw / small.payload.size());
  CHECK(raw / static_cast<double>(def.payload.size()) > 70.0);
  CHECK(2 * def.payload.size() < small.payload.size());
}

TEST_CASE("an encoding whose measured error exceeds its tolerance is refused",
          "[compress][codec]") {
  const Table t = min_time_field(21, 19, 12);
  const auto codec =
      GENERATE(compress::Codec::kTiled, compress::Codec::kBlockq, compress::Codec::kTt,
               compress::Codec::kZfp, compress::Codec::kLossless);
  compress::EncodeOptions o;
  o.codec = codec;
  o.tolerance = 1e-3 * range_of(t.values);
  o.tile = 8;
  o.zfp_block = 8;
  compress::Encoded e = compress::encode(t.grid, t.values, o);
  INFO(compress::codec_name(codec));
  REQUIRE_NOTHROW(compress::verify(t.grid, t.values, e));
  CHECK(e.max_error <= e.tolerance);
  // The same payload against values one node of which moved by 3 eps (or 1e-9 for lossless):
  // the decoded node is then >= 2 eps away, so the check must refuse it.
  std::vector<double> moved = t.values;
  moved[moved.size() / 3] += codec == compress::Codec::kLossless ? 1e-9 : 3.0 * o.tolerance;
  try {
    compress::verify(t.grid, moved, e);
    FAIL("verify accepted an encoding 2 eps off at one node");
  } catch (const Error& err) {
    CHECK(err.code() == ErrorCode::kNumerical);
    CHECK_THAT(err.what(), Catch::Contains("refusing"));
  }
  CHECK(e.max_error > e.tolerance);
  if (codec == compress::Codec::kTiled) {
    // A damaged tile stream decodes to something (never a fault) that the check refuses.
    compress::Encoded bad = compress::encode(t.grid, t.values, o);
    for (std::size_t i = bad.payload.size() / 2; i < bad.payload.size(); i += 5)
      bad.payload[i] ^= 0x5a;
    CHECK_THROWS_AS(compress::verify(t.grid, t.values, bad), Error);
  }
}

TEST_CASE("tiled: a flat plateau (a saturated Kruzkov value) costs almost nothing",
          "[compress][tiled]") {
  // Far from the target 1 - exp(-T) saturates at 1: a constant region must cost a few bytes a
  // tile (the adaptive contexts learning that every residual is 0), not a bit a node. Measured:
  // 25 bytes a tile of 9,248 nodes, 0.02 bits a node.
  Table t = min_time_field(49, 49, 32);
  for (double& v : t.values) v = std::min(v, 3.0);
  Table flat = t;
  for (double& v : flat.values) v = 3.0;
  compress::EncodeOptions o;
  o.codec = compress::Codec::kTiled;
  o.tolerance = 1e-3 * 3.0;
  o.tiled_layout = compress::EncodeOptions::Layout::kPlain;  // the layered one: tiled_layered_test
  const auto e_flat = compress::encode(flat.grid, flat.values, o);
  const std::size_t tiles = header_of(e_flat).tile_count;
  const std::size_t index = sizeof(hjt_tiled_header) + (tiles + 1) * 8;
  INFO("constant field: " << e_flat.payload.size() - index << " stream bytes over " << tiles
                          << " tiles");
  CHECK(e_flat.payload.size() - index <= tiles * 32);
  const auto e = compress::encode(t.grid, t.values, o);
  const auto full =
      compress::encode(min_time_field(49, 49, 32).grid, min_time_field(49, 49, 32).values, o);
  INFO("clipped at 3: " << e.payload.size() << " bytes, unclipped: " << full.payload.size());
  CHECK(e.max_error <= o.tolerance);
  CHECK(e.payload.size() < full.payload.size());  // the plateau is cheaper than what it replaced
}

TEST_CASE("tiled: a model prior trained on the table shrinks it; open checks its flag and block",
          "[compress][tiled]") {
  // 49x49x32 kinked field, plain default tiles, 1e-3 of the range. Measured 2026-12-14 (with the
  // shortest flush): 7,150 bytes with the prior, 7,458 without (-4%; the 101x101x64 unicycle
  // table: -8%, ratio 203 -> 221).
  const Table t = min_time_field(49, 49, 32);
  compress::EncodeOptions o;
  o.codec = compress::Codec::kTiled;
  o.tolerance = 1e-3 * range_of(t.values);
  o.tiled_layout = compress::EncodeOptions::Layout::kPlain;  // the layered one: tiled_layered_test
  const auto with = compress::encode(t.grid, t.values, o);
  o.tiled_prior = false;
  const auto without = compress::encode(t.grid, t.values, o);
  INFO("with prior " << with.payload.size() << " bytes, without " << without.payload.size());
  CHECK(header_of(with).flags == HJT_TILED_PRIOR);
  CHECK(header_of(without).flags == 0u);
  CHECK(with.payload.size() < 0.98 * without.payload.size());
  CHECK(with.max_error <= o.tolerance);
  CHECK_THAT(with.parameters_json, Catch::Contains("\"prior\":true"));
  // Through a file: the runtime decodes the prior at open and every tile from it.
  TempDir dir;
  write_compressed(dir / "p.hjt", t, with);
  const auto table = formats::open_hjt(dir / "p.hjt");
  std::vector<double> full(hjt_node_count(table.get()));
  REQUIRE(hjt_decode_values(table.get(), 0, full.data(), full.size()) == HJT_OK);
  CHECK(full == compress::decode(t.grid, with.codec_id, with.payload));
  CHECK(max_abs_diff(full, t.values) <= o.tolerance);
  // An unknown flag, and a prior flag with no prior block, are refused at open with a reason.
  const auto refused = [&](compress::Encoded e, std::uint32_t flags, const char* why) {
    hjt_tiled_header h = header_of(e);
    h.flags = flags;
    std::memcpy(e.payload.data(), &h, sizeof h);
    check_refused_at_open(dir / "bad.hjt", t, e, why);
  };
  refused(with, HJT_TILED_PRIOR | 4u, "unknown TILED flags");
  refused(with, HJT_TILED_PRIOR | HJT_TILED_LAYERED, "");  // a plain payload read as layered
  refused(without, HJT_TILED_PRIOR, "no prior before the first tile");
}
