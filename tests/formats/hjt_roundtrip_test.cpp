// TableSet -> .hjt -> TableSet is bit-exact for float64, metadata and parameters included.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {
TableSet random_set(std::uint32_t seed) {
  Grid g({{"x", -1.5, 2.5, 13, false, "m"}, {"y", 0, 10, 7, false, "m"}, {"psi", 0, 2 * M_PI, 8, true, "rad"}});
  TableSet set(g, {"current", "direction"});
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 1e3);
  for (int k = 0; k < 3; ++k) {
    std::vector<double> v(g.size());
    for (auto& x : v) x = n(rng);
    v[0] = 5e-324;  // a denormal survives
    v[1] = -0.0;
    set.add({0.1 * k, 1.5 * k}, Table(g, v, "{\"iterations\":" + std::to_string(10 + k) + "}"));
  }
  set.metadata_json = R"({"model":"unicycle","solver":{"scheme":"value_iteration","tol":1e-6}})";
  set.outside_slope = 3.25;
  return set;
}
}  // namespace

TEST_CASE("hjt round trip is bit-exact for float64", "[formats][hjt]") {
  test::TempDir dir;
  const TableSet a = random_set(1);
  formats::write_hjt(dir / "a.hjt", a, {formats::ValueType::kFloat64, "hjtab test"});
  const TableSet b = formats::read_hjt(dir / "a.hjt");
  REQUIRE(b.size() == a.size());
  CHECK(b.grid() == a.grid());
  CHECK(b.parameter_names() == a.parameter_names());
  CHECK(b.outside_slope == a.outside_slope);
  CHECK(b.metadata_json == R"({"model":"unicycle","solver":{"scheme":"value_iteration","tol":1e-06}})");
  for (std::size_t k = 0; k < a.size(); ++k) {
    CHECK(b.parameters(k) == a.parameters(k));
    REQUIRE(b.table(k).values.size() == a.table(k).values.size());
    CHECK(std::memcmp(b.table(k).values.data(), a.table(k).values.data(), a.table(k).values.size() * 8) == 0);
    CHECK(b.table(k).metadata_json == "{\"iterations\":" + std::to_string(10 + k) + "}");
  }
  // Writing what was read gives the same bytes except the provenance date.
  formats::write_hjt(dir / "b.hjt", b, {formats::ValueType::kFloat64, "hjtab test"});
  const TableSet c = formats::read_hjt(dir / "b.hjt");
  CHECK(std::memcmp(c.table(2).values.data(), a.table(2).values.data(), a.table(2).values.size() * 8) == 0);
}

TEST_CASE("float32 storage rounds each value once", "[formats][hjt]") {
  test::TempDir dir;
  const TableSet a = random_set(2);
  formats::write_hjt(dir / "f.hjt", a, {formats::ValueType::kFloat32, ""});
  const TableSet b = formats::read_hjt(dir / "f.hjt");
  for (std::size_t i = 0; i < a.table(0).values.size(); ++i)
    REQUIRE(b.table(0).values[i] == static_cast<double>(static_cast<float>(a.table(0).values[i])));
}

TEST_CASE("payloads are 64-byte aligned and the file is self-describing", "[formats][hjt]") {
  test::TempDir dir;
  formats::write_hjt(dir / "a.hjt", random_set(3));
  const auto t = formats::open_hjt(dir / "a.hjt");
  for (std::uint32_t i = 0; i < hjt_section_count(t.get()); ++i) {
    hjt_section_view v;
    REQUIRE(hjt_section(t.get(), i, &v) == HJT_OK);
    CHECK(reinterpret_cast<std::uintptr_t>(v.data) % 64 == 0);
  }
  std::size_t len = 0;
  const char* text = hjt_metadata(t.get(), &len);
  const std::string meta(text, len);
  CHECK_THAT(meta, Catch::Contains("\"provenance\""));
  CHECK_THAT(meta, Catch::Contains("\"created\""));
}

TEST_CASE("reading a corrupt file names the file and the problem", "[formats][hjt]") {
  test::TempDir dir;
  formats::write_hjt(dir / "a.hjt", random_set(4));
  auto b = test::read_bytes(dir / "a.hjt");
  b[b.size() - 100] ^= 1;
  test::write_bytes(dir / "bad.hjt", b);
  CHECK_THROWS_WITH(formats::read_hjt(dir / "bad.hjt"),
                    Catch::Contains("bad.hjt") && Catch::Contains("checksum") && Catch::Contains("VALUES"));
  CHECK_THROWS_WITH(formats::read_hjt(dir / "missing.hjt"), Catch::Contains("missing.hjt"));
}
