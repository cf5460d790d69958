// The nesting bound every TOML reader checks before toml++ parses (issue 23, F8): deep table
// headers, dotted keys, arrays and inline tables are refused fast, with the file and the line.
#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/hjb/levelset/spec.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/hjb/toml_limits.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace {

using hjtab::Error;
using hjtab::ErrorCode;
using hjtab::hjb::check_toml_depth;
using hjtab::hjb::kMaxTomlDepth;

const std::string kSpec = R"(solver = "semi_lagrangian"
[model]
name = "unicycle"
[grid]
axes = [{ name = "x", lo = 0.0, hi = 1.0, n = 3 }, { name = "y", lo = 0.0, hi = 1.0, n = 3 },
        { name = "psi", lo = -3.14159, hi = 3.14159, n = 4, periodic = true }]
[problem]
kind = "minimum_time"
target = { center = [0.5, 0.5], radius = 0.3 }
)";

std::string dotted(std::size_t parts) {
  std::string k = "a";
  for (std::size_t i = 1; i < parts; ++i) k += ".a";
  return k;
}

std::string refusal(const std::string& text, const std::string& source) {
  try {
    check_toml_depth(text, source);
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::kInvalidSpec);
    return e.what();
  }
  return "";
}

std::string message_at(const std::string& source, int line) {
  return source + ":" + std::to_string(line) +
         ": tables, dotted keys, arrays and inline tables nest deeper than 64 levels";
}

}  // namespace

TEST_CASE("spec limits: a 100000-part table header is refused at once, naming file and line",
          "[hjb][spec_limits]") {
  const std::string text = kSpec + "\n[" + dotted(100000) + "]\nx = 1\n";
  REQUIRE(text.size() > 200000);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    hjtab::hjb::plan_build(text, "deep.toml");
    FAIL("plan_build accepted a 100000-part header");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::kInvalidSpec);
    CHECK(std::string(e.what()) == message_at("deep.toml", 11));
  }
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));  // was a segfault or 44 s
}

TEST_CASE("spec limits: 64 levels pass, 65 are refused, for each kind of nesting",
          "[hjb][spec_limits]") {
  const int n = kMaxTomlDepth;
  // [a...a] holds n tables; [[a...a]] one more (the array); k = v adds parts - 1 tables.
  CHECK(refusal("[" + dotted(n) + "]\n", "s") == "");
  CHECK(refusal("[" + dotted(n + 1) + "]\n", "s") == message_at("s", 1));
  CHECK(refusal("[[" + dotted(n - 1) + "]]\n", "s") == "");
  CHECK(refusal("[[" + dotted(n) + "]]\n", "s") == message_at("s", 1));
  CHECK(refusal("\n" + dotted(n + 1) + " = 1\n", "s") == "");
  CHECK(refusal("\n" + dotted(n + 2) + " = 1\n", "s") == message_at("s", 2));
  CHECK(refusal("[" + dotted(32) + "]\n" + dotted(33) + " = 1\n", "s") == "");
  CHECK(refusal("[" + dotted(32) + "]\n" + dotted(34) + " = 1\n", "s") == message_at("s", 2));
  const auto arrays = [](int k) { return "v = " + std::string(k, '[') + std::string(k, ']'); };
  CHECK(refusal(arrays(n), "s") == "");
  CHECK(refusal(arrays(n + 1), "s") == message_at("s", 1));
  const auto inline_tables = [](int k) {
    std::string v = "v = ";
    for (int i = 1; i < k; ++i) v += "{ a = ";
    return v + "{}" + std::string(static_cast<std::size_t>(k - 1), '}');
  };
  CHECK(refusal(inline_tables(n), "s") == "");
  CHECK(refusal(inline_tables(n + 1), "s") == message_at("s", 1));
  // An array of inline tables over several lines, after comments and strings: line 4.
  CHECK(refusal("# [[[[\ns = \"\"\"[[[[\n\"\"\"\nv = [ # [\n  " + std::string(70, '[') + "\n]",
                "s") == message_at("s", 5));
}

TEST_CASE("spec limits: brackets and dots in strings, comments and numbers do not count",
          "[hjb][spec_limits]") {
  const std::string deep(200, '[');
  CHECK(refusal("t = \"" + deep + dotted(200) + "\"\n", "s") == "");
  CHECK(refusal("t = '" + deep + "'\n", "s") == "");
  CHECK(refusal("t = '''\n" + deep + "\n'''\n", "s") == "");
  CHECK(refusal("t = \"\"\"\n" + deep + "\\\"\"\"\"\n", "s") == "");
  CHECK(refusal("# " + deep + "\n[a.\"" + dotted(200) + "\".b]\n", "s") == "");
  CHECK(refusal("v = [1.5, 2.5e-3, 1979-05-27 07:32:00.25, true]\n", "s") == "");
}

TEST_CASE("spec limits: the level-set reader and --set are bounded the same way",
          "[hjb][spec_limits]") {
  std::string model = "1";
  for (int i = 0; i < 100; ++i) model = "{ a = " + model + " }";
  const std::string text = "[levelset]\nmodel = " + model + "\n";
  try {
    hjtab::hjb::levelset::parse_levelset_spec_text(text, "ls.toml");
    FAIL("the level-set reader accepted 100 nested inline tables");
  } catch (const Error& e) {
    CHECK(std::string(e.what()) == message_at("ls.toml", 2));
  }
  try {
    hjtab::hjb::plan_build(kSpec, "spec.toml", {"model.vmax=" + std::string(100, '[')});
    FAIL("--set accepted 100 nested arrays");
  } catch (const Error& e) {
    CHECK(std::string(e.what()) == message_at("--set 'model.vmax'", 1));
  }
  try {
    hjtab::hjb::plan_build(kSpec, "spec.toml", {dotted(100000) + "=1"});
    FAIL("--set accepted a 100000-part key path");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("...' has more than 64 parts") != std::string::npos);
  }
  try {
    hjtab::hjb::plan_build(
        kSpec + "[[sweep]]\nkey = \"" + dotted(100000) + "\"\nname = \"p\"\nvalues = [1]\n",
        "spec.toml");
    FAIL("a sweep accepted a 100000-part key path");
  } catch (const Error& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).rfind("spec.toml: sweep[0].key: key path 'a.a.a", 0) == 0);
  }
}

TEST_CASE("spec limits: hjtab build and simulate exit 3 with the line on a 100000-part header",
          "[hjb][spec_limits]") {
  using hjtab::test::cli;
  using hjtab::test::run_command;
  hjtab::test::TempDir dir;
  const auto spec = dir / "deep.toml";
  std::ofstream(spec) << kSpec << "\n[" << dotted(100000) << "]\n";
  auto r = run_command(cli() + " build " + spec.string() + " -o " + (dir / "out.hjt").string());
  CHECK(r.exit_code == 3);
  CHECK(r.out == "hjtab: error: " + message_at(spec.string(), 11) + "\n");
  CHECK_FALSE(std::filesystem::exists(dir / "out.hjt"));
  const auto scenario = dir / "scenario.toml";
  std::ofstream(scenario) << "[table]\n" << dotted(100000) << " = 1\n";
  r = run_command(cli() + " simulate " + scenario.string() + " -o " + (dir / "sim").string());
  CHECK(r.exit_code == 3);
  CHECK(r.out == "hjtab: error: " + message_at(scenario.string(), 2) + "\n");
}
