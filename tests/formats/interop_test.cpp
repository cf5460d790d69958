// Interop with the field's own tools via /usr/bin/python3: numpy, h5py and scipy.io read what
// hjtab writes (values bit-exact, grid and helperOC layout checked), and hjtab reads theirs.
#include <catch2/catch.hpp>

#include "hjtab/formats/convert.hpp"
#include "sample_set.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {
const std::string kPython = "/usr/bin/python3";
std::string script(const char* name) {
  return std::string(HJTAB_SOURCE_DIR) + "/tests/formats/python/" + name;
}
}  // namespace

TEST_CASE("numpy, h5py and scipy.io read hjtab's files", "[formats][interop]") {
  test::TempDir dir;
  const TableSet a = test::sample_set(21, 3, "t");
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& v = a.table(k).values;
    test::write_bytes(dir / ("expected_" + std::to_string(k) + ".f64"),
                      {reinterpret_cast<const unsigned char*>(v.data()),
                       reinterpret_cast<const unsigned char*>(v.data() + v.size())});
  }
  formats::ConvertOptions o;
  o.situation = 0;
  formats::write_table_set(dir / "a.npy", a, o);
  o.fortran_order = true;
  o.npy_version = 2;
  formats::write_table_set(dir / "a_f.npy", a, o);
  formats::ConvertOptions all;
  formats::write_table_set(dir / "a.npz", a, all);
  formats::write_table_set(dir / "a.mat", a, all);
  all.compression = 4;
  formats::write_table_set(dir / "a.h5", a, all);
  const auto r =
      test::run_command(kPython + " " + script("read_ours.py") + " " + dir.path().string());
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::StartsWith("OK 33"));
}

TEST_CASE("hjtab reads what numpy, h5py and scipy.io write", "[formats][interop]") {
  test::TempDir dir;
  const auto r =
      test::run_command(kPython + " " + script("write_theirs.py") + " " + dir.path().string());
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const auto raw = test::read_bytes(dir / "expected.f64");
  std::vector<double> expected(raw.size() / 8);
  std::memcpy(expected.data(), raw.data(), raw.size());
  REQUIRE(expected.size() == 35);
  formats::ConvertOptions bare;  // .npy and the npz without grid arrays: the grid from --grid
  bare.grid = formats::parse_foreign_grid("x:-1:2:7,y:0:6.283185307179586:5", "y");
  for (const char* name :
       {"c.npy", "f.npy", "v1.npy", "v2.npy", "v3.npy", "u.npz", "one.npz", "u.h5", "u.mat"}) {
    INFO(name);
    const std::string n = name;
    const bool grid_less = n.ends_with(".npy") || n == "one.npz";
    const TableSet s = formats::read_table_set(dir / name, grid_less ? bare : formats::ConvertOptions{});
    if (grid_less) CHECK_THROWS_WITH(formats::read_table_set(dir / name),
                                     Catch::Contains("has no grid; write the sidecar"));
    REQUIRE(s.grid().shape() == std::vector<std::size_t>{7, 5});
    CHECK(std::memcmp(s.table(0).values.data(), expected.data(), 35 * 8) == 0);
  }
  const TableSet f32 = formats::read_table_set(dir / "s.npy", bare);
  CHECK(f32.table(0).values[9] == static_cast<double>(static_cast<float>(expected[9])));
  for (const char* name : {"u.npz", "u.h5", "u.mat"}) {
    INFO(name);
    const TableSet s = formats::read_table_set(dir / name);
    CHECK(s.grid().axis(0).lo == -1.0);
    CHECK(s.grid().axis(0).hi == 2.0);
    CHECK_FALSE(s.grid().axis(0).periodic);
    CHECK(s.grid().axis(1).periodic);
    CHECK(s.grid().axis(1).hi == Approx(2 * M_PI).epsilon(1e-15));
    CHECK(s.grid().axis(1).spacing() == Approx(2 * M_PI / 5).epsilon(1e-15));
  }
  // helperOC's convention (max = the last node) read the same from all three formats.
  const Grid h5 = formats::read_table_set(dir / "u.h5").grid();
  for (const char* name : {"u.npz", "u.mat"}) {
    INFO(name);
    const Grid g = formats::read_table_set(dir / name).grid();
    for (std::size_t k = 0; k < 2; ++k) {
      CHECK(g.axis(k).name == h5.axis(k).name);
      CHECK(g.axis(k).lo == h5.axis(k).lo);
      CHECK(g.axis(k).hi == h5.axis(k).hi);
      CHECK(g.axis(k).n == h5.axis(k).n);
      CHECK(g.axis(k).periodic == h5.axis(k).periodic);
    }
  }
  // The other convention (max = the period end, 2 pi) is refused with both readings.
  for (const char* name : {"end.npz", "end.h5"}) {
    INFO(name);
    CHECK_THROWS_WITH(formats::read_table_set(dir / name),
                      Catch::Contains("read as the last node") &&
                          Catch::Contains("gives [0, 7.85398) spacing 1.5708") &&
                          Catch::Contains("read as the period end [0, 6.28319) spacing 1.25664") &&
                          Catch::Contains("store max = 5.02655"));
  }
  const TableSet m = formats::read_table_set(dir / "u.mat");  // helperOC: tau -> parameter t
  REQUIRE(m.size() == 2);
  CHECK(m.parameter_names() == std::vector<std::string>{"t"});
  CHECK(m.parameters(1)[0] == 0.5);
  for (std::size_t i = 0; i < 35; ++i) REQUIRE(m.table(1).values[i] == 2 * expected[i]);
}
