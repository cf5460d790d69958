// Foreign arrays need a stated grid: a bare .npy is refused with the sidecar to write (and that
// sidecar, written as shown, is accepted), sidecars are strict, --grid/--periodic replace or mark
// axes, and a periodic bound written in the other convention is refused with both readings.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "hjtab/error.hpp"
#include "hjtab/formats/convert.hpp"
#include "hjtab/formats/npy.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {
// A 4 x 6 array written without a sidecar, as numpy.save would.
void write_bare(const std::filesystem::path& p) {
  std::vector<double> v(24);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.5 * static_cast<double>(i);
  TableSet set(Grid({{"a", 0, 1, 4, false, ""}, {"b", 0, 1, 6, false, ""}}), {});
  set.add({}, Table(set.grid(), v));
  formats::write_npy(p, set, {formats::ValueType::kFloat64, 1, false, false, false});
}

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

std::string error_of(const std::filesystem::path& p, const formats::ConvertOptions& o = {}) {
  try {
    formats::read_table_set(p, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("a bare .npy is refused with the sidecar to write, which then reads", "[formats][grid]") {
  test::TempDir dir;
  const auto npy = dir / "v.npy";
  write_bare(npy);
  const std::string msg = error_of(npy);
  INFO(msg);
  CHECK(msg.find('\n') == std::string::npos);
  const std::string shown =
      R"({"axes":[{"name":"x0","lo":0,"hi":1,"n":4},{"name":"x1","lo":0,"hi":1,"n":6}]})";
  CHECK_THAT(msg, Catch::Contains("(4 x 6) has no grid; write the sidecar " + npy.string() +
                                  ".json as " + shown));
  CHECK_THAT(msg, Catch::Contains("--grid 'x0:0:1:4,x1:0:1:6'"));
  write_text(dir / "v.npy.json", shown);  // exactly what the message shows
  const TableSet s = formats::read_table_set(npy);
  CHECK(s.grid().axis(1).name == "x1");
  CHECK(s.grid().axis(1).n == 6);
  CHECK(s.grid().axis(1).hi == 1.0);
  CHECK(s.table(0).values[23] == 11.5);
}

TEST_CASE("sidecars are strict: unknown keys, types and ranges", "[formats][grid]") {
  test::TempDir dir;
  const auto npy = dir / "v.npy";
  write_bare(npy);
  const std::string x = R"({"name":"x","lo":0,"hi":1,"n":4},)";
  struct Case {
    std::string sidecar, message;
  };
  const std::vector<Case> cases = {
      {R"({"axes":[)" + x + R"({"name":"th","lo":0,"hi":6.283185307179586,"n":6,"periodc":true}]})",
       "unknown key 'periodc' in axes[1]; allowed: name, lo, hi, n, periodic, unit"},
      {R"({"axis":[]})", "hjtab description has no 'axes' array"},
      {R"({"axes":[)" + x + R"({"lo":0,"hi":1,"n":6}],"metdata":{}})",
       "unknown key 'metdata'; allowed: hjtab_layout, axes, parameter_names, parameters, metadata, "
       "situation_metadata, outside_slope"},
      {R"({"axes":[)" + x + R"({"lo":0,"hi":1,"n":"6"}]})",
       "field 'axes[1].n' = \"6\", expected a whole number >= 2"},
      {R"({"axes":[)" + x + R"({"lo":0,"hi":1,"n":6.0}]})", "expected a whole number >= 2"},
      {R"({"axes":[)" + x + R"({"lo":0,"hi":1,"n":1}]})",
       "field 'axes[1].n' = 1, expected a whole number >= 2"},
      {R"({"axes":[)" + x + R"({"lo":"0","hi":1,"n":6}]})",
       "field 'axes[1].lo' = \"0\", expected a finite number"},
      {R"({"axes":[)" + x + R"({"lo":0,"hi":1e999,"n":6}]})",  // JSON has no infinity
       "field 'sidecar' is not a JSON object"},
      {R"({"axes":[)" + x + R"({"lo":2,"hi":1,"n":6}]})", "lo = 2 must be less than hi = 1"},
      {R"({"axes":[)" + x + R"({"lo":0,"hi":1,"n":6,"periodic":1}]})",
       "field 'axes[1].periodic' = 1, expected true or false"},
      {R"({"axes":[)" + x + R"({"lo":0,"hi":1,"n":6,"name":7}]})",
       "field 'axes[1].name' = 7, expected a string"},
      {R"({"axes":[)" + x + R"(7]})", "field 'axes[1]' is not a JSON object"},
      {R"({"axes":[)" + x + R"({"hi":1,"n":6}]})", "field 'axes[1]' has no 'lo'"},
      {R"({"axes":[)" + x + R"({"lo":0,"hi":1,"n":7}]})",
       "states a grid of 4 x 7 nodes, the array is 4 x 6"},
      {R"({"axes":[)" + x + R"({"lo":0,"hi":1,"n":6}],"hjtab_layout":2})",
       "field 'hjtab_layout' = 2, expected 1"},
      // hi = the last node of a 2 pi period: the sidecar's convention is the period end
      {R"({"axes":[)" + x +
           R"({"name":"th","lo":0,"hi":5.235987755982989,"n":6,"periodic":true}]})",
       "hi = 5.23599 read as the period end (the convention of sidecars and --grid) gives [0, "
       "5.23599) spacing 0.872665, read as the last node [0, 6.28319) spacing 1.0472; state hi = "
       "6.28319 (the period end)"},
  };
  for (const auto& c : cases) {
    INFO(c.sidecar);
    write_text(dir / "v.npy.json", c.sidecar);
    const std::string msg = error_of(npy);
    CHECK_THAT(msg, Catch::Contains(c.message));
    CHECK_THAT(msg, Catch::Contains("v.npy"));
  }
  write_text(
      dir / "v.npy.json",
      R"({"axes":[)" + x +
          R"({"name":"th","lo":0,"hi":6.283185307179586,"n":6,"periodic":true,"unit":"rad"}],)"
          R"("metadata":{"source":"mine"},"outside_slope":0.5})");
  const TableSet s = formats::read_table_set(npy);
  CHECK(s.grid().axis(1).periodic);
  CHECK(s.grid().axis(1).spacing() == Approx(M_PI / 3).epsilon(1e-15));
  CHECK(s.grid().axis(1).unit == "rad");
  CHECK(s.outside_slope == 0.5);
  CHECK_THAT(s.metadata_json, Catch::Contains("mine"));
}

TEST_CASE("options --grid and --periodic state or amend a foreign grid", "[formats][grid]") {
  test::TempDir dir;
  const auto npy = dir / "v.npy";
  write_bare(npy);
  formats::ConvertOptions o;
  o.grid = formats::parse_foreign_grid("x:-2:2:4,th:0:6.283185307179586:6", "th");
  const TableSet s = formats::read_table_set(npy, o);
  CHECK(s.grid().axis(0).name == "x");
  CHECK(s.grid().axis(0).lo == -2.0);
  CHECK_FALSE(s.grid().axis(0).periodic);
  CHECK(s.grid().axis(1).periodic);
  CHECK(s.grid().axis(1).hi == Approx(2 * M_PI).epsilon(1e-15));

  // --periodic alone amends the sidecar's axes (by name)
  write_text(dir / "v.npy.json",
             R"({"axes":[{"name":"x","lo":0,"hi":1,"n":4},{"name":"th","lo":0,"hi":360,"n":6}]})");
  formats::ConvertOptions p;
  p.grid = formats::parse_foreign_grid("", "th");
  CHECK(formats::read_table_set(npy, p).grid().axis(1).spacing() == 60.0);
  p.grid = formats::parse_foreign_grid("", "phi");
  CHECK_THAT(error_of(npy, p), Catch::Contains("--periodic phi: no such axis; the axes are x, th"));

  o.grid = formats::parse_foreign_grid("x:-2:2:4,y:0:1:5", "");
  CHECK_THAT(error_of(npy, o),
             Catch::Contains("--grid states a grid of 4 x 5 nodes, the array is 4 x 6"));

  auto bad = [](const std::string& g, const std::string& per) {
    try {
      formats::parse_foreign_grid(g, per);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(bad("x:0:1", ""), Catch::Contains("'x:0:1' is not NAME:LO:HI:N"));
  CHECK_THAT(bad("x:0:1:1", ""), Catch::Contains("x n = 1, expected a whole number >= 2"));
  CHECK_THAT(bad("x:0:1:4.5", ""), Catch::Contains("expected a whole number >= 2"));
  CHECK_THAT(bad("x:1:0:4", ""), Catch::Contains("lo = 1 must be less than hi = 0"));
  CHECK_THAT(bad("x:0:nan:4", ""), Catch::Contains("x hi = 'nan' is not a finite number"));
  CHECK_THAT(bad("x:0:1:4,x:0:1:4", ""), Catch::Contains("axis 'x' is named twice"));
  CHECK_THAT(bad("", "a,,b"), Catch::Contains("--periodic: an empty axis name"));

  // our own files carry their grid: --grid is refused for them
  write_text(
      dir / "v.npy.json",
      R"({"axes":[{"name":"x","lo":0,"hi":1,"n":4},{"name":"th","lo":0,"hi":360,"n":6,"periodic":true}]})");
  const TableSet periodic = formats::read_table_set(npy);
  for (const char* name : {"ours.hjt", "ours.h5", "ours.npz"})
    formats::write_table_set(dir / name, periodic);
  o.grid = formats::parse_foreign_grid("x:-2:2:4,th:0:1:6", "");
  CHECK_THAT(error_of(dir / "ours.hjt", o), Catch::Contains("apply to .npy .npz .h5 .mat inputs"));
  CHECK_THAT(error_of(dir / "ours.h5", o), Catch::Contains("carries hjtab's own grid description"));

  // Read as foreign arrays (--var skips the description), our h5/npz grid fields give the same
  // grid: grid_max is the last node (300 of a 360 period), read the helperOC way.
  for (const char* name : {"ours.h5", "ours.npz"}) {
    INFO(name);
    formats::ConvertOptions var;
    var.variable = std::string(name) == "ours.h5" ? "situation_0" : "value_0";
    const Grid g = formats::read_table_set(dir / name, var).grid();
    CHECK(g.axis(1).periodic);
    CHECK(g.axis(1).hi == 360.0);
    CHECK(g.axis(0).hi == 1.0);
    write_text(dir / (std::string(name) + ".json"), R"({"axes":[]})");
    CHECK_THAT(error_of(dir / name, var),
               Catch::Contains("has its own grid") && Catch::Contains("and a sidecar"));
  }
}
