// NPY parsing and encoding: versions 1-3, C and Fortran order, f4/f8, and named errors.
#include "hjtab/formats/npy.hpp"

#include <catch2/catch.hpp>

#include "hjtab/error.hpp"
#include "sample_set.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

TEST_CASE("npy encodes and parses every version and order exactly", "[formats][npy]") {
  std::vector<double> v(24);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.1 * static_cast<double>(i) - 1.0 / 7.0;
  for (int version = 1; version <= 3; ++version)
    for (bool fortran : {false, true}) {
      const auto bytes =
          formats::encode_npy(v, {2, 3, 4}, formats::ValueType::kFloat64, version, fortran);
      CHECK(bytes[6] == version);
      const auto a = formats::parse_npy(bytes, "mem");
      CHECK(a.shape == std::vector<std::size_t>{2, 3, 4});
      CHECK(a.fortran_order == fortran);
      // C element (1,2,3) = index 23; in Fortran storage it sits at 1 + 2*2 + 3*6 = 23 too (last),
      // element (1,0,0) = C index 12 sits at Fortran offset 1.
      double second;
      std::memcpy(&second, a.data.data() + 8, 8);
      CHECK(second == (fortran ? v[12] : v[1]));
      CHECK(a.to_doubles() == v);
      CHECK((bytes.size() - 24 * 8) % 64 == 0);  // header padded to 64 bytes
    }
  const auto f =
      formats::parse_npy(formats::encode_npy(v, {24}, formats::ValueType::kFloat32), "mem");
  CHECK(f.item_size == 4);
  CHECK(f.to_doubles()[5] == static_cast<double>(static_cast<float>(v[5])));
}

TEST_CASE("npy parser reports the field that is wrong", "[formats][npy]") {
  const auto good = formats::encode_npy({1, 2, 3, 4}, {2, 2}, formats::ValueType::kFloat64);
  auto with_header = [](const std::string& dict, std::size_t data) {
    std::vector<unsigned char> b = {
        0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0, static_cast<unsigned char>(dict.size()), 0};
    b.insert(b.end(), dict.begin(), dict.end());
    b.resize(b.size() + data);
    return b;
  };
  auto error_of = [](const std::vector<unsigned char>& b) {
    try {
      formats::parse_npy(b, "t.npy");
    } catch (const Error& e) {
      CHECK(e.code() == ErrorCode::kFormat);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error_of({good.begin(), good.end() - 1}),
             Catch::Contains("t.npy") && Catch::Contains("truncated"));
  CHECK_THAT(error_of({good.begin(), good.begin() + 20}), Catch::Contains("header length"));
  auto bad_magic = good;
  bad_magic[1] = 'X';
  CHECK_THAT(error_of(bad_magic), Catch::Contains("magic"));
  auto bad_version = good;
  bad_version[6] = 4;
  CHECK_THAT(error_of(bad_version), Catch::Contains("version 4"));
  CHECK_THAT(
      error_of(with_header("{'descr': '<c16', 'fortran_order': False, 'shape': (2,), }", 32)),
      Catch::Contains("descr '<c16'"));
  CHECK_THAT(error_of(with_header("{'descr': '<f8', 'fortran_order': Maybe, 'shape': (2,), }", 16)),
             Catch::Contains("fortran_order"));
  CHECK_THAT(
      error_of(with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (2, x), }", 16)),
      Catch::Contains("shape"));
  CHECK_THAT(error_of(with_header("{'descr': '<f8', 'shape': (2,), }", 16)),
             Catch::Contains("lacks"));
  CHECK_THAT(error_of(with_header(
                 "{'descr': [('a', '<f8')], 'fortran_order': False, 'shape': (2,), }", 16)),
             Catch::Contains("structured"));
  CHECK_THAT(error_of(with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999, "
                                  "99999999999, 99999999999), }",
                                  0)),
             Catch::Contains("overflows"));
  // Big-endian data is read with the bytes swapped.
  auto be = with_header("{'descr': '>f8', 'fortran_order': False, 'shape': (1,), }", 0);
  const double x = 2.5;
  unsigned char raw[8];
  std::memcpy(raw, &x, 8);
  for (int k = 7; k >= 0; --k) be.push_back(raw[k]);
  CHECK(formats::parse_npy(be, "be").to_doubles()[0] == 2.5);
}

TEST_CASE("a .npy holds one situation and its sidecar restores the grid", "[formats][npy]") {
  test::TempDir dir;
  const TableSet set = test::sample_set(4, 3);
  CHECK_THROWS_WITH(formats::write_npy(dir / "a.npy", set),
                    Catch::Contains("holds one situation, this set has 3"));
  CHECK_FALSE(std::filesystem::exists(dir / "a.npy"));
  const TableSet one = test::sample_set(4, 1);
  formats::write_npy(dir / "a.npy", one, {formats::ValueType::kFloat64, 1, true});
  CHECK(test::same_bits(formats::read_npy(dir / "a.npy"), one));
  std::filesystem::remove(dir / "a.npy.json");
  // no sidecar: refused (docs/formats.md), unless --grid states the grid
  CHECK_THROWS_WITH(formats::read_npy(dir / "a.npy"), Catch::Contains("has no grid"));
  const TableSet bare =
      formats::read_npy(dir / "a.npy", 0, formats::parse_foreign_grid("a:0:5:5,b:0:5:4,c:0:5:6", ""));
  CHECK(bare.grid().axis(2).hi == 5.0);
  CHECK(std::memcmp(bare.table(0).values.data(), one.table(0).values.data(),
                    one.grid().size() * 8) == 0);
}
