// Compressed METADATA sections (codec ZSTD, the "hjt-metadata-1" dictionary; docs/format.md):
// round trip, old uncompressed files, a frame made by the zstd tool, and every hostile field.
#include <catch2/catch.hpp>
#include <cstring>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "sample_set.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {

// The open's status and detail for a file, HJT_OK when it opens.
std::pair<hjt_status, std::string> open_status(const std::filesystem::path& p) {
  hjt_status st = HJT_OK;
  char detail[256] = {};
  hjt_table* t = hjt_open_ex(p.c_str(), &st, detail, sizeof detail);
  if (t) hjt_close(t);
  return {t ? HJT_OK : st, detail};
}

std::string text_of(const formats::HjtSection& s) { return {s.payload.begin(), s.payload.end()}; }

// `zstd -19 -D <the dictionary's bytes> --no-check` (zstd 1.5 command-line tool) of kSmallText:
// decodes only with the frozen dictionary, so old files stay readable as the code changes.
const std::string kSmallText =
    R"({"format":{"name":"hjt","major":1,"minor":0},"situations":[{"index":0,"parameters":{},)"
    R"("metadata":{"store":"time"}}],"metadata":{"model":{"name":"unicycle"}},"provenance":{"library":"hjtab"}})";
const unsigned char kSmallFrame[] = {
  0x28, 0xb5, 0x2f, 0xfd, 0x20, 0xbe, 0x75, 0x02, 0x00, 0xe2, 0xc1, 0x05,
  0x0a, 0xe0, 0x6d, 0x2a, 0xc9, 0x25, 0x81, 0xf3, 0xcd, 0x03, 0x8f, 0x5f,
  0x3e, 0x7d, 0x79, 0x19, 0x1d, 0x1e, 0x14, 0xc2, 0x59, 0x41, 0x1b, 0x11,
  0x80, 0x90, 0xd2, 0x75, 0x0d, 0x6f, 0x86, 0xf6, 0x70, 0xf3, 0x05, 0xce,
  0x81, 0x90, 0xdc, 0x05, 0x1e, 0xa1, 0x8f, 0x4c, 0x10, 0xd4, 0xe1, 0x8d,
  0xc8, 0x28, 0x91, 0xa6, 0x34, 0xa0, 0xbc, 0x83, 0x94, 0x32, 0x31, 0xc2,
  0xe1, 0x61, 0x95, 0x0e, 0x81, 0x57, 0x3a, 0x44, 0x2c, 0x38, 0x19, 0x53,
  0x2a, 0x0e, 0x0e
};

}  // namespace

TEST_CASE("zstd METADATA: packed, opened by the runtime, read back exactly", "[formats][hjt][metadata]") {
  test::TempDir dir;
  const TableSet set = test::sample_set(7, 2);
  auto sections = formats::table_set_sections(set);
  const std::string text = text_of(sections.front());
  formats::pack_metadata(sections.front());
  REQUIRE(sections.front().codec == HJT_CODEC_ZSTD);
  CHECK(sections.front().decoded_length == text.size());
  CHECK(sections.front().payload.size() < text.size() / 3);
  formats::write_checked_container(dir / "z.hjt", sections);

  const auto t = formats::open_hjt(dir / "z.hjt");
  std::size_t length = 7;
  CHECK(hjt_metadata(t.get(), &length) == nullptr);  // not text: the runtime never parses it
  CHECK(length == 0);
  CHECK(formats::metadata_text(t.get(), "z.hjt") == text);
  const TableSet back = formats::read_hjt(dir / "z.hjt");
  CHECK(back.metadata_json == set.metadata_json);
  CHECK(back.table(1).metadata_json == set.table(1).metadata_json);
  CHECK(back.table(1).values == set.table(1).values);

  // A file with plain metadata (every file before, and every raw one) reads as it did.
  formats::write_hjt(dir / "plain.hjt", set);
  const auto p = formats::open_hjt(dir / "plain.hjt");
  const char* plain = hjt_metadata(p.get(), &length);
  REQUIRE(plain != nullptr);
  CHECK(formats::metadata_text(p.get(), "plain.hjt") == std::string(plain, length));
}

TEST_CASE("zstd METADATA: a frame of the zstd tool with the frozen dictionary", "[formats][hjt][metadata]") {
  test::TempDir dir;
  auto sections = formats::table_set_sections(test::sample_set(7, 1));
  sections.front().payload.assign(std::begin(kSmallFrame), std::end(kSmallFrame));
  sections.front().codec = HJT_CODEC_ZSTD;
  sections.front().decoded_length = kSmallText.size();
  formats::write_checked_container(dir / "tool.hjt", sections);
  CHECK(formats::read_metadata_text(dir / "tool.hjt") == kSmallText);
}

TEST_CASE("zstd METADATA: hostile sections are refused, naming the field", "[formats][hjt][metadata]") {
  test::TempDir dir;
  auto base = formats::table_set_sections(test::sample_set(7, 1));
  formats::pack_metadata(base.front());
  const auto with = [&](auto change) {
    auto s = base;
    change(s.front());
    formats::write_container(dir / "h.hjt", s);
    return open_status(dir / "h.hjt");
  };
  SECTION("not a zstd frame") {
    const auto [st, detail] = with([](formats::HjtSection& m) { m.payload[0] ^= 1; });
    CHECK(st == HJT_ERR_LAYOUT);
    CHECK_THAT(detail, Catch::Contains("METADATA, zstd") && Catch::Contains("a zstd frame"));
  }
  SECTION("decoded_length below 2 or above HJT_MAX_METADATA_BYTES") {
    for (std::uint64_t n : {std::uint64_t{1}, std::uint64_t{HJT_MAX_METADATA_BYTES + 1}}) {
      const auto [st, detail] = with([n](formats::HjtSection& m) { m.decoded_length = n; });
      CHECK(st == HJT_ERR_LAYOUT);
      CHECK_THAT(detail, Catch::Contains("decoded_length = " + std::to_string(n)));
    }
  }
  SECTION("a situation index on METADATA") {
    const auto [st, detail] = with([](formats::HjtSection& m) { m.situation = 0; });
    CHECK(st == HJT_ERR_LAYOUT);
  }
  SECTION("another codec on METADATA, zstd on GRID") {
    auto [st, detail] = with([](formats::HjtSection& m) { m.codec = HJT_CODEC_ZFP; });
    CHECK(st == HJT_ERR_CODEC);
    CHECK_THAT(detail, Catch::Contains("expected 0 (NONE) or 20 (ZSTD)"));
    auto s = base;
    s[1].codec = HJT_CODEC_ZSTD;  // GRID
    formats::write_container(dir / "g.hjt", s);
    std::tie(st, detail) = open_status(dir / "g.hjt");
    CHECK(st == HJT_ERR_CODEC);
  }
  SECTION("the frame's content size is not decoded_length: the tools refuse it") {
    const std::uint64_t n = base.front().decoded_length + 1;
    REQUIRE(with([n](formats::HjtSection& m) { m.decoded_length = n; }).first == HJT_OK);
    try {
      formats::read_hjt(dir / "h.hjt");
      FAIL("read");
    } catch (const Error& e) {
      CHECK(e.code() == ErrorCode::kFormat);
      CHECK_THAT(e.what(), Catch::Contains("METADATA section (zstd): the frame declares " +
                                           std::to_string(n - 1) + " bytes, the section entry " +
                                           std::to_string(n)));
    }
  }
  SECTION("a truncated frame: the tools refuse it") {
    REQUIRE(with([](formats::HjtSection& m) { m.payload.resize(m.payload.size() - 3); }).first == HJT_OK);
    try {
      formats::read_metadata_text(dir / "h.hjt");
      FAIL("read");
    } catch (const Error& e) {
      CHECK(e.code() == ErrorCode::kFormat);
      CHECK_THAT(e.what(), Catch::Contains("METADATA section (zstd): zstd: "));
    }
  }
}
