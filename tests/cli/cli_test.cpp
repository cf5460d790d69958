// End to end through the hjtab binary: sample -> info -> query, and one clear line on every error.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;

namespace {
std::size_t line_count(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }
}  // namespace

TEST_CASE("sample, info and query agree with the closed form", "[cli]") {
  TempDir dir;
  const auto file = (dir / "s.hjt").string();
  auto r = run_command(cli() + " sample -o " + file + " --speeds 0.5,2 --target 2,8 --radius 0.3");
  REQUIRE(r.exit_code == 0);

  r = run_command(cli() + " info " + file + " --json", false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["grid"]["axes"].size() == 2);
  CHECK(j["grid"]["axes"][0]["name"] == "x");
  CHECK(j["grid"]["axes"][1]["hi"] == 10.0);
  CHECK(j["grid"]["axes"][1]["n"] == 201);
  CHECK(j["grid"]["axes"][0]["periodic"] == false);
  REQUIRE(j["situations"].size() == 2);
  CHECK(j["situations"][1]["parameters"]["speed"] == 2.0);
  CHECK(j["metadata"]["model"] == "integrator2d");
  CHECK_THAT(j["provenance"]["command"].get<std::string>(), Catch::Contains("sample"));

  r = run_command(cli() + " info " + file);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("situations: 2"));

  // Grid nodes are exact; off-grid points are within the interpolation error of a cone (h/2 here).
  std::ofstream(dir / "p.csv") << "x,y\n2,8\n0,0\n1.03,4.567\n4,10\n";
  r = run_command(cli() + " query " + file + " --points " + (dir / "p.csv").string() + " --situation 1", false);
  REQUIRE(r.exit_code == 0);
  std::istringstream in(r.out);
  std::vector<double> v{std::istream_iterator<double>(in), {}};
  REQUIRE(v.size() == 4);
  auto closed = [](double x, double y) { return std::max(std::hypot(x - 2, y - 8) - 0.3, 0.0) / 2.0; };
  CHECK(v[0] == Approx(0.0).margin(1e-12));
  CHECK(v[1] == Approx(closed(0, 0)).epsilon(1e-12));
  CHECK(v[2] == Approx(closed(1.03, 4.567)).margin(0.05 / 2.0));
  CHECK(v[3] == Approx(closed(4, 10)).epsilon(1e-12));
}

TEST_CASE("query: outside points follow the documented policy", "[cli]") {
  TempDir dir;
  const auto file = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + file + " --speeds 1").exit_code == 0);
  std::ofstream(dir / "p.csv") << "-1,0\n";
  auto r = run_command(cli() + " query " + file + " --points " + (dir / "p.csv").string(), false);
  REQUIRE(r.exit_code == 0);
  // V(0,0) + slope(= 1/speed) * 1 m outside
  CHECK(std::stod(r.out) == Approx(std::hypot(2, 8) - 0.3 + 1.0).epsilon(1e-12));
  r = run_command(cli() + " query " + file + " --points " + (dir / "p.csv").string());
  CHECK_THAT(r.out, Catch::Contains("outside the grid"));
}

TEST_CASE("errors are one clear line and a non-zero exit", "[cli]") {
  TempDir dir;
  const auto file = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + file).exit_code == 0);

  auto r = run_command(cli() + " info " + (dir / "missing.hjt").string());
  CHECK(r.exit_code == 4);
  CHECK(line_count(r.out) == 1);
  CHECK_THAT(r.out, Catch::StartsWith("hjtab: error: ") && Catch::Contains("missing.hjt"));

  auto bytes = read_bytes(file);
  bytes[bytes.size() / 2] ^= 0xFF;  // inside a VALUES payload
  write_bytes(dir / "bad.hjt", bytes);
  r = run_command(cli() + " info " + (dir / "bad.hjt").string());
  CHECK(r.exit_code == 3);
  CHECK(line_count(r.out) == 1);
  CHECK_THAT(r.out, Catch::Contains("checksum"));

  std::ofstream(dir / "p.csv") << "1,2\n1,2,3\n";
  r = run_command(cli() + " query " + file + " --points " + (dir / "p.csv").string() + " --situation 0");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("p.csv:2") && Catch::Contains("3 columns"));

  std::ofstream(dir / "q.csv") << "1,abc\n";
  r = run_command(cli() + " query " + file + " --points " + (dir / "q.csv").string() + " --situation 0");
  CHECK(r.exit_code == 3);

  r = run_command(cli() + " query " + file + " --points " + (dir / "p.csv").string() + " --situation 9");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("--situation 9"));

  r = run_command(cli() + " frobnicate");
  CHECK(r.exit_code == 2);
}

TEST_CASE("--help and --version", "[cli]") {
  auto r = run_command(cli() + " --version");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::StartsWith("hjtab "));
  for (const char* sub : {"", " info", " query", " sample"}) {
    r = run_command(cli() + sub + " --help");
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("Usage"));
  }
}
