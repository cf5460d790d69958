// `hjtab convert` end to end: a chain through every format returns the same values to the bit
// (checked by `query`), losses are reported, and errors are one line with no output left behind.
#include <catch2/catch.hpp>
#include <filesystem>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;

TEST_CASE("convert chains through every format and back without changing a value", "[cli][convert]") {
  TempDir dir;
  const auto src = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + src + " --speeds 0.5,2 --target 2,8 --radius 0.3").exit_code == 0);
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
  write_bytes(dir / "p.csv", {'1', '.', '2', '3', '4', ',', '5', '.', '6', '7', '8', '\n', '0', ',', '0', '\n'});
  const auto q = " --points " + (dir / "p.csv").string() + " --situation 1";
  const auto a = run_command(cli() + " query " + src + q, false);
  const auto b = run_command(cli() + " query " + back + q, false);
  REQUIRE(a.exit_code == 0);
  CHECK(a.out == b.out);
  CHECK(a.out.size() > 10);
  CHECK(std::filesystem::file_size(dir / "c.h5") > 0);

  auto r = run_command(cli() + " convert " + src + " " + (dir / "one.npy").string() + " --situation 1");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("sidecar"));
  CHECK(std::filesystem::exists(dir / "one.npy.json"));
}

TEST_CASE("convert errors are one line naming the file, and leave no output", "[cli][convert]") {
  TempDir dir;
  const auto src = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + src + " --speeds 0.5,2 --target 2,8 --radius 0.3").exit_code == 0);
  auto r = run_command(cli() + " convert " + src + " " + (dir / "all.npy").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Catch::Contains("all.npy") && Catch::Contains("one situation, this set has 2"));
  CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 1);
  write_bytes(dir / "junk.h5", {1, 2, 3, 4, 5, 6, 7, 8});
  r = run_command(cli() + " convert " + (dir / "junk.h5").string() + " " + (dir / "x.npz").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Catch::Contains("junk.h5") && Catch::Contains("not an HDF5 file"));
  r = run_command(cli() + " convert " + src + " " + (dir / "x.csv").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Catch::Contains("unknown extension"));
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), {}) == 2);  // s.hjt, junk.h5
  std::filesystem::remove(dir / "junk.h5");
}
