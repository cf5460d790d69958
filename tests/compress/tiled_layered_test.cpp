// Layered TILED (HJT_TILED_LAYERED): the bound at every node, random access through the brick
// cache, the batched brick decoder against the reference traversal bit for bit, the ratio against
// the plain layout, and the refusal of malformed payloads at open.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "codec/brick_decode.h"
#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"
#include "hjtab/coding/range_decoder.h"
#include "support/compressed_file.hpp"
#include "support/fields.hpp"
#include "support/random_access.hpp"
#include "support/temp_dir.hpp"
#include "codec/tiled_decode.h"

using namespace hjtab;
using namespace hjtab::test;
using Layout = compress::EncodeOptions::Layout;

namespace {

compress::Encoded encode(const Table& t, double rel, std::vector<std::uint32_t> brick,
                         Layout layout = Layout::kLayered) {
  compress::EncodeOptions o;
  o.codec = compress::Codec::kTiled;
  o.tolerance = rel * range_of(t.values);
  o.tile_shape = std::move(brick);
  o.tiled_layout = layout;
  return compress::encode(t.grid, t.values, o);
}

hjt_tiled_header header_of(const std::vector<unsigned char>& p) {
  hjt_tiled_header h;
  std::memcpy(&h, p.data(), sizeof h);
  return h;
}

// A payload taken apart as hjt_open does: the decoded coarse layer, the brick streams, the prior.
struct Parts {
  hjt_tiled_header h;
  std::uint32_t n[HJT_MAX_DIMS], cext[HJT_MAX_DIMS], wrap = 0;
  std::int64_t cstr[HJT_MAX_DIMS];
  std::vector<double> coarse;
  std::vector<std::vector<unsigned char>> bricks;
  std::vector<unsigned> predictors;
  runtime::detail::ResidualModel prior;
  bool has_prior = false;
};

Parts take_apart(const Grid& g, const std::vector<unsigned char>& p) {
  Parts r;
  r.h = header_of(p);
  hjt_tiled_layers l;
  std::memcpy(&l, p.data() + sizeof r.h, sizeof l);
  const std::uint32_t nd = r.h.ndim;
  std::uint32_t cper = 0;
  std::uint64_t cn = 1;
  for (std::uint32_t k = 0; k < nd; ++k) {
    r.n[k] = static_cast<std::uint32_t>(g.axis(k).n);
    const bool per = (r.h.wrap_axes >> k) & 1u;
    r.cext[k] = runtime::detail::coarse_extent(r.n[k], per);
    if (runtime::detail::layered_wraps(r.n[k], per)) r.wrap |= 1u << k, cper |= 1u << k;
    cn *= r.cext[k];
  }
  std::int64_t s = 1;
  for (std::uint32_t k = nd; k-- > 0;) r.cstr[k] = s, s *= r.cext[k];
  r.coarse.resize(cn);
  const unsigned char* at = p.data() + sizeof r.h + sizeof l;
  runtime::detail::decode_tile_stream(at, at + l.coarse_length, nd, r.cext,
                             runtime::detail::wrap_mask(nd, r.cext, r.cext, cper), r.h.step,
                             r.coarse.data(), r.cstr);
  const unsigned char* idx = at + l.coarse_length;
  const unsigned char* prior = idx + l.index_length;
  const unsigned char* brick = prior + l.prior_length;
  r.has_prior = l.prior_length > 0;
  if (r.has_prior) runtime::detail::decode_prior(prior, brick, r.prior);
  for (std::uint32_t b = 0; b < r.h.tile_count; ++b) {
    std::uint64_t entry = 0;  // length << 2 | predictor
    for (int shift = 0;; shift += 7) {
      const unsigned char c = *idx++;
      entry |= std::uint64_t{c & 0x7fu} << shift;
      if (!(c & 0x80u)) break;
    }
    r.bricks.emplace_back(brick, brick + (entry >> 2));
    r.predictors.push_back(static_cast<unsigned>(entry & 3u));
    brick += entry >> 2;
  }
  REQUIRE(brick == p.data() + p.size());
  return r;
}

// Brick b's geometry as the runtime builds it.
runtime::detail::BrickGeometry geometry(const Parts& r, std::uint32_t b) {
  runtime::detail::BrickGeometry g{};
  g.ndim = r.h.ndim;
  std::uint32_t rest = b;
  for (std::uint32_t k = g.ndim; k-- > 0;) {
    const std::uint32_t count = (r.n[k] + r.h.tile[k] - 1) / r.h.tile[k];
    g.origin[k] = rest % count * r.h.tile[k];
    rest /= count;
    g.ext[k] = std::min(r.h.tile[k], r.n[k] - g.origin[k]);
    g.n[k] = r.n[k];
    g.cstr[k] = r.cstr[k];
  }
  g.wrap = r.wrap;
  g.coarse = r.coarse.data();
  return g;
}

// Every brick with both decoders (AVX2 lanes where the CPU has them, and 2 lanes), into buffers
// with the cache's padded strides and tight ones (the rest left at a NaN pattern), as written,
// with each predictor value and as random bytes: the same bytes out. Returns the bricks checked.
std::size_t check_bricks(const Grid& grid, const std::vector<unsigned char>& payload,
                         std::mt19937& rng) {
  const Parts r = take_apart(grid, payload);
  for (std::uint32_t b = 0; b < r.h.tile_count; ++b) {
    const runtime::detail::BrickGeometry g = geometry(r, b);
    std::int64_t padded[HJT_MAX_DIMS], tight[HJT_MAX_DIMS], sp = 1, st = 1;
    for (std::uint32_t k = g.ndim; k-- > 0;) {
      padded[k] = sp, tight[k] = st;
      sp *= r.h.tile[k], st *= g.ext[k];
    }
    std::vector<unsigned char> s = r.bricks[b];
    for (int mode = -2; mode < 4; ++mode) {
      unsigned predictor = r.predictors[b];
      if (mode == -1) {
        for (auto& byte : s) byte = static_cast<unsigned char>(rng());
      } else if (mode >= 0) {
        predictor = static_cast<unsigned>(mode);
      }
      for (const auto& [str, span] : {std::pair{padded, sp}, std::pair{tight, st}}) {
        std::vector<double> ref(static_cast<std::size_t>(span), std::nan("7"));
        std::vector<double> got = ref;
        const auto* prior = r.has_prior ? &r.prior : nullptr;
        runtime::detail::decode_brick_stream_reference(s.data(), s.data() + s.size(), predictor, g,
                                              r.h.step, ref.data(), str, prior);
        for (const bool avx2 : {true, false}) {
          runtime::detail::tiled_decode_allow_avx2(avx2);
          runtime::detail::decode_brick_stream(s.data(), s.data() + s.size(), predictor, g, r.h.step,
                                      got.data(), str, prior);
          REQUIRE(std::memcmp(ref.data(), got.data(), ref.size() * sizeof(double)) == 0);
        }
        runtime::detail::tiled_decode_allow_avx2(true);
      }
    }
  }
  return r.h.tile_count;
}


}  // namespace

TEST_CASE("layered: the bound at every node; random access equals the full decode",
          "[compress][tiled_layered]") {
  const std::size_t nth = GENERATE(16, 12, 7);  // wraps (2^k, even) and cannot (odd)
  const bool kinked = GENERATE(true, false);
  const Table t = kinked ? min_time_field(25, 27, nth) : smooth_field(25, 27, nth);
  const auto brick = GENERATE(std::vector<std::uint32_t>{}, std::vector<std::uint32_t>{8, 8, 4},
                              std::vector<std::uint32_t>{4, 6, 2}, std::vector<std::uint32_t>{2});
  const double rel = GENERATE(1e-2, 1e-3, 1e-4);
  const compress::Encoded e = encode(t, rel, brick);
  INFO("nth " << nth << " kinked " << kinked << " brick edges " << brick.size() << " rel " << rel
              << " bytes " << e.payload.size());
  const hjt_tiled_header h = header_of(e.payload);
  CHECK((h.flags & HJT_TILED_LAYERED) != 0u);
  if (brick.empty()) {  // default bricks: 8 along x and y, the heading whole (<= 32 nodes)
    CHECK(h.tile[0] == 8u);
    CHECK(h.tile[2] == nth);
  }
  const auto back = compress::decode(t.grid, e.codec_id, e.payload);
  const double tol = rel * range_of(t.values);
  CHECK(max_abs_diff(back, t.values) <= tol);
  CHECK(max_abs_diff(back, t.values) == e.max_error);
  check_random_access(t, e, back, tol, 5, 3000, 3);
}

TEST_CASE("layered: the batched brick decoder equals the reference on every node, bit for bit",
          "[compress][tiled_layered]") {
  struct Case {
    std::vector<Axis> axes;
    std::vector<std::uint32_t> brick;
    bool kinked, spikes;
  };
  const Axis open17{"x", -1.0, 1.0, 17, false, ""}, open9{"y", -1.0, 2.0, 9, false, ""};
  const Axis open6{"z", 0.0, 1.0, 6, false, ""}, per16{"p", 0.0, 6.0, 16, true, ""};
  const Axis per12{"q", 0.0, 6.0, 12, true, ""}, per7{"r", 0.0, 6.0, 7, true, ""};
  const Axis open40{"w", 0.0, 4.0, 40, false, ""};
  const Case cases[] = {
      {{open40}, {8}, true, false},                        // 1-D
      {{open17, per16}, {4, 8}, true, true},               // partial periodic bricks, escapes
      {{open9, per12}, {4, 12}, false, false},             // whole even (not 2^k) periodic axis
      {{open17, open9, per16}, {8, 4, 16}, true, false},   // clipped bricks, wrapping heading
      {{open9, open17, per7}, {4, 8, 7}, true, true},      // odd periodic axis: no wrap
      {{open9, open6, per16}, {2, 2, 4}, false, false},    // edges of 2: every node near a face
      {{open6, open9, open6, per12}, {4, 4, 2, 4}, true, false},  // 4-D
  };
  std::mt19937 rng(11);
  std::size_t bricks = 0, with_prior = 0;
  for (const Case& c : cases) {
    const Grid g(c.axes);
    const std::vector<double> v = test::any_grid_field(g, c.kinked, c.spikes);
    for (const double rel : {1e-2, 1e-4}) {
      const double tol = rel * (c.spikes ? 10.0 : range_of(v));
      const auto p = compress::encode_tiled_layered(g, v, tol, c.brick, true);
      with_prior += (header_of(p).flags & HJT_TILED_PRIOR) != 0;
      bricks += check_bricks(g, p, rng);
      const auto back = compress::decode(g, HJT_CODEC_TILED, p);
      CHECK(max_abs_diff(back, v) <= tol);
    }
  }
  INFO("bricks " << bricks << ", payloads with a prior " << with_prior);
  CHECK(bricks >= 300);
  CHECK(with_prior > 0);
}

TEST_CASE("layered: smaller than plain tiles on the kinked field, bricks far smaller",
          "[compress][tiled_layered]") {
  // 49x49x32 kinked field at 1e-3 of the range. Measured 2026-12-14: layered 8x8x32 bricks
  // 93.8x, plain 17x17x32 tiles 86.0x; a brick is 2,048 nodes, a plain tile 9,248.
  const Table t = min_time_field(49, 49, 32);
  const auto layered = encode(t, 1e-3, {});
  const auto plain = encode(t, 1e-3, {}, Layout::kPlain);
  const double raw = static_cast<double>(t.values.size() * 8);
  INFO("layered " << raw / layered.payload.size() << " plain " << raw / plain.payload.size());
  CHECK(layered.payload.size() < plain.payload.size());
  CHECK(raw / static_cast<double>(layered.payload.size()) > 88.0);
  CHECK_THAT(layered.parameters_json, Catch::Contains("\"layout\":\"layered\""));
  // A constant field: a few bytes a brick (the contexts learn that every residual is 0).
  Table flat = t;
  for (double& v : flat.values) v = 3.0;
  compress::EncodeOptions o;
  o.codec = compress::Codec::kTiled;
  o.tolerance = 3e-3;
  const auto f = compress::encode(flat.grid, flat.values, o);
  INFO("constant field: " << f.payload.size() << " bytes, " << header_of(f.payload).tile_count
                          << " bricks");
  CHECK(f.payload.size() <= 100 + 3 * header_of(f.payload).tile_count);  // measured 198 bytes
}

TEST_CASE("layered: odd brick edges are refused, or auto keeps the plain layout",
          "[compress][tiled_layered]") {
  const Table t = min_time_field(21, 19, 12);
  CHECK_THROWS_AS(encode(t, 1e-3, {9, 9, 12}), Error);
  const auto e = encode(t, 1e-3, {9, 9, 12}, Layout::kAuto);
  CHECK((header_of(e.payload).flags & HJT_TILED_LAYERED) == 0u);
  CHECK(e.max_error <= 1e-3 * range_of(t.values));
  const auto whole = encode(t, 1e-3, {21, 19, 12});  // whole odd axes are fine
  CHECK((header_of(whole.payload).flags & HJT_TILED_LAYERED) != 0u);
}

TEST_CASE("layered: hjt_open refuses malformed layer lengths and brick indexes with a reason",
          "[compress][tiled_layered]") {
  const Table t = min_time_field(21, 19, 12);
  const auto good = encode(t, 1e-3, {});
  TempDir dir;
  const auto refused = [&](std::vector<unsigned char> p, const char* why) {
    compress::Encoded e = good;
    e.payload = std::move(p);
    check_refused_at_open(dir / "bad.hjt", t, e, why);
  };
  hjt_tiled_layers l;
  std::memcpy(&l, good.payload.data() + sizeof(hjt_tiled_header), sizeof l);
  auto with_layers = [&](hjt_tiled_layers x) {
    auto p = good.payload;
    unsigned char bytes[sizeof x];
    std::memcpy(bytes, &x, sizeof x);
    std::copy(bytes, bytes + sizeof x, p.begin() + sizeof(hjt_tiled_header));
    return p;
  };
  hjt_tiled_layers x = l;
  x.coarse_length = good.payload.size();
  refused(with_layers(x), "layer lengths run past the payload");
  x = l;
  x.index_length += 1;  // the index then eats the first brick byte
  refused(with_layers(x), "brick");
  x = l;
  auto no_prior = with_layers(x);
  hjt_tiled_header hp = header_of(no_prior);
  if (hp.flags & HJT_TILED_PRIOR) {  // drop the prior's length, or claim a prior there is not
    x.prior_length = 0;
    no_prior = with_layers(x);
  } else {
    hp.flags |= HJT_TILED_PRIOR;
    std::memcpy(no_prior.data(), &hp, sizeof hp);
  }
  refused(no_prior, "prior flag and prior length disagree");
  auto truncated = good.payload;
  truncated.pop_back();
  refused(truncated, "brick streams");
  auto odd = good.payload;
  hjt_tiled_header h = header_of(odd);
  h.tile[0] = 7;
  std::memcpy(odd.data(), &h, sizeof h);
  refused(odd, "");  // the brick count no longer matches, or the edge is odd: either is refused
}
