// `hjtab convert` end to end: a chain through every format returns the same values to the bit
// (checked by `query`), losses are reported, and errors are one line with no output left behind;
// a foreign array needs a stated grid, and the docs' numpy/h5py recipe runs.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "hjtab/formats/convert.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;

TEST_CASE("convert chains through every format and back without changing a value",
          "[cli][convert]") {
  TempDir dir;
  const auto src = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + src + " --speeds 0.5,2 --target 2,8 --radius 0.3")
              .exit_code == 0);
  std::string prev = src;
  for (const char* ext : {".npz", ".h5", ".mat", ".xml", ".txt", ".bin"}) {
    const auto next = (dir / (std::string("c") + ext)).string();
    const auto r = run_command(cli() + " convert " + prev + " " + next);
    INFO(r.out);
    REQUIRE(r.exit_code == 0);
    prev = next;
  }
  const auto back = (dir / "back.hjt").string();
  REQUIRE(run_command(cli() + " convert " + prev + " " + back).exit_code == 0);
  write_bytes(dir / "p.csv",
              {'1', '.', '2', '3', '4', ',', '5', '.', '6', '7', '8', '\n', '0', ',', '0', '\n'});
  const auto q = " --points " + (dir / "p.csv").string() + " --situation 1";
  const auto a = run_command(cli() + " query " + src + q, false);
  const auto b = run_command(cli() + " query " + back + q, false);
  REQUIRE(a.exit_code == 0);
  CHECK(a.out == b.out);
  CHECK(a.out.size() > 10);
  CHECK(std::filesystem::file_size(dir / "c.h5") > 0);

  auto r =
      run_command(cli() + " convert " + src + " " + (dir / "one.npy").string() + " --situation 1");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("sidecar"));
  CHECK(std::filesystem::exists(dir / "one.npy.json"));
}

TEST_CASE("convert errors are one line naming the file, and leave no output", "[cli][convert]") {
  TempDir dir;
  const auto src = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + src + " --speeds 0.5,2 --target 2,8 --radius 0.3")
              .exit_code == 0);
  auto r = run_command(cli() + " convert " + src + " " + (dir / "all.npy").string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("all.npy") && Catch::Contains("one situation, this set has 2"));
  CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 1);
  write_bytes(dir / "junk.h5", {1, 2, 3, 4, 5, 6, 7, 8});
  r = run_command(cli() + " convert " + (dir / "junk.h5").string() + " " +
                  (dir / "x.npz").string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("junk.h5") && Catch::Contains("not an HDF5 file"));
  r = run_command(cli() + " convert " + src + " " + (dir / "x.csv").string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("unknown extension"));
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), {}) == 2);  // s.hjt, junk.h5
  std::filesystem::remove(dir / "junk.h5");
}

namespace {
// The python block between the recipe markers of docs/formats.md.
std::string docs_recipe() {
  std::ifstream in(std::string(HJTAB_SOURCE_DIR) + "/docs/formats.md");
  const std::string doc{std::istreambuf_iterator<char>(in), {}};
  const auto begin = doc.find("<!-- recipe:begin -->\n```python\n");
  const auto end = doc.find("```\n<!-- recipe:end -->");
  REQUIRE(begin != std::string::npos);
  REQUIRE(end != std::string::npos);
  const auto start = begin + std::string("<!-- recipe:begin -->\n```python\n").size();
  return doc.substr(start, end - start);
}

std::string info_of(const std::string& file) {
  const auto r = run_command(cli() + " info " + file, false);
  REQUIRE(r.exit_code == 0);
  return r.out;
}
}  // namespace

TEST_CASE("convert refuses a bare numpy array with the sidecar to write; --grid states one",
          "[cli][convert]") {
  TempDir dir;
  const std::string d = dir.path().string();
  REQUIRE(run_command("/usr/bin/python3 -c \"import numpy as np; np.save('" + d +
                      "/v.npy', np.arange(41*24, dtype=float).reshape(41, 24))\"")
              .exit_code == 0);
  auto r = run_command(cli() + " convert " + d + "/v.npy " + d + "/v.hjt");
  CHECK(r.exit_code == 3);
  CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 1);
  CHECK_THAT(r.out, Catch::Contains(
                        "v.npy: the array (41 x 24) has no grid; write the sidecar " + d +
                        "/v.npy.json as {\"axes\":[{\"name\":\"x0\",\"lo\":0,\"hi\":1,\"n\":41},"
                        "{\"name\":\"x1\",\"lo\":0,\"hi\":1,\"n\":24}]}"));
  CHECK_THAT(r.out, Catch::Contains("--grid 'x0:0:1:41,x1:0:1:24' [--periodic NAME]"));
  CHECK_FALSE(std::filesystem::exists(dir / "v.hjt"));

  r = run_command(cli() + " convert " + d + "/v.npy " + d +
                  "/v.hjt --grid 'x:-2:2:41,theta:0:6.283185307179586:24' --periodic theta");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const auto info = info_of(d + "/v.hjt");
  CHECK_THAT(info, Catch::Contains("theta        [0, 6.28319) periodic  n = 24  spacing 0.261799"));
  CHECK_THAT(info, Catch::Contains("x            [-2, 2]  n = 41  spacing 0.1"));

  r = run_command(cli() + " convert " + d + "/v.npy " + d + "/w.hjt --grid 'x:-2:2:41'");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("--grid states a grid of 41 nodes, the array is 41 x 24"));
  r = run_command(cli() + " convert " + d + "/v.npy " + d + "/w.hjt --grid 'x:-2:2:41,y:0:1:1'");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("--grid: y n = 1, expected a whole number >= 2"));
  r = run_command(cli() + " convert " + d + "/v.hjt " + d + "/w.hjt --periodic x");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("apply to .npy .npz .h5 .mat inputs, not hjt"));
  // A typo in a sidecar is refused by name, not ignored.
  std::ofstream(dir / "v.npy.json")
      << R"({"axes":[{"lo":-2,"hi":2,"n":41},{"lo":0,"hi":6.283185307179586,"n":24,"periodc":true}]})";
  r = run_command(cli() + " convert " + d + "/v.npy " + d + "/w.hjt");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("v.npy.json: unknown key 'periodc' in axes[1]; allowed: name, "
                                    "lo, hi, n, periodic, unit"));
  CHECK_FALSE(std::filesystem::exists(dir / "w.hjt"));
}

TEST_CASE("the numpy/h5py recipe of docs/formats.md converts, both files to the same grid",
          "[cli][convert]") {
  TempDir dir;
  const std::string d = dir.path().string();
  std::ofstream(dir / "recipe.py") << docs_recipe();
  auto r = run_command("cd " + d + " && /usr/bin/python3 recipe.py");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  r = run_command(cli() + " convert " + d + "/v.npy " + d + "/v.hjt");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  r = run_command(cli() + " convert " + d + "/v.h5 " + d + "/v2.hjt");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const auto a = hjtab::formats::read_table_set(dir / "v.hjt"),
             b = hjtab::formats::read_table_set(dir / "v2.hjt");
  CHECK(a.grid().axis(0).name == "x");  // the sidecar names; the h5 has none (x0, x1)
  CHECK(a.grid().axis(1).name == "theta");
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(a.grid().axis(k).lo == b.grid().axis(k).lo);
    CHECK(a.grid().axis(k).hi == Approx(b.grid().axis(k).hi).epsilon(1e-15));
    CHECK(a.grid().axis(k).n == b.grid().axis(k).n);
    CHECK(a.grid().axis(k).periodic == b.grid().axis(k).periodic);
  }
  CHECK(a.grid().axis(1).periodic);
  CHECK(a.grid().axis(1).spacing() == Approx(2 * M_PI / 24).epsilon(1e-15));
  CHECK(a.table(0).values == b.table(0).values);
  CHECK(a.table(0).values[1] == Approx(1.0 + 0.1 * std::cos(2 * M_PI / 24)).epsilon(1e-15));
}
