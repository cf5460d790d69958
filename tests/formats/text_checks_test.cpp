// Text from files before it is parsed or printed: JSON nesting bounded at 64 levels (a deep
// METADATA or sidecar is refused, not a stack overflow), names must be UTF-8, control
// characters are escaped for terminals.
#include "hjtab/formats/text_checks.hpp"

#include <catch2/catch.hpp>
#include <cstring>

#include "hjtab/error.hpp"
#include "hjtab/formats/convert.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"
#include "sample_set.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {
std::string nested(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }
std::vector<unsigned char> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }
}  // namespace

TEST_CASE("check_json_depth allows 64 levels and refuses 65", "[formats][text_checks]") {
  CHECK_NOTHROW(formats::check_json_depth(nested(64), "m"));
  CHECK_THROWS_WITH(formats::check_json_depth(nested(65), "m"),
                    "m: JSON nested deeper than 64 levels (at byte 64)");
  // Brackets inside strings, escaped quotes included, are text.
  CHECK_NOTHROW(formats::check_json_depth("{\"a\":\"\\\"" + std::string(100, '[') + "\"}", "m"));
}

TEST_CASE("a .hjt whose METADATA nests 100000 levels is refused by name",
          "[formats][text_checks]") {
  test::TempDir dir;
  auto sections = formats::table_set_sections(test::sample_set(3, 1));
  REQUIRE(sections.front().type == HJT_SECTION_METADATA);
  const std::string deep = "{\"situations\":[{}],\"metadata\":" + nested(100000) + "}";
  sections.front().payload = bytes_of(deep);
  formats::write_container(dir / "deep.hjt", sections);  // valid checksums
  CHECK_THROWS_WITH(formats::read_hjt(dir / "deep.hjt"),
                    Catch::Contains("deep.hjt: METADATA: JSON nested deeper than 64 levels"));
  CHECK_THROWS_WITH(formats::read_table_set(dir / "deep.hjt"),
                    Catch::Contains("JSON nested deeper than 64 levels"));
}

TEST_CASE("a .npy sidecar that nests 100000 levels is refused by name", "[formats][text_checks]") {
  test::TempDir dir;
  formats::ConvertOptions o;
  o.situation = 0;
  formats::write_table_set(dir / "a.npy", test::sample_set(3, 1), o);
  test::write_bytes(dir / "a.npy.json", bytes_of(nested(100000)));
  CHECK_THROWS_WITH(formats::read_table_set(dir / "a.npy"),
                    Catch::Contains("a.npy.json: field 'sidecar': JSON nested deeper than 64"));
}

TEST_CASE("metadata nested too deep is refused on write", "[formats][text_checks]") {
  test::TempDir dir;
  TableSet set = test::sample_set(3, 1);
  set.metadata_json = "{\"a\":" + nested(70) + "}";
  CHECK_THROWS_WITH(formats::write_hjt(dir / "w.hjt", set),
                    Catch::Contains("table set metadata: JSON nested deeper than 64 levels"));
  CHECK_FALSE(std::filesystem::exists(dir / "w.hjt"));
}

TEST_CASE("check_utf8 accepts UTF-8 and names the first bad byte", "[formats][text_checks]") {
  CHECK_NOTHROW(formats::check_utf8("psi \xcf\x88 \xe2\x82\xac \xf0\x9f\x9a\x80", "n"));
  CHECK_THROWS_WITH(formats::check_utf8("ab\xff", "n"),
                    "n is not UTF-8 text (byte 0xff at offset 2)");
  CHECK_THROWS_WITH(formats::check_utf8("\xc0\xaf", "n"), Catch::Contains("byte 0xc0 at offset 0"));
  CHECK_THROWS_WITH(formats::check_utf8("\xed\xa0\x80", "n"), Catch::Contains("offset 0"));
  CHECK_THROWS_WITH(formats::check_utf8("x\xe2\x82", "n"),
                    Catch::Contains("byte 0xe2 at offset 1"));
}

TEST_CASE("a .hjt with a non-UTF-8 axis name is refused at read", "[formats][text_checks]") {
  test::TempDir dir;
  auto sections = formats::table_set_sections(test::sample_set(3, 1));
  for (auto& s : sections) {
    if (s.type != HJT_SECTION_GRID) continue;
    // The first axis's name field follows the grid header and lo, hi, n, flags.
    const std::size_t at = sizeof(hjt_grid_header) + 8 + 8 + 4 + 4;
    std::memcpy(s.payload.data() + at, "\xff\xfex", 3);
  }
  formats::write_container(dir / "n.hjt", sections);
  CHECK_THROWS_WITH(formats::read_hjt(dir / "n.hjt"),
                    Catch::Contains("n.hjt: GRID axis 0 name is not UTF-8 text (byte 0xff at "
                                    "offset 0)"));
}

TEST_CASE("printable escapes control characters, clipped says what it left out",
          "[formats][text_checks]") {
  CHECK(formats::printable("a\x1b[31mb\x07\x7f\xc3\xa9") == "a\\x1b[31mb\\x07\\x7f\xc3\xa9");
  CHECK(formats::clipped("abcdef", 4) == "abcd... (2 more bytes)");
  CHECK(formats::clipped("abc", 4) == "abc");
}

TEST_CASE("an archive with a non-UTF-8 axis name is refused at read, not later in JSON",
          "[formats][text_checks]") {
  test::TempDir dir;
  Grid g({{"\xffx", 0, 1, 3, false, ""}, {"y", 0, 1, 2, false, ""}});
  TableSet set(g, {});
  set.add({}, Table(g, std::vector<double>(6, 1.0)));
  formats::write_table_set(dir / "a.bin", set);
  CHECK_THROWS_WITH(
      formats::read_table_set(dir / "a.bin"),
      Catch::EndsWith("a.bin: axis 0 name is not UTF-8 text (byte 0xff at offset 0)"));
}
