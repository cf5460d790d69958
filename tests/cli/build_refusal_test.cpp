// `hjtab build` refuses bad specs and oversized builds before any solve (issue 23: F4, F6, F9,
// F11): one line naming the file, field and value, exit 3 (bad input) within seconds, no output.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;

namespace {

std::string spec(const std::string& axes, const std::string& extra = "") {
  return R"(
[model]
name = "integrator2d"
[grid]
axes = [ )" +
         axes + R"( ]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.25 }
[solver_options]
controls = [2, 8]
)" + extra;
}

const std::string kSmall =
    R"({ name = "x", lo = -1.0, hi = 1.0, n = 11 }, { name = "y", lo = -1.0, hi = 1.0, n = 11 })";
const std::string kHuge = R"({ name = "x", lo = -1.0, hi = 1.0, n = 1000000 }, )"
                          R"({ name = "y", lo = -1.0, hi = 1.0, n = 1000000 })";

struct Refusal {
  CommandResult r;
  double seconds = 0;
  bool output_exists = false;
};

Refusal build(const TempDir& dir, const std::string& text, const std::string& flags = "") {
  std::ofstream(dir / "s.toml") << text;
  const auto out = dir / "out.hjt";
  const auto t0 = std::chrono::steady_clock::now();
  Refusal f;
  f.r = run_command(cli() + " build " + (dir / "s.toml").string() + " -o " + out.string() + " -q " +
                    flags);
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f.output_exists =
      std::filesystem::exists(out) || std::filesystem::exists(out.string() + ".parts");
  return f;
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

TEST_CASE("build refuses a solve larger than --max-memory before allocating",
          "[cli][build_refusal]") {
  TempDir dir;
  const Refusal f = build(dir, spec(kHuge), "--max-memory 16G");
  CHECK(f.r.exit_code == 3);
  CHECK_THAT(f.r.out, Catch::StartsWith("hjtab: error: ") &&
                          Catch::Contains("s.toml: situation 1 of 1: the solve needs about ") &&
                          Catch::Contains("(grid 1e+12 nodes x ") &&
                          Catch::Contains("more than --max-memory 16.0 GiB"));
  CHECK_THAT(f.r.out, !Catch::Contains("bad_alloc"));
  CHECK(lines(f.r.out) == 1);
  CHECK(!f.output_exists);
  CHECK(f.seconds < 10);
  // The default limit is the machine's physical memory, far below 1e12 nodes' needs.
  const Refusal d = build(dir, spec(kHuge));
  CHECK(d.r.exit_code == 3);
  CHECK_THAT(d.r.out, Catch::Contains("more than --max-memory "));
  CHECK(!d.output_exists);
  // 1e9 x 1e9 control samples.
  const Refusal c =
      build(dir, spec(kSmall), "--set 'solver_options.controls=[1000000000, 1000000000]'");
  CHECK(c.r.exit_code == 3);
  CHECK_THAT(c.r.out, Catch::Contains("1e+18 controls x ") && !Catch::Contains("bad_alloc"));
  CHECK(!c.output_exists);
}

TEST_CASE("build refuses a malformed --max-memory", "[cli][build_refusal]") {
  TempDir dir;
  const Refusal f = build(dir, spec(kSmall), "--max-memory 12Q");
  CHECK(f.r.exit_code == 3);
  CHECK_THAT(f.r.out, Catch::Contains("hjtab: error: --max-memory '12Q': expected a size such as "
                                      "4G, 512M or 1000000 (bytes)"));
  CHECK(!f.output_exists);
}

TEST_CASE("build refuses nan, degenerate spacing and bad sweeps before solving",
          "[cli][build_refusal]") {
  TempDir dir;
  const Refusal nan = build(dir, spec(kSmall), "--set 'problem.target.center=[nan, 0.0]'");
  CHECK(nan.r.exit_code == 3);
  CHECK(nan.r.out == "hjtab: error: " + (dir / "s.toml").string() +
                         ": field 'problem.target.center[0]': found nan, expected a finite "
                         "number\n");
  CHECK(!nan.output_exists);

  const Refusal inf = build(dir, spec(R"({ name = "x", lo = -1e308, hi = 1e308, n = 11 }, )"
                                      R"({ name = "y", lo = -1.0, hi = 1.0, n = 11 })"));
  CHECK(inf.r.exit_code == 3);
  CHECK_THAT(inf.r.out, Catch::Contains("field 'grid.axes[0]': axis 'x': spacing") &&
                            Catch::Contains("is infinite"));
  CHECK(!inf.output_exists);

  const Refusal twice =
      build(dir, spec(kSmall,
                      "[[sweep]]\nkey = \"model.vmax\"\nvalues = [1.0, 2.0]\n"
                      "[[sweep]]\nkey = \"model.vmax\"\nname = \"v2\"\nvalues = [3.0]\n"));
  CHECK(twice.r.exit_code == 3);
  CHECK_THAT(twice.r.out, Catch::Contains("field 'sweep[1].key': found \"model.vmax\", expected "
                                          "a key no other sweep has"));
  CHECK(!twice.output_exists);

  const Refusal grid =
      build(dir, spec(kSmall, "[[sweep]]\nkey = \"grid.axes[0].n\"\nvalues = [11, 2.5]\n"));
  CHECK(grid.r.exit_code == 3);
  CHECK_THAT(grid.r.out, Catch::Contains("field 'sweep[0].key': found \"grid.axes[0].n\""));
  CHECK(!grid.output_exists);

  // 20 x 5581 x 8681 x 49477 x 384773 = 2^64 + 4 (it wrapped to 4 situations and exited 0):
  // refused at the third sweep, before the product can wrap.
  auto values = [](std::size_t n) {
    std::string s = "[";
    for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + std::to_string(i + 1) + ".0";
    return s + "]";
  };
  const Refusal many = build(
      dir, spec(kSmall,
                "[[sweep]]\nkey = \"model.vmax\"\nvalues = " + values(20) +
                    "\n[[sweep]]\nkey = \"problem.target.radius\"\nvalues = " + values(5581) +
                    "\n[[sweep]]\nkey = \"problem.exit_cost\"\nvalues = " + values(8681) +
                    "\n[[sweep]]\nkey = \"problem.time_cap\"\nvalues = " + values(49477) +
                    "\n[[sweep]]\nkey = \"solver_options.tolerance\"\nvalues = " + values(384773) +
                    "\n"));
  CHECK(many.r.exit_code == 3);
  CHECK_THAT(many.r.out, Catch::Contains("field 'sweep[2].values': found 8681 values after "
                                         "111620 situations"));
  CHECK(!many.output_exists);
  CHECK(many.seconds < 10);
}
