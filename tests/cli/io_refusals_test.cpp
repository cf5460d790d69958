// Refusals of the CLI's I/O before any work: unusable output paths for every subcommand that
// writes, malformed query CSV, deep METADATA, control characters in names, and no empty
// checkpoint folder after a build that failed on a full disk.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;

namespace {

// Minimum time to a disk; a few seconds to solve, so a refusal after solving would show.
const char* kSpec = R"(
title = "disk"
[model]
name = "integrator2d"
vmax = 1.0
[grid]
axes = [ { name = "x", lo = -1.0, hi = 1.0, n = 41 }, { name = "y", lo = -1.0, hi = 1.0, n = 41 } ]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.25 }
[solver_options]
controls = [2, 48]
tolerance = 1e-10
)";

std::size_t lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}
std::size_t entries(const std::filesystem::path& d) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(d), {}));
}
std::string sample(const TempDir& dir) {
  const auto src = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + src + " --speeds 0.5,2").exit_code == 0);
  return src;
}

}  // namespace

TEST_CASE("build -o DIR is refused before solving, leaving nothing", "[cli][io]") {
  TempDir dir;
  std::ofstream(dir / "s.toml") << kSpec;
  std::filesystem::create_directory(dir / "out");
  const auto r =
      run_command(cli() + " build " + (dir / "s.toml").string() + " -o " + (dir / "out").string());
  INFO(r.out);
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Catch::StartsWith("hjtab: error: ") &&
                        Catch::Contains("out: is a directory; give a file name"));
  CHECK(lines(r.out) == 1);  // no progress line: nothing was solved
  CHECK_FALSE(std::filesystem::exists(dir / "out.parts"));
  CHECK(entries(dir.path()) == 2);
  const auto m = run_command(cli() + " build " + (dir / "s.toml").string() + " -o " +
                             (dir / "no" / "t.hjt").string());
  CHECK(m.exit_code == 4);
  CHECK_THAT(m.out, Catch::Contains("does not exist; create it first (mkdir -p"));
  CHECK(lines(m.out) == 1);
  const auto p = run_command(cli() + " build " + (dir / "s.toml").string() + " -o /proc/t.hjt");
  CHECK(p.exit_code == 4);
  CHECK_THAT(p.out, Catch::Contains("cannot create files in /proc"));
}

TEST_CASE("every writing subcommand refuses an unusable output first", "[cli][io]") {
  TempDir dir;
  const auto src = sample(dir);
  std::filesystem::create_directory(dir / "d");
  const auto d = (dir / "d").string();
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {" compress " + src + " --tol 0.01 -o " + d, "d: is a directory"},
      {" convert " + src + " " + d + ".npz", ""},  // placeholder replaced below
      {" sample -o " + d, "d: is a directory"},
      {" cloud " + src + " -o " + d + " --model integrator2d --horizon 0.5 --levels 2,9",
       "d: is a directory"},
      {" report " + src + " -o " + src, "exists and is not a folder"},
      {" simulate " + std::string(HJTAB_SOURCE_DIR) + "/examples/fig5_obstacles.toml -o " + src,
       "exists and is not a folder"},
      {" demo -o " + src, "exists and is not a folder"},
  };
  std::filesystem::create_directory(dir / "d.npz");
  for (auto c : cases) {
    if (c.expect.empty()) c.expect = "d.npz: is a directory";
    const auto r = run_command(cli() + c.args);
    INFO(c.args << "\n" << r.out);
    CHECK(r.exit_code == 4);
    CHECK_THAT(r.out, Catch::Contains(c.expect));
    CHECK(lines(r.out) == 1);
  }
  auto r = run_command(cli() + " convert " + src + " " + (dir / "x" / "y.mat").string());
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Catch::Contains("does not exist; create it first"));
  std::filesystem::create_directory(dir / "one.npy.json");  // the sidecar's name
  r = run_command(cli() + " convert " + src + " --situation 0 " + (dir / "one.npy").string());
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Catch::Contains("one.npy.json: is a directory"));
  CHECK(entries(dir.path()) == 4);  // s.hjt, d, d.npz, one.npy.json: nothing left behind
}

TEST_CASE("a build that fails on a full disk leaves no empty .parts folder", "[cli][io]") {
  TempDir dir;
  std::ofstream(dir / "s.toml") << kSpec;
  // Files may not grow past 1 block and SIGXFSZ is ignored: writes fail as on a full disk.
  const auto r = run_command("sh -c 'ulimit -f 1; trap \"\" XFSZ; exec " + cli() + " build -q " +
                             (dir / "s.toml").string() + " -o " + (dir / "t.hjt").string() + "'");
  INFO(r.out);
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Catch::Contains("t.hjt.parts"));
  CHECK_FALSE(std::filesystem::exists(dir / "t.hjt.parts"));
  CHECK_FALSE(std::filesystem::exists(dir / "t.hjt"));
  CHECK(entries(dir.path()) == 1);
}

TEST_CASE("query refuses lines that are not numbers and an input with no point", "[cli][io]") {
  TempDir dir;
  const auto src = sample(dir);
  const auto q = [&](const std::string& csv) {
    std::ofstream(dir / "p.csv") << csv;
    return run_command(cli() + " query " + src + " --points " + (dir / "p.csv").string() + " --situation 0");
  };
  auto r = q("1;2\n3;4\n");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("p.csv:1: field '1;2' is not a number (expected numbers "
                                    "separated by commas)"));
  r = q("x,y\n");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("p.csv: no point read"));
  r = q("x,y\n1,2\nx,y\n");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("p.csv:3: field 'x' is not a number"));
  r = q("inf,2\n");  // a number, not a header: the runtime refuses it
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("p.csv:1: ") && !Catch::Contains("no point read"));
  r = q("# states\nx,y\n1,2\n");
  CHECK(r.exit_code == 0);
  CHECK(lines(r.out) == 1);
}

TEST_CASE("info refuses deep METADATA and escapes control characters in names", "[cli][io]") {
  TempDir dir;
  Grid g({{"x\x1b[31m\x07", 0, 1, 3, false, "m\x1b"}, {"y", 0, 1, 2, false, ""}});
  TableSet set(g, {"p\x1b"});
  set.add({1.0}, Table(g, std::vector<double>(6, 1.0)));
  set.metadata_json = "{\"note\":\"bell\\u0007\"}";
  formats::write_hjt(dir / "c.hjt", set);
  auto r = run_command(cli() + " info " + (dir / "c.hjt").string(), false);
  INFO(r.out);
  CHECK(r.exit_code == 0);
  CHECK(r.out.find('\x1b') == std::string::npos);
  CHECK(r.out.find('\x07') == std::string::npos);
  CHECK_THAT(r.out, Catch::Contains("x\\x1b[31m\\x07") && Catch::Contains("m\\x1b"));

  auto sections = formats::table_set_sections(set);
  const std::string deep = "{\"situations\":[{}],\"metadata\":" + std::string(100000, '[') +
                           std::string(100000, ']') + "}";
  sections.front().payload.assign(deep.begin(), deep.end());
  formats::write_container(dir / "deep.hjt", sections);
  const std::string deep_file = (dir / "deep.hjt").string();
  for (const std::string& args :
       {" info " + deep_file, " info --json " + deep_file,
        " convert " + deep_file + " " + (dir / "o.npz").string(),
        " compress " + deep_file + " --tol 0.1 -o " + (dir / "o.hjt").string()}) {
    r = run_command(cli() + args);
    INFO(args << r.out);
    CHECK(r.exit_code == 3);
    CHECK_THAT(r.out, Catch::Contains("deep.hjt: METADATA: JSON nested deeper than 64 levels"));
    CHECK(lines(r.out) == 1);
  }
}
