// `hjtab query` on multi-situation files (--situation by index or parameter values, or
// --all-situations) and on every codec `hjtab compress` writes (archival ones decoded here).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;

namespace {

// The sample table: time to the disk (2, 8) r 0.3 at `speed`, exact at the nodes (cli_test).
double closed(double x, double y, double speed) {
  return std::max(std::hypot(x - 2, y - 8) - 0.3, 0.0) / speed;
}

std::vector<double> numbers(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
  return v;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("query: a multi-situation file needs --situation or --all-situations", "[cli][query]") {
  TempDir dir;
  const auto file = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + file + " --speeds 0.5,1,2").exit_code == 0);
  std::ofstream(dir / "p.csv") << "0,0\n4,10\n";
  const std::string q = cli() + " query " + file + " --points " + (dir / "p.csv").string();

  auto r = run_command(q);
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("holds 3 situations: pick one with --situation INDEX "
                                    "(indices 0 to 2) or --situation speed=0.5, or answer every "
                                    "one with --all-situations"));

  // By index and by value: the same situation, the closed form at the nodes.
  const auto by_index = run_command(q + " --situation 1", false);
  const auto by_value = run_command(q + " --situation speed=1", false);
  REQUIRE(by_index.exit_code == 0);
  CHECK(by_index.out == by_value.out);
  const auto v = lines(by_index.out);
  REQUIRE(v.size() == 2);
  CHECK(std::stod(v[0]) == Approx(closed(0, 0, 1.0)).epsilon(1e-12));
  CHECK(std::stod(v[1]) == Approx(closed(4, 10, 1.0)).epsilon(1e-12));

  // Between two sweep points: refused with the neighbours (no interpolation across situations).
  r = run_command(q + " --situation speed=0.75");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("speed=0.75 lies between the stored speed=0.5 and speed=1") &&
                        Catch::Contains("does not interpolate"));
  r = run_command(q + " --situation speed=3");
  CHECK_THAT(r.out, Catch::Contains("the nearest is speed=2"));
  r = run_command(q + " --situation sped=1");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("'sped' is not a parameter") &&
                        Catch::Contains("its parameters: speed"));
  r = run_command(q + " --situation 3");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("--situation 3: ") &&
                        Catch::Contains("has 3 situations (indices 0 to 2)"));
  r = run_command(q + " --situation 0 --all-situations");
  CHECK(r.exit_code == 3);

  // Every situation: a header of parameter values, one column each.
  r = run_command(q + " --all-situations", false);
  REQUIRE(r.exit_code == 0);
  const auto rows = lines(r.out);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0] == "speed=0.5,speed=1,speed=2");
  const double speeds[] = {0.5, 1.0, 2.0};
  const double pts[2][2] = {{0, 0}, {4, 10}};
  for (int i = 0; i < 2; ++i) {
    const auto c = numbers(rows[i + 1]);
    REQUIRE(c.size() == 3);
    for (int k = 0; k < 3; ++k)
      CHECK(c[k] == Approx(closed(pts[i][0], pts[i][1], speeds[k])).epsilon(1e-12));
  }
  // The gradient answers one situation only.
  r = run_command(q + " --all-situations --gradient");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("pick it with --situation"));
}

TEST_CASE("query answers on every codec compress writes, archival ones decoded by the tools",
          "[cli][query]") {
  TempDir dir;
  const auto raw = (dir / "raw.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + raw + " --speeds 0.5,2").exit_code == 0);
  std::ofstream(dir / "p.csv") << "0,0\n1.03,4.567\n2.5,9.1\n-1,3\n";
  const std::string pts = " --points " + (dir / "p.csv").string();
  const auto base = run_command(cli() + " query " + raw + pts + " --all-situations", false);
  REQUIRE(base.exit_code == 0);
  const auto want = lines(base.out);
  for (const std::string codec : {"lossless", "zfp", "tiled", "blockq"}) {
    INFO(codec);
    const auto out = (dir / (codec + ".hjt")).string();
    auto r =
        run_command(cli() + " compress " + raw + " -o " + out + " --tol 1e-3 --codec " + codec);
    REQUIRE(r.exit_code == 0);
    r = run_command(cli() + " query " + out + pts + " --all-situations", false);
    REQUIRE(r.exit_code == 0);
    const auto got = lines(r.out);
    REQUIRE(got.size() == want.size());
    CHECK(got[0] == want[0]);
    for (std::size_t i = 1; i < got.size(); ++i) {
      const auto a = numbers(got[i]), b = numbers(want[i]);
      REQUIRE(a.size() == b.size());
      // Multilinear interpolation is a convex combination: the node bound holds at every point
      // (and beyond the box, where both add the same slope x distance); lossless nodes are exact,
      // the tools' and the runtime's interpolation sums may differ in the last bits.
      for (std::size_t k = 0; k < a.size(); ++k)
        CHECK(std::abs(a[k] - b[k]) <= (codec == "lossless" ? 1e-13 * std::abs(b[k]) : 1e-3));
    }
    r = run_command(cli() + " query " + out + pts + " --situation 1");
    CHECK(r.exit_code == 0);
    const bool archival = codec == "lossless" || codec == "zfp";
    CHECK((r.out.find("archival codec: decoded by the tools") != std::string::npos) == archival);
  }
}
