// Every corrupt-file case gives its own status and a detail line; never a crash or a silent value.
#include <catch2/catch.hpp>
#include <cstring>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {

TableSet small_set() {
  Grid g({{"x", 0.0, 1.0, 5}, {"psi", 0.0, 6.0, 4, true}});
  TableSet set(g, {"speed"});
  std::vector<double> v(g.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.5 * static_cast<double>(i);
  set.add({1.0}, Table(g, v));
  set.add({2.0}, Table(g, v));
  return set;
}

std::vector<unsigned char> file_bytes(const std::vector<formats::HjtSection>& sections) {
  test::TempDir dir;
  formats::write_container(dir / "c.hjt", sections);
  return test::read_bytes(dir / "c.hjt");
}

std::vector<unsigned char> good_bytes() { return file_bytes(formats::table_set_sections(small_set())); }

hjt_status open_status(const std::vector<unsigned char>& bytes, std::string* detail = nullptr) {
  test::AlignedBytes buf(bytes);
  hjt_status st = HJT_OK;
  char msg[256] = {};
  hjt_table* t = hjt_open_buffer_ex(buf.data(), buf.size, &st, msg, sizeof msg);
  if (detail) *detail = msg;
  if (t) {
    REQUIRE(st == HJT_OK);
    hjt_close(t);
  } else {
    REQUIRE(st < 0);
  }
  return st;
}

hjt_file_header header_of(const std::vector<unsigned char>& b) {
  hjt_file_header h;
  std::memcpy(&h, b.data(), sizeof h);
  return h;
}

template <typename T>
void poke(std::vector<unsigned char>& b, std::size_t offset, T value) {
  std::memcpy(b.data() + offset, &value, sizeof value);
}

std::size_t section_offset(const std::vector<unsigned char>& b, std::uint32_t type) {
  const auto h = header_of(b);
  for (std::uint32_t i = 0; i < h.section_count; ++i) {
    hjt_section_entry e;
    std::memcpy(&e, b.data() + h.section_table_offset + i * sizeof e, sizeof e);
    if (e.type == type) return e.offset;
  }
  FAIL("no such section");
  return 0;
}

}  // namespace

TEST_CASE("a valid container opens", "[runtime][open]") {
  std::string detail;
  CHECK(open_status(good_bytes(), &detail) == HJT_OK);
  CHECK(detail.empty());
}

TEST_CASE("corrupt containers give their own errors", "[runtime][open]") {
  auto b = good_bytes();
  std::string detail;
  SECTION("truncated") {
    b.resize(b.size() / 2);
    CHECK(open_status(b, &detail) == HJT_ERR_TRUNCATED);
    CHECK_THAT(detail, Catch::Contains("header says"));
  }
  SECTION("shorter than the header") {
    b.resize(20);
    CHECK(open_status(b) == HJT_ERR_TRUNCATED);
  }
  SECTION("empty") { CHECK(open_status({}) == HJT_ERR_TRUNCATED); }
  SECTION("wrong magic") {
    b[1] = 'X';
    CHECK(open_status(b) == HJT_ERR_MAGIC);
  }
  SECTION("unknown major version") {
    poke<std::uint16_t>(b, offsetof(hjt_file_header, format_major), 2);
    CHECK(open_status(b, &detail) == HJT_ERR_VERSION);
    CHECK_THAT(detail, Catch::Contains("2.0"));
  }
  SECTION("byte-swapped file") {
    poke<std::uint32_t>(b, offsetof(hjt_file_header, endian_tag), __builtin_bswap32(HJT_ENDIAN_TAG));
    CHECK(open_status(b) == HJT_ERR_ENDIAN);
  }
  SECTION("absurd section count") {
    poke<std::uint32_t>(b, offsetof(hjt_file_header, section_count), 5000000u);
    CHECK(open_status(b, &detail) == HJT_ERR_LAYOUT);
    CHECK_THAT(detail, Catch::Contains("section_count"));
  }
  SECTION("absurd file size") {
    poke<std::uint64_t>(b, offsetof(hjt_file_header, file_size), ~0ULL);
    CHECK(open_status(b) == HJT_ERR_TRUNCATED);
  }
  SECTION("section table outside the file") {
    poke<std::uint64_t>(b, offsetof(hjt_file_header, section_table_offset), 1ULL << 62);
    CHECK(open_status(b) == HJT_ERR_LAYOUT);
  }
  SECTION("flipped byte in the section table") {
    b[sizeof(hjt_file_header) + 20] ^= 0x10;
    CHECK(open_status(b) == HJT_ERR_HEADER_HASH);
  }
  SECTION("flipped byte in a payload") {
    b[section_offset(b, HJT_SECTION_VALUES) + 3] ^= 0x01;
    CHECK(open_status(b, &detail) == HJT_ERR_CHECKSUM);
    CHECK_THAT(detail, Catch::Contains("VALUES"));
  }
  SECTION("unaligned caller buffer") {
    test::AlignedBytes buf(b);
    hjt_status st;
    CHECK(hjt_open_buffer(buf.data() + 1, buf.size - 1, &st) == nullptr);
    CHECK(st == HJT_ERR_ALIGNMENT);
  }
}

TEST_CASE("absurd or inconsistent sections with valid hashes are refused", "[runtime][open]") {
  auto sections = formats::table_set_sections(small_set());
  auto find = [&](std::uint32_t type) -> formats::HjtSection& {
    for (auto& s : sections)
      if (s.type == type) return s;
    FAIL("missing");
    return sections[0];
  };
  std::string detail;
  SECTION("ndim = 100") {
    poke<std::uint32_t>(find(HJT_SECTION_GRID).payload, 0, 100u);
    CHECK(open_status(file_bytes(sections), &detail) == HJT_ERR_LAYOUT);
    CHECK_THAT(detail, Catch::Contains("ndim"));
  }
  SECTION("axis with n = 0") {
    poke<std::uint32_t>(find(HJT_SECTION_GRID).payload, sizeof(hjt_grid_header) + 16, 0u);
    CHECK(open_status(file_bytes(sections), &detail) == HJT_ERR_LAYOUT);
    CHECK_THAT(detail, Catch::Contains("n = 0"));
  }
  SECTION("axis with lo > hi") {
    poke<double>(find(HJT_SECTION_GRID).payload, sizeof(hjt_grid_header), 5.0);
    CHECK(open_status(file_bytes(sections)) == HJT_ERR_LAYOUT);
  }
  SECTION("values shorter than the grid") {
    find(HJT_SECTION_VALUES).payload.resize(16);
    CHECK(open_status(file_bytes(sections), &detail) == HJT_ERR_LAYOUT);
    CHECK_THAT(detail, Catch::Contains("grid needs"));
  }
  SECTION("values for a situation that does not exist") {
    find(HJT_SECTION_VALUES).situation = 7;
    CHECK(open_status(file_bytes(sections)) == HJT_ERR_LAYOUT);
  }
  SECTION("unknown codec") {
    find(HJT_SECTION_VALUES).codec = 99;
    CHECK(open_status(file_bytes(sections)) == HJT_ERR_CODEC);
  }
  SECTION("missing grid") {
    sections.erase(sections.begin() + 1);
    CHECK(open_status(file_bytes(sections), &detail) == HJT_ERR_MISSING);
    CHECK_THAT(detail, Catch::Contains("GRID"));
  }
  SECTION("missing values of one situation") {
    sections.pop_back();
    CHECK(open_status(file_bytes(sections), &detail) == HJT_ERR_MISSING);
    CHECK_THAT(detail, Catch::Contains("situation 1"));
  }
  SECTION("situation count of zero") {
    poke<std::uint32_t>(find(HJT_SECTION_SITUATIONS).payload, 0, 0u);
    CHECK(open_status(file_bytes(sections)) == HJT_ERR_LAYOUT);
  }
}

TEST_CASE("every single flipped byte is detected or harmless", "[runtime][open]") {
  const auto good = good_bytes();
  test::AlignedBytes ref(good);
  hjt_table* t0 = hjt_open_buffer(ref.data(), ref.size, nullptr);
  REQUIRE(t0);
  const double x[2] = {0.37, 5.1};
  double v0;
  REQUIRE(hjt_value(t0, 1, x, &v0) == HJT_OK);
  std::size_t detected = 0, harmless = 0;
  for (std::size_t i = 0; i < good.size(); ++i) {
    auto b = good;
    b[i] ^= 0x5A;
    test::AlignedBytes buf(b);
    hjt_status st;
    hjt_table* t = hjt_open_buffer(buf.data(), buf.size, &st);
    if (!t) {
      ++detected;
      continue;
    }
    double v;  // only padding between payloads is unhashed: values must be unchanged
    REQUIRE(hjt_value(t, 1, x, &v) == HJT_OK);
    REQUIRE(v == v0);
    ++harmless;
    hjt_close(t);
  }
  hjt_close(t0);
  CHECK(detected > 0.8 * good.size());
  INFO(detected << " detected, " << harmless << " in padding");
}

TEST_CASE("hjt_open reports missing files and non-files", "[runtime][open]") {
  hjt_status st;
  char detail[256];
  CHECK(hjt_open_ex("/nonexistent/x.hjt", &st, detail, sizeof detail) == nullptr);
  CHECK(st == HJT_ERR_IO);
  CHECK_THAT(std::string(detail), Catch::Contains("/nonexistent/x.hjt"));
  CHECK(hjt_open("/tmp", &st) == nullptr);
  CHECK(st == HJT_ERR_IO);
  CHECK(std::string(hjt_status_message(HJT_ERR_CHECKSUM)).find("checksum") != std::string::npos);
}
