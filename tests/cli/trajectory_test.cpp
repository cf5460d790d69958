// `hjtab trajectory` on Dubins minimum-time tables: from a start aimed at the target it arrives in
// the table's time to reach within one step (and at the closed form), from a start that must turn
// at the Dubins optimum; a time limit ends with exit 5; the CSV and the SVG plot are written.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dubins_tables.hpp"

using namespace hjtab::test;

namespace {

struct Run {
  int exit_code;
  std::string message;
  std::vector<std::vector<double>> rows;  // the CSV's numbers, header dropped
  std::string header;
};

Run trajectory(const std::string& file, const std::string& from, const std::string& flags) {
  const std::string csv = file + ".traj.csv";
  const auto r =
      run_command(cli() + " trajectory " + file + " --from " + from + " -o " + csv + " " + flags);
  Run out{r.exit_code, r.out, {}, {}};
  std::ifstream in(csv);
  std::getline(in, out.header);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string item;
    while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
    out.rows.push_back(v);
  }
  return out;
}

// "reached the target at t = X s": X.
double reached_at(const std::string& message) {
  const auto at = message.find("reached the target at t = ");
  REQUIRE(at != std::string::npos);
  return std::stod(message.substr(at + 26));
}

double value_at(const std::string& file, const std::string& x) {
  std::ofstream(file + ".x0.csv") << x << "\n";
  const auto r = run_command(cli() + " query " + file + " --points " + file + ".x0.csv", false);
  REQUIRE(r.exit_code == 0);
  return std::stod(r.out);
}

}  // namespace

TEST_CASE("trajectory: Dubins starts reach the target in the time to reach", "[cli][trajectory]") {
  TempDir dir;
  const double dt = 0.1;
  for (const bool sl : {false, true}) {
    INFO((sl ? "semi-Lagrangian" : "level set"));
    const auto file = build_table(dir, sl ? "sl" : "ls", sl ? kDubinsSl : kDubinsLevelSet);
    REQUIRE(!file.empty());
    // Aimed at the target from (1.5, 0): straight ahead, T = (1.5 - 0.3) / v = 1.2.
    const std::string x0 = "1.5,0,3.141592653589793";
    Run r = trajectory(file, x0, "--dt 0.1" + std::string(sl ? " --no-plot" : ""));
    INFO(r.message);
    REQUIRE(r.exit_code == 0);
    const double t = reached_at(r.message), v0 = value_at(file, x0);
    std::printf("%s: straight start reached at %.4f s, table %.4f s, exact 1.2 s\n",
                sl ? "SL" : "LS", t, v0);
    CHECK(std::abs(t - v0) <= dt);
    CHECK(std::abs(t - 1.2) <= dt);
    CHECK(r.header == "t,x,y,psi,value,u_omega");
    REQUIRE(r.rows.size() >= 2);
    const auto& last = r.rows.back();
    CHECK(std::hypot(last[1], last[2]) <= 0.3);  // stopped inside the target
    CHECK(last[0] == Approx(dt * double(r.rows.size() - 1)).margin(1e-9));
    CHECK(r.rows[0][4] == Approx(v0).margin(1e-9));  // the table's value along the path
  }
  // The plot of the level-set run: an SVG document with the path drawn.
  const auto svg = dir / "ls.hjt.traj.svg";
  REQUIRE(std::filesystem::exists(svg));
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  CHECK_THAT(text, Catch::Contains("<svg") && Catch::Contains("trajectory"));
}

TEST_CASE("trajectory: a turning start arrives at the Dubins optimum, a time limit exits 2",
          "[cli][trajectory]") {
  TempDir dir;
  const auto file = build_table(dir, "ls", kDubinsLevelSet);
  REQUIRE(!file.empty());
  // From (1.2, 0.9) heading east the best path turns right on the unit circle about (1.2, -0.1)
  // into the disk: 4.5755 s (brute force over turn-straight and turn-turn Dubins paths).
  Run r = trajectory(file, "1.2,0.9,0", "--dt 0.05 --no-plot");
  INFO(r.message);
  REQUIRE(r.exit_code == 0);
  const double t = reached_at(r.message);
  std::printf("LS: turning start reached at %.4f s, table %.4f s, Dubins optimum 4.5755 s\n", t,
              value_at(file, "1.2,0.9,0"));
  CHECK(std::abs(t - 4.5755) <= 0.05);
  // It turns right first.
  REQUIRE(r.rows.size() > 2);
  CHECK(r.rows[0][5] == -1.0);

  r = trajectory(file, "1.2,0.9,0", "--dt 0.05 --t-max 1 --no-plot");
  CHECK(r.exit_code == 5);
  CHECK_THAT(r.message, Catch::Contains("stopped at the time limit t = 1 s (--t-max) before the "
                                        "target"));
  CHECK(r.rows.back()[0] == Approx(1.0).margin(1e-9));

  r = trajectory(file, "1.2,0.9", "--no-plot");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.message, Catch::Contains("2 coordinates, the grid has 3 axes"));
}
