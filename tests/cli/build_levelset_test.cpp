// `hjtab build` with solver = "levelset": the shipped air3D spec, switched to first order/Euler by
// --set, reproduces ToolboxLS's reference numbers (min -4.6488, 24732 of 102000 nodes negative).
#include <catch2/catch.hpp>
#include <algorithm>
#include <fstream>

#include "hjtab/formats/hjt.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

TEST_CASE("build: the level-set air3D spec matches the reference", "[cli][build][levelset]") {
  test::TempDir dir;
  const auto out = (dir / "air3d.hjt").string();
  const auto r = test::run_command(test::cli() + " build -q " + HJTAB_SOURCE_DIR +
                                   "/examples/air3d_levelset.toml -o " + out +
                                   " --set levelset.scheme=upwind1 --set levelset.integrator=euler");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const TableSet set = formats::read_hjt(out);
  REQUIRE(set.size() == 1);
  const auto& v = set.table(0).values;
  REQUIRE(v.size() == 102000);
  CHECK(*std::min_element(v.begin(), v.end()) == Approx(-4.6488).margin(1e-4));
  const auto negative = std::count_if(v.begin(), v.end(), [](double x) { return x < 0; });
  CHECK(std::abs(negative - 24732) <= 5);  // round-off at nodes next to zero, as in the solver test
  CHECK_THAT(set.table(0).metadata_json, Catch::Contains("\"solver\":\"levelset\""));
}

TEST_CASE("build: a level-set spec without a [levelset] table is refused by name", "[cli][build][levelset]") {
  test::TempDir dir;
  const auto spec = (dir / "s.toml").string();
  std::ofstream(spec) << "solver = \"levelset\"\n[grid]\naxes = [{ name = \"x\", lo = 0.0, hi = 1.0, n = 11 }]\n";
  const auto r = test::run_command(test::cli() + " build " + spec + " -o " + (dir / "o.hjt").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Catch::Contains("levelset"));
}
