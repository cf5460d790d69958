// The runtime's row-batched TILED tile decoder against the node-by-node reference traversal
// (the encoder's order): the same doubles, bit for bit, on every node of every tile.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "hjtab/compress/codec.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/coding/interp_order.h"
#include "hjtab/coding/range_decoder.h"
#include "support/fields.hpp"
#include "codec/tiled_decode.h"

using namespace hjtab;

namespace {


struct Counts {
  std::size_t tiles = 0, nodes = 0, wrap_tiles = 0, clipped_tiles = 0, prior_payloads = 0;
  int modes_seen = 0;  // bit m: some tile chose mode byte m
};

// Decodes tile stream [p, end) of a box with both decoders (the batched one with AVX2 lanes
// where the CPU has them and with 2 lanes) into buffers with strides `str` (padding between
// rows left at a NaN pattern) and requires equal bytes.
void require_same(const unsigned char* p, const unsigned char* end, std::uint32_t ndim,
                  const std::uint32_t* ext, std::uint32_t wrap, double step,
                  const std::int64_t* str, std::size_t span, const runtime::detail::ResidualModel* prior) {
  std::vector<double> ref(span, std::nan("7")), got(span, std::nan("7"));
  runtime::detail::decode_tile_stream_reference(p, end, ndim, ext, wrap, step, ref.data(), str, prior);
  for (const bool avx2 : {true, false}) {  // the vector width this CPU runs, and 2 lanes
    runtime::detail::tiled_decode_allow_avx2(avx2);
    runtime::detail::decode_tile_stream(p, end, ndim, ext, wrap, step, got.data(), str, prior);
    REQUIRE(std::memcmp(ref.data(), got.data(), span * sizeof(double)) == 0);
  }
  runtime::detail::tiled_decode_allow_avx2(true);
}

// Every tile of a TILED payload, as written, with each of the 16 mode bytes (so every predictor
// and step scheme decodes every stream, residuals then arbitrary) and as random bytes; both with
// the cache's padded strides (full tile edges) and tight ones.
Counts check_payload(const Grid& g, const std::vector<unsigned char>& payload, std::mt19937& rng) {
  hjt_tiled_header h;
  std::memcpy(&h, payload.data(), sizeof h);
  const std::uint32_t nd = h.ndim;
  std::uint32_t n[HJT_MAX_DIMS], grid[HJT_MAX_DIMS];
  for (std::uint32_t k = 0; k < nd; ++k) {
    n[k] = static_cast<std::uint32_t>(g.axis(k).n);
    grid[k] = (n[k] + h.tile[k] - 1) / h.tile[k];
  }
  Counts c;
  // The model prior (HJT_TILED_PRIOR) between the index and the first tile, as hjt_open reads it.
  runtime::detail::ResidualModel prior;
  const bool has_prior = (h.flags & HJT_TILED_PRIOR) != 0;
  if (has_prior) {
    std::uint64_t first;
    std::memcpy(&first, payload.data() + sizeof h, 8);
    const std::size_t at = sizeof h + (h.tile_count + 1) * 8;
    runtime::detail::decode_prior(payload.data() + at, payload.data() + first, prior);
    ++c.prior_payloads;
  }
  for (std::uint32_t b = 0; b < h.tile_count; ++b) {
    std::uint32_t ext[HJT_MAX_DIMS], rest = b;
    bool clipped = false;
    for (std::uint32_t k = nd; k-- > 0;) {
      const std::uint32_t origin = rest % grid[k] * h.tile[k];
      rest /= grid[k];
      ext[k] = std::min(h.tile[k], n[k] - origin);
      clipped |= ext[k] < h.tile[k];
    }
    std::uint64_t beg, end;
    std::memcpy(&beg, payload.data() + sizeof h + 8 * b, 8);
    std::memcpy(&end, payload.data() + sizeof h + 8 * (b + 1), 8);
    const std::uint32_t wrap = runtime::detail::wrap_mask(nd, ext, n, h.wrap_axes);
    std::int64_t padded[HJT_MAX_DIMS], tight[HJT_MAX_DIMS], sp = 1, st = 1;
    for (std::uint32_t k = nd; k-- > 0;) {
      padded[k] = sp, tight[k] = st;
      sp *= h.tile[k], st *= ext[k];
    }
    REQUIRE(end > beg);
    std::vector<unsigned char> s(end - beg);
    std::memcpy(s.data(), payload.data() + beg, s.size());
    c.modes_seen |= 1 << s[0];
    for (int mode = -2; mode < 16; ++mode) {
      if (mode == -1) {  // random bytes after a random mode byte
        for (auto& byte : s) byte = static_cast<unsigned char>(rng());
      } else if (mode >= 0) {
        s[0] = static_cast<unsigned char>(mode);
      }
      // mode -2: the stream as encoded
      require_same(s.data(), s.data() + s.size(), nd, ext, wrap, h.step, padded,
                   static_cast<std::size_t>(sp), has_prior ? &prior : nullptr);
      require_same(s.data(), s.data() + s.size(), nd, ext, wrap, h.step, tight,
                   static_cast<std::size_t>(st), has_prior ? &prior : nullptr);
    }
    ++c.tiles;
    c.nodes += static_cast<std::size_t>(st);
    c.wrap_tiles += wrap != 0;
    c.clipped_tiles += clipped;
  }
  return c;
}

compress::Encoded encode(const Grid& g, const std::vector<double>& v, double rel,
                         std::vector<std::uint32_t> tile) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  compress::EncodeOptions o;
  o.codec = compress::Codec::kTiled;
  o.tolerance = rel * std::min(*hi - *lo, 100.0);  // spiked fields: eps from the smooth part
  o.tile_shape = std::move(tile);
  o.tiled_layout = compress::EncodeOptions::Layout::kPlain;  // these tests read plain tiles
  return compress::encode(g, v, o);
}

}  // namespace

TEST_CASE("tiled decode: the batched decoder equals the reference on every node, bit for bit",
          "[compress][tiled_decode]") {
  struct Case {
    const char* name;
    std::vector<Axis> axes;
    std::vector<std::uint32_t> tile;
  };
  const double pi = std::numbers::pi;
  const Case cases[] = {
      {"1-D clipped", {{"x", 0, 1, 100, false, ""}}, {17}},
      {"1-D long rows", {{"x", 0, 1, 700, false, ""}}, {700}},
      {"1-D periodic", {{"t", -pi, pi, 64, true, ""}}, {64}},
      {"2-D clipped", {{"x", 0, 1, 40, false, ""}, {"y", 0, 2, 23, false, ""}}, {9, 8}},
      {"2-D wrap rows > chunk", {{"x", 0, 1, 5, false, ""}, {"t", -pi, pi, 512, true, ""}}, {}},
      {"3-D wrap", {{"x", -5, 5, 21, false, ""}, {"y", -5, 5, 19, false, ""},
                    {"t", -pi, pi, 16, true, ""}}, {}},
      {"3-D periodic 12 (no wrap)", {{"x", -5, 5, 13, false, ""}, {"y", -5, 5, 11, false, ""},
                                     {"t", -pi, pi, 12, true, ""}}, {5, 4, 12}},
      {"4-D", {{"a", 0, 1, 9, false, ""}, {"b", 0, 1, 8, false, ""}, {"c", 0, 1, 7, false, ""},
               {"t", -pi, pi, 8, true, ""}}, {5, 5, 4, 8}},
  };
  std::mt19937 rng(6);
  Counts total;
  for (const Case& cs : cases) {
    const Grid g(cs.axes);
    for (const bool kinked : {true, false}) {
      for (const bool spikes : {false, true}) {
        for (const double rel : {1e-2, 1e-4}) {
          INFO(cs.name << " kinked " << kinked << " spikes " << spikes << " rel " << rel);
          const std::vector<double> v = test::any_grid_field(g, kinked, spikes);
          const compress::Encoded e = encode(g, v, rel, cs.tile);
          const Counts c = check_payload(g, e.payload, rng);
          total.tiles += c.tiles, total.nodes += c.nodes, total.wrap_tiles += c.wrap_tiles;
          total.clipped_tiles += c.clipped_tiles, total.modes_seen |= c.modes_seen;
          total.prior_payloads += c.prior_payloads;
          // The runtime's decode (the batched decoder) keeps the bound; escaped spikes are exact.
          const std::vector<double> back = compress::decode(g, e.codec_id, e.payload);
          double worst = 0.0;
          for (std::size_t i = 0; i < v.size(); ++i) {
            if (v[i] >= 1e17) {
              REQUIRE(back[i] == v[i]);
            } else {
              worst = std::max(worst, std::fabs(back[i] - v[i]));
            }
          }
          CHECK(worst <= e.max_error);
        }
      }
    }
  }
  // The real encodings alone chose linear, cubic and ENO tiles; wrap and clipped tiles occurred.
  INFO("modes chosen: " << total.modes_seen);
  CHECK((total.modes_seen & 0x1111) != 0);  // linear (mode byte 0, 4, 8, 12)
  CHECK((total.modes_seen & 0x2222) != 0);  // cubic
  CHECK((total.modes_seen & 0x4444) != 0);  // ENO
  CHECK(total.wrap_tiles > 0);
  CHECK(total.clipped_tiles > 0);
  CHECK(total.nodes > 20000);
  INFO("payloads with a model prior: " << total.prior_payloads << " of 64");
  CHECK(total.prior_payloads > 0);  // decoded from the prior by both decoders
}

TEST_CASE("tiled decode: kinked and smooth unicycle-like fields (17x17x32 tiles with wrap)",
          "[compress][tiled_decode]") {
  std::mt19937 rng(7);
  for (const bool kinked : {true, false}) {
    const Table t = kinked ? test::min_time_field(35, 35, 32) : test::smooth_field(35, 35, 32);
    const compress::Encoded e = encode(t.grid, t.values, 1e-3, {});
    const Counts c = check_payload(t.grid, e.payload, rng);
    CHECK(c.tiles == 9u);  // 3 x 3 tiles of 17 x 17 x 32 (the heading whole)
    CHECK(c.wrap_tiles == 9u);
  }
}
