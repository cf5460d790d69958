// Boost archives: class versions recorded, today's archive (committed) still loads, a newer
// version or a corrupt count is refused by name.
#include "hjtab/formats/archive.hpp"

#include <catch2/catch.hpp>

#include "hjtab/error.hpp"
#include "sample_set.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

TEST_CASE("archives of every kind round-trip bit-exactly", "[formats][archive]") {
  const TableSet a = test::sample_set(11, 2);
  for (auto kind :
       {formats::ArchiveKind::kText, formats::ArchiveKind::kXml, formats::ArchiveKind::kBinary}) {
    const std::string bytes = formats::save_archive_bytes(a, kind);
    const std::span<const unsigned char> s{reinterpret_cast<const unsigned char*>(bytes.data()),
                                           bytes.size()};
    CHECK(test::same_bits(formats::load_archive_bytes(s, kind, "mem"), a));
  }
  const std::string xml = formats::save_archive_bytes(a, formats::ArchiveKind::kXml);
  CHECK_THAT(xml, Catch::Contains("<table_set class_id=\"0\" tracking_level=\"0\" version=\"1\">"));
}

TEST_CASE("the committed version-1 archives still load", "[formats][archive]") {
  const std::filesystem::path data = HJTAB_TEST_DATA_DIR;
  for (const auto& [file, kind] : {std::pair{"set_v1.xml", formats::ArchiveKind::kXml},
                                   std::pair{"set_v1.txt", formats::ArchiveKind::kText}}) {
    INFO(file);
    const TableSet s = formats::load_archive(data / file, kind);
    REQUIRE(s.size() == 2);
    CHECK(s.grid().axis(2).periodic);
    CHECK(s.parameter_names() == std::vector<std::string>{"current"});
    CHECK(s.parameters(1)[0] == 0.25);
    CHECK(s.table(0).values[2] == 1.0 / 3.0);
    CHECK(s.outside_slope == 3.25);
  }
}

TEST_CASE("a newer class version and corrupt counts are refused by name", "[formats][archive]") {
  const TableSet a = test::sample_set(12, 1);
  std::string xml = formats::save_archive_bytes(a, formats::ArchiveKind::kXml);
  auto load = [](const std::string& text, formats::ArchiveKind kind) {
    formats::load_archive_bytes({reinterpret_cast<const unsigned char*>(text.data()), text.size()},
                                kind, "t.arch");
  };
  std::string newer = xml;
  newer.replace(newer.find("version=\"1\">"), 12, "version=\"2\">");
  CHECK_THROWS_WITH(load(newer, formats::ArchiveKind::kXml),
                    Catch::Contains("t.arch") && Catch::Contains("version"));
  std::string many = xml;
  many.replace(many.find("<situation_count>1<"), 19, "<situation_count>999999<");
  CHECK_THROWS_WITH(load(many, formats::ArchiveKind::kXml), Catch::Contains("situation_count"));
  // No situations: the writer never makes such a file (found by fuzz_archive).
  std::string none = xml;
  none.replace(none.find("<situation_count>1<"), 19, "<situation_count>0<");
  CHECK_THROWS_WITH(load(none, formats::ArchiveKind::kXml),
                    Catch::Contains("'situation_count' = 0"));
  std::string big = xml;
  big.replace(big.find("<n>5</n>"), 8, "<n>4000000000</n>");
  CHECK_THROWS_WITH(load(big, formats::ArchiveKind::kXml), Catch::Contains("field 'n'"));
  CHECK_THROWS_WITH(load("22 serialization::archive 19 garbage", formats::ArchiveKind::kText),
                    Catch::Contains("t.arch"));
  // The set's end tag missing: with tag names unchecked the set then ends at the archive's end
  // tag, and Boost, parsing that again in the archive's destructor, used to terminate the
  // process (found by fuzz_archive).
  std::string trailing = xml;
  const auto close = trailing.rfind("</table_set>");
  REQUIRE(close != std::string::npos);
  trailing.erase(close, 12);
  const TableSet back = formats::load_archive_bytes(
      {reinterpret_cast<const unsigned char*>(trailing.data()), trailing.size()},
      formats::ArchiveKind::kXml, "t.arch");
  CHECK(test::same_bits(back, a));  // every value was read before the stray text
}
