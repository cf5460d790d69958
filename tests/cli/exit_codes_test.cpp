// The exit code of each error class (docs/cli.md) through the hjtab binary, with its one line,
// and the mapping of exit_codes.hpp itself for the classes a command line cannot reach.
#include "exit_codes.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <new>
#include <stdexcept>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;
using hjtab::Error;
using hjtab::ErrorCode;

namespace {

// Minimum time to a disk on 11 x 11 nodes: solved in well under a second.
const char* kSpec = R"(
[model]
name = "integrator2d"
vmax = 1.0
[grid]
axes = [ { name = "x", lo = -1.0, hi = 1.0, n = 11 }, { name = "y", lo = -1.0, hi = 1.0, n = 11 } ]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.25 }
)";

std::string spec(const TempDir& dir, const std::string& model = "integrator2d") {
  std::string text = kSpec;
  text.replace(text.find("integrator2d"), 12, model);
  const auto file = (dir / (model + ".toml")).string();
  std::ofstream(file) << text;
  return file;
}

std::size_t lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

std::string sample(const TempDir& dir) {
  const auto file = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + file + " --speeds 1").exit_code == 0);
  return file;
}

template <class E>
hjtab::cli::Failure failure_of(const E& e) {
  try {
    throw e;
  } catch (...) {
    return hjtab::cli::current_failure();
  }
}

}  // namespace

TEST_CASE("exit 2: a command line that does not parse, one usage line", "[cli][exit]") {
  auto r = run_command(cli() + " info t.hjt --frobnicate");
  CHECK(r.exit_code == 2);
  CHECK(
      r.out ==
      "hjtab: usage: The following argument was not expected: --frobnicate (hjtab info --help)\n");
  r = run_command(cli() + " info");
  CHECK(r.exit_code == 2);
  CHECK(r.out == "hjtab: usage: FILE is required (hjtab info --help)\n");
  r = run_command(cli() + " frobnicate");  // CLI11 names no unknown subcommand
  CHECK(r.exit_code == 2);
  CHECK(r.out == "hjtab: usage: A subcommand is required (hjtab --help)\n");
  r = run_command(cli());
  CHECK(r.exit_code == 2);
  CHECK(r.out == "hjtab: usage: A subcommand is required (hjtab --help)\n");
  r = run_command(cli() + " trajectory t.hjt -o t.csv");  // --from missing
  CHECK(r.exit_code == 2);
  CHECK(r.out == "hjtab: usage: --from is required (hjtab trajectory --help)\n");
  r = run_command(cli() + " convert a.hjt b.mat --mat-version 6");  // not one of the choices
  CHECK(r.exit_code == 2);
  CHECK(r.out == "hjtab: usage: --mat-version: 6 not in {5,7.3} (hjtab convert --help)\n");
}

TEST_CASE("exit 3: a spec or a file refused, one error line", "[cli][exit]") {
  TempDir dir;
  const auto bad = spec(dir, "teleporter");
  auto r = run_command(cli() + " build " + bad + " -o " + (dir / "t.hjt").string());
  CHECK(r.exit_code == 3);
  CHECK(r.out ==
        "hjtab: error: " + bad +
            ": field 'model.name': found \"teleporter\", expected one of \"integrator2d\", "
            "\"integrator3d\", \"unicycle\", \"dubins\", \"double_integrator\", "
            "\"auv3dof\", \"auv_kinematic\", \"custom\"\n");
  CHECK_FALSE(std::filesystem::exists(dir / "t.hjt"));

  const auto file = sample(dir);
  auto bytes = read_bytes(file);
  bytes[bytes.size() / 2] ^= 0xFF;  // inside a VALUES payload
  write_bytes(dir / "bad.hjt", bytes);
  r = run_command(cli() + " info " + (dir / "bad.hjt").string());
  CHECK(r.exit_code == 3);
  CHECK(lines(r.out) == 1);
  CHECK_THAT(r.out, Catch::StartsWith("hjtab: error: ") && Catch::Contains("checksum"));

  r = run_command(cli() + " query " + file + " --points " + bad +
                  " --situation 7");  // a value of a flag the table refuses
  CHECK(r.exit_code == 3);
  CHECK(r.out == "hjtab: error: --situation 7: " + file + " has 1 situation (index 0)\n");
}

TEST_CASE("exit 4: a file that cannot be read or written, one error line", "[cli][exit]") {
  TempDir dir;
  auto r = run_command(cli() + " info " + (dir / "missing.hjt").string());
  CHECK(r.exit_code == 4);
  CHECK(lines(r.out) == 1);
  CHECK_THAT(r.out, Catch::StartsWith("hjtab: error: " + (dir / "missing.hjt").string()));

  r = run_command(cli() + " sample -o " + (dir / "no" / "s.hjt").string());  // no such folder
  CHECK(r.exit_code == 4);
  CHECK(lines(r.out) == 1);
  CHECK_THAT(r.out, Catch::StartsWith("hjtab: error: ") && Catch::Contains("does not exist"));

  r = run_command(cli() + " sample -o /proc/s.hjt");  // a folder no file can be created in
  CHECK(r.exit_code == 4);
  CHECK(lines(r.out) == 1);
  CHECK_THAT(r.out, Catch::StartsWith("hjtab: error: /proc/s.hjt"));
  CHECK_FALSE(std::filesystem::exists(dir / "no"));
}

TEST_CASE("exit 5: the job ran, wrote its outputs and missed its goal", "[cli][exit]") {
  TempDir dir;
  const auto file = (dir / "t.hjt").string(), csv = (dir / "t.csv").string();
  REQUIRE(run_command(cli() + " build -q " + spec(dir) + " -o " + file).exit_code == 0);
  // From (0.9, 0.9) the target is about 1 s away at speed 1.
  const auto r = run_command(cli() + " trajectory " + file +
                             " --from 0.9,0.9 --t-max 0.2 --no-plot -o " + csv);
  CHECK(r.exit_code == 5);
  CHECK(lines(r.out) == 1);
  CHECK_THAT(r.out, Catch::StartsWith("hjtab: trajectory: stopped at the time limit t = ") &&
                        Catch::EndsWith("; wrote " + csv + "\n"));
  CHECK(std::filesystem::file_size(csv) > 0);
}

TEST_CASE("exit 6: a solve that failed, one error line", "[cli][exit]") {
  TempDir dir;
  const auto r = run_command("HJTAB_TEST_FAIL_SITUATION=0 " + cli() + " build -q " + spec(dir) +
                             " -o " + (dir / "t.hjt").string());
  CHECK(r.exit_code == 6);
  CHECK(r.out == "hjtab: error: failure injected by HJTAB_TEST_FAIL_SITUATION=0 (test hook)\n");
  CHECK_FALSE(std::filesystem::exists(dir / "t.hjt"));
}

TEST_CASE("hjtab --help lists the exit codes", "[cli][exit]") {
  const auto r = run_command(cli() + " --help");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("Exit codes (docs/cli.md):\n  0  success\n  2  usage") &&
                        Catch::Contains("\n  3  bad input") && Catch::Contains("\n  4  I/O") &&
                        Catch::Contains("\n  5  goal not met") &&
                        Catch::Contains("\n  6  numerical") &&
                        Catch::Contains("\n 70  internal error") &&
                        Catch::Contains("\n 71  out of memory"));
}

TEST_CASE("exit codes: every ErrorCode and the standard exceptions", "[cli][exit]") {
  using namespace hjtab::cli;
  CHECK(exit_code(ErrorCode::kInvalidArgument) == 3);
  CHECK(exit_code(ErrorCode::kInvalidSpec) == 3);
  CHECK(exit_code(ErrorCode::kFormat) == 3);
  CHECK(exit_code(ErrorCode::kUnsupported) == 3);
  CHECK(exit_code(ErrorCode::kIo) == 4);
  CHECK(exit_code(ErrorCode::kNumerical) == 6);

  auto f = failure_of(Error(ErrorCode::kIo, "a.hjt: cannot open"));
  CHECK(f.code == 4);
  CHECK(std::string(f.kind) == "error");
  CHECK(f.message == "a.hjt: cannot open");
  f = failure_of(hjtab::RankError(ErrorCode::kFormat, "rank 1: torn"));
  CHECK(f.code == 3);
  f = failure_of(std::bad_alloc());
  CHECK(f.code == 71);
  CHECK(f.message == "out of memory (std::bad_alloc)");
  f = failure_of(std::filesystem::filesystem_error(
      "cannot create", std::make_error_code(std::errc::no_space_on_device)));
  CHECK(f.code == 4);
  f = failure_of(std::logic_error("index out of range"));
  CHECK(f.code == 70);
  CHECK(std::string(f.kind) == "internal error");
  CHECK(f.message == "index out of range");
  f = failure_of(42);
  CHECK(f.code == 70);
}
