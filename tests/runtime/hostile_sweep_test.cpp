// Adversarial sweep of open (issue 23, item 6): every header, section-entry and payload-header word
// of raw and compressed files set to 0, 1, max, huge, negative, NaN... with valid checksums. Each
// file is refused with a status and a detail, or it opens and then every query and the full decode
// give finite values (run it under the ASan build to catch reads out of bounds).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <string>

#include "hjtab/hjtab.h"
#include "hostile_files.hpp"
#include "support/hjt_patch.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using test::HjtPatch;
using test::Kind;

namespace {

const std::uint32_t kU32[] = {0u,          1u,          2u,          3u,
                              7u,          64u,         1u << 24,    1u << 30,
                              0x7fffffffu, 0x80000000u, 0xfffffffeu, 0xffffffffu};
const std::uint64_t kU64[] = {1ULL << 32, (1ULL << 40) + 1, 1ULL << 63, ~0ULL};
const double kF64[] = {0.0,
                       -0.0,
                       1.0,
                       -1.0,
                       0.5,
                       std::nan(""),
                       std::numeric_limits<double>::infinity(),
                       -std::numeric_limits<double>::infinity(),
                       1e308,
                       -1e308,
                       5e-324,
                       1e-300,
                       9.2e18};

struct Tally {
  std::uint64_t cases = 0, opened = 0, controllers = 0;
  // TILED files whose header makes the decode overflow (a step near DBL_MAX): what a tile decodes
  // to is not checked at open (docs/format.md), so these are counted, not failed.
  std::uint64_t tiled_non_finite = 0;  // must stay 0: refused instead (query_refused)
  std::uint64_t query_refused = 0, steps_refused = 0;
  std::string first_query_refused;
  std::string first_tiled_non_finite;
  std::uint64_t outside_non_finite = 0;  // a non-finite value outside the box (counted)
  std::string first_outside_non_finite;
  std::map<int, std::uint64_t> refused;                     // by status
  std::map<std::string, std::vector<unsigned char>> seeds;  // one small file per refusal kind
};

// Opens a crafted file and checks what it serves; counts the outcome.
void try_file(const std::vector<unsigned char>& bytes, Tally& tally, const std::string& what) {
  INFO(what);
  static const bool trace = std::getenv("HJTAB_HOSTILE_TRACE") != nullptr;  // names a crashing case
  if (trace) std::fprintf(stderr, "%s\n", what.c_str());
  ++tally.cases;
  test::AlignedBytes buf(bytes);
  hjt_status st = HJT_OK;
  char msg[512] = {};
  hjt_table* t = hjt_open_buffer_ex(buf.data(), buf.size, &st, msg, sizeof msg);
  if (!t) {
    REQUIRE(st < 0);
    REQUIRE(msg[0] != '\0');
    ++tally.refused[st];
    std::string kind = std::to_string(st) + " ";  // the detail without its numbers
    for (const char* c = msg; *c; ++c)
      if (!(*c >= '0' && *c <= '9')) kind += *c;
    if (!tally.seeds.count(kind) && bytes.size() <= 8192) tally.seeds[kind] = bytes;
    return;
  }
  ++tally.opened;
  REQUIRE(st == HJT_OK);
  const std::uint32_t d = hjt_ndim(t);
  double lo[HJT_MAX_DIMS], hi[HJT_MAX_DIMS];
  for (std::uint32_t k = 0; k < d; ++k) {
    hjt_axis_info a;
    REQUIRE(hjt_axis(t, k, &a) == HJT_OK);
    lo[k] = a.lo, hi[k] = a.hi;
  }
  bool tiled = false;
  for (std::uint32_t i = 0; i < hjt_section_count(t); ++i) {
    hjt_section_view sv;
    REQUIRE(hjt_section(t, i, &sv) == HJT_OK);
    tiled = tiled || (sv.type == HJT_SECTION_VALUES && sv.codec == HJT_CODEC_TILED);
  }
  bool finite = true;
  for (std::uint32_t s = 0; s < hjt_situation_count(t); ++s) {
    for (int p = 0; p < 7; ++p) {  // corners, middles, a point outside
      double x[HJT_MAX_DIMS], v = 0.0;
      for (std::uint32_t k = 0; k < d; ++k) {
        const double f = p == 6 ? 1.5 : p * 0.2 * (1 - 0.01 * k) + 0.003 * k;  // p < 6: inside
        x[k] = lo[k] + f * (hi[k] - lo[k]);
      }
      const hjt_status q = hjt_value(t, s, x, &v);
      // LAYOUT: a compressed payload that decodes to a non-finite value is refused, not served.
      CHECK((q == HJT_OK || q == HJT_OUTSIDE || q == HJT_ERR_CODEC || q == HJT_ERR_LAYOUT));
      if (q == HJT_ERR_LAYOUT && !tally.query_refused++) tally.first_query_refused = what;
      if (q == HJT_ERR_CODEC || q == HJT_ERR_LAYOUT) continue;
      // Outside the box the penalty's distance is the query's (query.cpp), not open's, concern.
      if (q == HJT_OUTSIDE && !std::isfinite(v) && !tally.outside_non_finite++)
        tally.first_outside_non_finite = what;
      if (q == HJT_OK) finite = finite && std::isfinite(v);
    }
    const std::uint64_t n = hjt_node_count(t);
    if (n <= (1u << 22)) {
      std::vector<double> all(n);
      const hjt_status q = hjt_decode_values(t, s, all.data(), n);
      CHECK((q == HJT_OK || q == HJT_ERR_CODEC || q == HJT_ERR_LAYOUT));
      if (q == HJT_OK)
        for (double v : all) finite = finite && std::isfinite(v);
    }
  }
  // A CLOUD section is parsed when a controller is created (cloud.cpp): refused, or created.
  // Then one step: a cloud endpoint of -1e308 along the periodic axis crashed the fast scan.
  hjt_controller* ctl = hjt_controller_create(t, nullptr, &st);
  if (ctl) ++tally.controllers;
  if (ctl) {
    double x[HJT_MAX_DIMS] = {0.5, 0.1, 1.0};
    hjt_asmpc_out out{};
    const hjt_status q = hjt_asmpc_step(ctl, x, &out);
    // Refused (e.g. a score that overflows) or answered with a finite value: never OK with inf.
    if (q == HJT_OK || q == HJT_OUTSIDE) CHECK(std::isfinite(out.value));
    if (q < 0) ++tally.steps_refused;
  }
  if (!ctl) CHECK(st < 0);
  hjt_controller_destroy(ctl);
  hjt_close(t);
  if (tiled && !finite && !tally.tiled_non_finite++) tally.first_tiled_non_finite = what;
  if (!tiled) CHECK(finite);
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

template <typename T>
void poke_raw(std::vector<unsigned char>& b, std::size_t at, T v) {
  std::memcpy(b.data() + at, &v, sizeof v);
}

void sweep(Kind kind, Tally& tally) {
  const std::vector<unsigned char> base = test::file_of(kind);
  const std::string name = "kind " + std::to_string(static_cast<int>(kind));
  // The file header (all but magic and header_hash) and every section entry, then the header
  // hash recomputed so the change reaches the checks behind it.
  hjt_file_header h;
  std::memcpy(&h, base.data(), sizeof h);
  std::vector<std::size_t> words;
  for (std::size_t at = 8; at < sizeof h; at += 4)
    if (at < offsetof(hjt_file_header, header_hash) ||
        at >= offsetof(hjt_file_header, header_hash) + 8)
      words.push_back(at);
  for (std::uint32_t i = 0; i < h.section_count; ++i)
    for (std::size_t at = 0; at < offsetof(hjt_section_entry, hash); at += 4)
      words.push_back(h.section_table_offset + i * sizeof(hjt_section_entry) + at);
  for (std::size_t at : words) {
    for (std::uint32_t v : kU32) {
      auto b = base;
      poke_raw(b, at, v);
      test::rehash_header(b);
      try_file(b, tally, name + " head word " + std::to_string(at) + " = " + std::to_string(v));
    }
    if (at % 8 == 0)
      for (std::uint64_t v : kU64) {
        auto b = base;
        poke_raw(b, at, v);
        test::rehash_header(b);
        try_file(b, tally, name + " head dword " + std::to_string(at) + " = " + std::to_string(v));
      }
  }
  // The first 160 bytes of every payload but METADATA (the headers of GRID, SITUATIONS and the
  // codecs), with the section hashes recomputed.
  const HjtPatch f(base);
  for (std::size_t i = 0; i < f.parts.size(); ++i) {
    if (f.parts[i].entry.type == HJT_SECTION_METADATA) continue;
    const std::size_t len = std::min<std::size_t>(f.parts[i].payload.size(), 160);
    for (std::size_t at = 0; at + 4 <= len; at += 4) {
      for (std::uint32_t v : kU32) {
        HjtPatch g = f;
        HjtPatch::poke(g.parts[i], at, v);
        try_file(g.bytes(), tally,
                 name + " section " + std::to_string(i) + " word " + std::to_string(at) + " = " +
                     std::to_string(v));
      }
      if (at % 8 != 0 || at + 8 > len) continue;
      for (double v : kF64) {
        HjtPatch g = f;
        HjtPatch::poke(g.parts[i], at, v);
        try_file(
            g.bytes(), tally,
            name + " section " + std::to_string(i) + " f64 " + std::to_string(at) + " = " + num(v));
      }
      for (std::uint64_t v : kU64) {
        HjtPatch g = f;
        HjtPatch::poke(g.parts[i], at, v);
        try_file(g.bytes(), tally,
                 name + " section " + std::to_string(i) + " u64 " + std::to_string(at) + " = " +
                     std::to_string(v));
      }
    }
  }
}

}  // namespace

TEST_CASE("every header and codec-header field set to hostile values: refused or served finite",
          "[runtime][hostile][sweep]") {
  Tally tally;
  for (Kind k : {Kind::kRawF64, Kind::kTiledPlain, Kind::kTiledLayered, Kind::kBlockq, Kind::kTt,
                 Kind::kRawCloud})
    sweep(k, tally);
  std::fprintf(stderr, "hostile sweep: %llu files, %llu opened and served finite values, refused:",
               static_cast<unsigned long long>(tally.cases),
               static_cast<unsigned long long>(tally.opened));
  for (const auto& [status, count] : tally.refused)
    std::fprintf(stderr, " %s %llu;", hjt_status_message(static_cast<hjt_status>(status)),
                 static_cast<unsigned long long>(count));
  std::fprintf(stderr,
               "\nTILED files that opened and decoded non-finite values: %llu (first: %s)\n",
               static_cast<unsigned long long>(tally.tiled_non_finite),
               tally.first_tiled_non_finite.c_str());
  std::fprintf(stderr, "queries refused as non-finite decodes: %llu (first: %s)\n",
               static_cast<unsigned long long>(tally.query_refused),
               tally.first_query_refused.c_str());
  std::fprintf(stderr, "controllers created from a CLOUD section: %llu, steps refused: %llu\n",
               static_cast<unsigned long long>(tally.controllers),
               static_cast<unsigned long long>(tally.steps_refused));
  std::fprintf(stderr, "non-finite values outside the box: %llu (first: %s)\n",
               static_cast<unsigned long long>(tally.outside_non_finite),
               tally.first_outside_non_finite.c_str());
  CHECK(tally.cases > 10000);
  CHECK(tally.tiled_non_finite == 0);
  CHECK(tally.outside_non_finite == 0);
  CHECK(tally.opened + [&] {
    std::uint64_t r = 0;
    for (const auto& c : tally.refused) r += c.second;
    return r;
  }() == tally.cases);
  // HJTAB_HOSTILE_SEEDS=DIR writes one small file per kind of refusal (fuzz corpus seeds).
  if (const char* dir = std::getenv("HJTAB_HOSTILE_SEEDS")) {
    int k = 0;
    for (const auto& [kind, bytes] : tally.seeds)
      test::write_bytes(std::filesystem::path(dir) / ("hostile_" + std::to_string(k++) + ".hjt"),
                        bytes);
  }
}
