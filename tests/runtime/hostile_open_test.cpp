// Hostile .hjt files with valid checksums (issue 23): reserved fields, the F1 node-count overflow,
// F5 decompression bombs, F6 spacing and non-finite values, F12 payload lengths. Every refusal is
// checked by its status and the field its detail names.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"
#include "hostile_files.hpp"
#include "support/hjt_patch.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using test::file_of;
using test::grid3;
using test::HjtPart;
using test::HjtPatch;
using test::Kind;
using test::values_of;

namespace {

struct Opened {
  hjt_status status;
  std::string detail;
};

Opened open_bytes(const std::vector<unsigned char>& bytes, const hjt_open_options* o = nullptr) {
  test::AlignedBytes buf(bytes);
  Opened r{HJT_OK, {}};
  char msg[512] = {};
  hjt_table* t = hjt_open_buffer_with(buf.data(), buf.size, o, &r.status, msg, sizeof msg);
  r.detail = msg;
  // HJTAB_HOSTILE_SEEDS=DIR keeps every small refused file (seeds for the fuzz corpus).
  static int seeds = 0;
  if (const char* dir = std::getenv("HJTAB_HOSTILE_SEEDS"); dir && !t && bytes.size() <= 8192)
    test::write_bytes(std::filesystem::path(dir) / ("open_" + std::to_string(seeds++) + ".hjt"),
                      bytes);
  if (t) {
    CHECK(r.status == HJT_OK);
    hjt_close(t);
  } else {
    CHECK(r.status < 0);
    CHECK(!r.detail.empty());
  }
  return r;
}

// The raw file with its GRID and VALUES replaced (any shape, no validation).
std::vector<unsigned char> raw_file(const std::vector<test::RawAxis>& axes,
                                    const std::vector<double>& values) {
  HjtPatch f(file_of(Kind::kRawF64));
  f.section(HJT_SECTION_GRID).payload = test::grid_payload(axes);
  HjtPart& v = f.section(HJT_SECTION_VALUES);
  v.payload.resize(values.size() * sizeof(double));
  if (!values.empty()) std::memcpy(v.payload.data(), values.data(), v.payload.size());
  v.entry.decoded_length = v.payload.size();
  return f.bytes();
}

// A file whose only VALUES section is `payload` with `codec` for a grid of `axes`.
std::vector<unsigned char> coded_file(const std::vector<test::RawAxis>& axes, std::uint32_t codec,
                                      const std::vector<unsigned char>& payload,
                                      std::uint32_t situations = 1) {
  HjtPatch f(file_of(Kind::kRawF64));
  f.section(HJT_SECTION_GRID).payload = test::grid_payload(axes);
  std::uint64_t nodes = 1;
  for (const auto& a : axes) nodes *= a.n;
  HjtPart v = f.section(HJT_SECTION_VALUES);
  v.entry.codec = codec;
  v.payload = payload;
  v.entry.decoded_length = nodes * 8;
  f.parts.pop_back();  // the VALUES section is the last the writer puts
  HjtPatch::poke<std::uint32_t>(f.section(HJT_SECTION_SITUATIONS), 0, situations);
  for (std::uint32_t k = 0; k < situations; ++k) {
    v.entry.situation = k;
    f.parts.push_back(v);
  }
  return f.bytes();
}

// A layered TILED payload of a 3-axis grid (n per axis, bricks of edge `brick`) whose coarse
// stream is one byte and whose bricks are empty: a few hundred bytes that declare n^3 nodes.
std::vector<unsigned char> layered_bomb(std::uint32_t n, std::uint32_t brick) {
  const std::uint32_t per_axis = (n + brick - 1) / brick;
  const std::uint32_t bricks = per_axis * per_axis * per_axis;
  hjt_tiled_header h{};
  h.ndim = 3;
  h.tile_count = bricks;
  h.tile[0] = h.tile[1] = h.tile[2] = brick;
  h.step = 1e-3;
  h.flags = HJT_TILED_LAYERED;
  hjt_tiled_layers l{};
  l.coarse_length = 1;
  l.index_length = bricks;
  std::vector<unsigned char> p(sizeof h + sizeof l + 1 + bricks, 0);  // index: length 0 each
  std::memcpy(p.data(), &h, sizeof h);
  std::memcpy(p.data() + sizeof h, &l, sizeof l);
  return p;
}

std::string patched_detail(Kind kind, std::uint32_t type, std::size_t offset, std::uint32_t value,
                           hjt_status expect) {
  HjtPatch f(file_of(kind));
  HjtPatch::poke(f.section(type), offset, value);
  const Opened o = open_bytes(f.bytes());
  CHECK(o.status == expect);
  return o.detail;
}

}  // namespace

TEST_CASE("files the writer and encoders make today open (their reserved fields are 0)",
          "[runtime][hostile]") {
  for (Kind k : {Kind::kRawF64, Kind::kTiledPlain, Kind::kTiledLayered, Kind::kBlockq, Kind::kTt}) {
    INFO("kind " << static_cast<int>(k));
    const Opened o = open_bytes(file_of(k));
    CHECK(o.status == HJT_OK);
    CHECK(o.detail.empty());
  }
}

TEST_CASE("an unknown required flag is refused, an unknown optional flag ignored",
          "[runtime][hostile]") {
  HjtPatch f(file_of(Kind::kRawF64));
  SECTION("required_flags bit 0") {
    f.header.required_flags = 1u;
    const Opened o = open_bytes(f.bytes());
    CHECK(o.status == HJT_ERR_LAYOUT);
    CHECK_THAT(o.detail, Catch::Contains("required_flags = 0x1"));
  }
  SECTION("required_flags bit 31") {
    f.header.required_flags = 0x80000000u;
    CHECK_THAT(open_bytes(f.bytes()).detail, Catch::Contains("required_flags = 0x80000000"));
  }
  SECTION("optional_flags: every bit") {
    f.header.optional_flags = 0xffffffffu;
    CHECK(open_bytes(f.bytes()).status == HJT_OK);
  }
  SECTION("header reserved") {
    f.header.reserved = 4u;
    const Opened o = open_bytes(f.bytes());
    CHECK(o.status == HJT_ERR_LAYOUT);
    CHECK_THAT(o.detail, Catch::Contains("file header reserved = 0x4"));
  }
}

TEST_CASE("reserved fields of sections and codec headers must be 0", "[runtime][hostile]") {
  SECTION("section entry flags") {
    HjtPatch f(file_of(Kind::kRawF64));
    f.section(HJT_SECTION_GRID).entry.flags = 2u;
    const Opened o = open_bytes(f.bytes());
    CHECK(o.status == HJT_ERR_LAYOUT);
    CHECK_THAT(o.detail, Catch::Contains("(GRID) flags = 0x2"));
  }
  SECTION("GRID header flags") {
    CHECK_THAT(patched_detail(Kind::kRawF64, HJT_SECTION_GRID, offsetof(hjt_grid_header, flags), 1u,
                              HJT_ERR_LAYOUT),
               Catch::Contains("GRID header flags = 0x1"));
  }
  SECTION("GRID stored with a codec") {
    HjtPatch f(file_of(Kind::kRawF64));
    f.section(HJT_SECTION_GRID).entry.codec = HJT_CODEC_RAW_F64;
    const Opened o = open_bytes(f.bytes());
    CHECK(o.status == HJT_ERR_CODEC);
    CHECK_THAT(o.detail, Catch::Contains("(GRID) has codec 1, expected 0"));
  }
  SECTION("METADATA naming a situation") {
    HjtPatch f(file_of(Kind::kRawF64));
    f.section(HJT_SECTION_METADATA).entry.situation = 0;
    const Opened o = open_bytes(f.bytes());
    CHECK(o.status == HJT_ERR_LAYOUT);
    CHECK_THAT(o.detail, Catch::Contains("(METADATA) has situation = 0"));
  }
  SECTION("hjt_tiled_header.reserved") {
    CHECK_THAT(patched_detail(Kind::kTiledPlain, HJT_SECTION_VALUES,
                              offsetof(hjt_tiled_header, reserved), 1u, HJT_ERR_LAYOUT),
               Catch::Contains("hjt_tiled_header.reserved is not 0"));
  }
  SECTION("TILED tile edge of an axis beyond ndim") {
    CHECK_THAT(patched_detail(Kind::kTiledPlain, HJT_SECTION_VALUES,
                              offsetof(hjt_tiled_header, tile) + 3 * 4, 4u, HJT_ERR_LAYOUT),
               Catch::Contains("beyond ndim is not 0"));
  }
  SECTION("hjt_tiled_layers.reserved") {
    CHECK_THAT(patched_detail(Kind::kTiledLayered, HJT_SECTION_VALUES,
                              sizeof(hjt_tiled_header) + offsetof(hjt_tiled_layers, reserved), 1u,
                              HJT_ERR_LAYOUT),
               Catch::Contains("hjt_tiled_layers.reserved is not 0"));
  }
  SECTION("hjt_blockq_header.reserved, both words") {
    for (std::size_t w : {0u, 1u})
      CHECK_THAT(
          patched_detail(Kind::kBlockq, HJT_SECTION_VALUES,
                         offsetof(hjt_blockq_header, reserved) + 8 * w + 4, 1u, HJT_ERR_LAYOUT),
          Catch::Contains("hjt_blockq_header.reserved is not 0"));
  }
  SECTION("hjt_tt_header.reserved and reserved2") {
    for (std::size_t at : {offsetof(hjt_tt_header, reserved), offsetof(hjt_tt_header, reserved2)})
      CHECK_THAT(patched_detail(Kind::kTt, HJT_SECTION_VALUES, at, 7u, HJT_ERR_LAYOUT),
                 Catch::Contains("hjt_tt_header.reserved is not 0"));
  }
  SECTION("TT rank beyond ndim") {
    CHECK_THAT(patched_detail(Kind::kTt, HJT_SECTION_VALUES, offsetof(hjt_tt_header, rank) + 4 * 4,
                              1u, HJT_ERR_LAYOUT),
               Catch::Contains("rank beyond ndim is not 0"));
  }
  SECTION("hjt_zfp_header.reserved") {
    // A plain TILED payload without a prior has the ZFP layout (header, offsets, streams).
    const Grid g = grid3();
    auto payload =
        compress::encode_tiled(g, values_of(g), 1e-3, std::vector<std::uint32_t>{4, 4, 4}, false);
    std::fill(payload.begin() + 48, payload.begin() + 64, 0);  // TILED's wrap_axes: ZFP's reserved
    std::vector<test::RawAxis> axes;
    for (const Axis& a : g.axes())
      axes.push_back({a.lo, a.hi, static_cast<std::uint32_t>(a.n), a.periodic ? 1u : 0u});
    const Opened ok = open_bytes(coded_file(axes, HJT_CODEC_ZFP, payload));
    CHECK(ok.status == HJT_OK);
    CHECK(ok.detail == "");
    for (std::size_t at : {std::size_t{48}, std::size_t{52}, std::size_t{56}}) {
      auto p = payload;
      p[at] = 1;
      const Opened o = open_bytes(coded_file(axes, HJT_CODEC_ZFP, p));
      CHECK(o.status == HJT_ERR_LAYOUT);
      CHECK_THAT(o.detail, Catch::Contains("hjt_zfp_header.reserved is not 0"));
    }
  }
}

TEST_CASE("F1: a node count whose product wraps 64 bits is refused", "[runtime][hostile]") {
  const std::vector<test::RawAxis> axes = {
      {0, 1, 19}, {0, 1, 787}, {0, 1, 1499}, {0, 1, 13309}, {0, 1, 61836419}};
  std::uint64_t wrapped = 1;
  bool overflows = false;
  for (const auto& a : axes) overflows |= __builtin_mul_overflow(wrapped, a.n, &wrapped);
  REQUIRE(overflows);
  REQUIRE(wrapped == 21);  // 2^64 + 21 modulo 2^64
  const Opened o = open_bytes(raw_file(axes, std::vector<double>(21, 1.0)));
  CHECK(o.status == HJT_ERR_LAYOUT);
  CHECK_THAT(o.detail, Catch::Contains("more than 2^40 nodes"));
}

TEST_CASE("F5: open-time memory is checked against a budget before anything is decoded",
          "[runtime][hostile]") {
  const std::vector<test::RawAxis> big = {{0, 1, 511}, {0, 1, 511}, {0, 1, 511}};
  const auto bomb = layered_bomb(511, 64);  // 609 bytes, a 256^3 coarse layer (128 MiB)
  REQUIRE(bomb.size() < 1024);
  SECTION("one situation opens under the default budget, not under 64 MiB") {
    CHECK(open_bytes(coded_file(big, HJT_CODEC_TILED, bomb)).status == HJT_OK);
    hjt_open_options o{};
    o.max_memory = 64u << 20;
    const Opened r = open_bytes(coded_file(big, HJT_CODEC_TILED, bomb), &o);
    CHECK(r.status == HJT_ERR_NO_MEMORY);
    CHECK_THAT(r.detail,
               Catch::Contains("coarse layers") && Catch::Contains("of 67108864 bytes left"));
  }
  SECTION("nine situations (1.1 GiB of coarse layers) are over the default budget") {
    const Opened r = open_bytes(coded_file(big, HJT_CODEC_TILED, bomb, 9));
    CHECK(r.status == HJT_ERR_NO_MEMORY);
    CHECK_THAT(r.detail, Catch::Contains("max_memory"));
  }
  SECTION("a 2^24-node tile makes the shared cache 1 GiB: over the default budget") {
    hjt_tiled_header h{};
    h.ndim = 3;
    h.tile_count = 1;
    h.tile[0] = h.tile[1] = h.tile[2] = 256;
    h.step = 1e-3;
    std::vector<unsigned char> p(sizeof h + 16 + 1, 0);
    std::memcpy(p.data(), &h, sizeof h);
    const std::uint64_t offsets[2] = {sizeof h + 16, sizeof h + 17};
    std::memcpy(p.data() + sizeof h, offsets, sizeof offsets);
    const std::vector<test::RawAxis> axes = {{0, 1, 256}, {0, 1, 256}, {0, 1, 256}};
    const Opened r = open_bytes(coded_file(axes, HJT_CODEC_TILED, p));
    CHECK(r.status == HJT_ERR_NO_MEMORY);
    CHECK_THAT(r.detail, Catch::Contains("decoded-tile cache"));
    hjt_open_options o{};
    o.max_memory = 2ULL << 30;
    CHECK(open_bytes(coded_file(axes, HJT_CODEC_TILED, p), &o).status == HJT_OK);
  }
  SECTION("2^24 situations in a 4-section file are refused before allocating them") {
    HjtPatch f(file_of(Kind::kRawF64));
    HjtPatch::poke<std::uint32_t>(f.section(HJT_SECTION_SITUATIONS), 0, 1u << 24);
    const Opened r = open_bytes(f.bytes());
    CHECK(r.status == HJT_ERR_MISSING);
    CHECK_THAT(r.detail, Catch::Contains("count = 16777216, more than the file's 4 sections"));
  }
  SECTION("options with a reserved field set are refused") {
    hjt_open_options o{};
    o.reserved[1] = 1;
    const Opened r = open_bytes(file_of(Kind::kRawF64), &o);
    CHECK(r.status == HJT_ERR_ARGUMENT);
    CHECK_THAT(r.detail, Catch::Contains("hjt_open_options.reserved"));
  }
}

TEST_CASE("F6: unusable spacing and values that are not finite are refused at open",
          "[runtime][hostile]") {
  SECTION("spacing") {
    const double denormal_range = 1e-310, huge = 1.5e308;
    for (const test::RawAxis a :
         {test::RawAxis{0, denormal_range, 2}, test::RawAxis{-huge, huge, 2},
          test::RawAxis{0, 1e-303, 1u << 20}, test::RawAxis{0, 5e-324, 2}}) {
      INFO("lo " << a.lo << " hi " << a.hi << " n " << a.n);
      const Opened o = open_bytes(raw_file({a}, std::vector<double>(a.n, 0.0)));
      CHECK(o.status == HJT_ERR_LAYOUT);
      CHECK_THAT(o.detail, Catch::Contains("GRID axis 0 has spacing"));
    }
    CHECK(open_bytes(raw_file({{0, 1e-300, 2}}, {0.0, 1.0})).status == HJT_OK);  // normal: fine
  }
  SECTION("NaN and infinity in RAW_F64") {
    std::vector<double> v(8, 1.0);
    for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
      v[7] = bad;
      const Opened o = open_bytes(raw_file({{0, 1, 8}}, v));
      CHECK(o.status == HJT_ERR_LAYOUT);
      CHECK_THAT(o.detail, Catch::Contains("situation 0) node 7 is not finite"));
    }
  }
  SECTION("infinity in RAW_F32") {
    HjtPatch f(raw_file({{0, 1, 4}}, std::vector<double>(4, 0.0)));
    HjtPart& v = f.section(HJT_SECTION_VALUES);
    const float fv[4] = {1.0f, -std::numeric_limits<float>::infinity(), 2.0f, 3.0f};
    v.entry.codec = HJT_CODEC_RAW_F32;
    v.payload.assign(reinterpret_cast<const unsigned char*>(fv),
                     reinterpret_cast<const unsigned char*>(fv) + sizeof fv);
    v.entry.decoded_length = sizeof fv;
    const Opened o = open_bytes(f.bytes());
    CHECK(o.status == HJT_ERR_LAYOUT);
    CHECK_THAT(o.detail, Catch::Contains("node 1 is not finite"));
  }
  SECTION("a NaN BLOCKQ base, a TT core") {
    HjtPatch q(file_of(Kind::kBlockq));
    HjtPart& qv = q.section(HJT_SECTION_VALUES);
    const auto first = HjtPatch::peek<std::uint32_t>(qv, sizeof(hjt_blockq_header));
    HjtPatch::poke(qv, first, std::numeric_limits<float>::quiet_NaN());
    Opened o = open_bytes(q.bytes());
    CHECK(o.status == HJT_ERR_LAYOUT);
    CHECK_THAT(o.detail, Catch::Contains("block decodes to values that are not finite"));
    HjtPatch t(file_of(Kind::kTt));
    HjtPatch::poke(t.section(HJT_SECTION_VALUES), sizeof(hjt_tt_header) + 8, std::nan(""));
    o = open_bytes(t.bytes());
    CHECK(o.status == HJT_ERR_LAYOUT);
    CHECK_THAT(o.detail, Catch::Contains("core holds a value that is not finite"));
  }
}

TEST_CASE("F12: hjt_decode_payload checks the length against the shape", "[runtime][hostile]") {
  alignas(8) static const double eight_bytes[1] = {1.0};
  std::vector<double> out(1000);
  const std::uint32_t shape[1] = {1000};
  CHECK(hjt_decode_payload(HJT_CODEC_RAW_F64, eight_bytes, 8, 1, shape, out.data()) ==
        HJT_ERR_LAYOUT);
  CHECK(hjt_decode_payload(HJT_CODEC_RAW_F32, eight_bytes, 8, 1, shape, out.data()) ==
        HJT_ERR_LAYOUT);
  const std::vector<double> full(1000, 2.0);
  CHECK(hjt_decode_payload(HJT_CODEC_RAW_F64, full.data(), 8000, 1, shape, out.data()) == HJT_OK);
  CHECK(out[999] == 2.0);
  // 65536^4 = 2^64 nodes: the count wraps to 0, which a zero-length payload would match.
  const std::uint32_t wraps[4] = {65536, 65536, 65536, 65536};
  CHECK(hjt_decode_payload(HJT_CODEC_RAW_F64, eight_bytes, 0, 4, wraps, out.data()) ==
        HJT_ERR_ARGUMENT);
}

TEST_CASE("the CLOUD header's reserved field must be 0", "[runtime][hostile]") {
  // A one-point TRANSLATE cloud of a 1-D state: header, alphabet (1 f64), endpoints, cost,
  // the sequence (1 u32 padded to 8 bytes).
  hjt_cloud_header h{};
  h.state_dim = h.control_dim = h.point_count = h.segment_count = h.alphabet_size = 1;
  h.cloud_count = 1;
  h.flags = HJT_CLOUD_TRANSLATE;
  h.se2_axes[0] = h.se2_axes[1] = h.se2_axes[2] = -1;
  h.horizon = 0.1;
  auto with_reserved = [&](std::uint64_t reserved) {  // the last 8 bytes: drift_count, reserved
    hjt_cloud_header c = h;
    std::memcpy(reinterpret_cast<unsigned char*>(&c) + 120, &reserved, 8);
    std::vector<unsigned char> p(sizeof c + 4 * 8, 0);
    std::memcpy(p.data(), &c, sizeof c);
    const double alphabet = 1.0, endpoint = 0.05, cost = 0.1;
    std::memcpy(p.data() + sizeof c, &alphabet, 8);
    std::memcpy(p.data() + sizeof c + 8, &endpoint, 8);
    std::memcpy(p.data() + sizeof c + 16, &cost, 8);
    HjtPatch f(raw_file({{0, 1, 8}}, std::vector<double>(8, 1.0)));
    f.parts.push_back({{HJT_SECTION_CLOUD, HJT_CODEC_NONE, HJT_NO_SITUATION, 0, 0, 0, 0, 0}, p});
    test::AlignedBytes buf(f.bytes());
    hjt_status st = HJT_OK;
    hjt_table* t = hjt_open_buffer(buf.data(), buf.size, &st);
    REQUIRE(t);
    hjt_controller* ctl = hjt_controller_create(t, nullptr, &st);
    hjt_controller_destroy(ctl);
    hjt_close(t);
    return st;
  };
  CHECK(with_reserved(0) == HJT_OK);
  CHECK(with_reserved(1) == HJT_ERR_LAYOUT);
  CHECK(with_reserved(1ULL << 63) == HJT_ERR_LAYOUT);
}
