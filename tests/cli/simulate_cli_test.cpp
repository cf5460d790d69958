// `hjtab simulate` end to end: the output files, the summary's numbers, the error line, a table
// that does not fit refused before flying, and exit status 5 for a failed mission.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using hjtab::test::cli;
using hjtab::test::run_command;

namespace {

// examples/fig5_obstacles.toml with the line of `key` replaced by `line`.
std::string fig5_with(const std::string& key, const std::string& line) {
  std::ifstream in(std::string(HJTAB_SOURCE_DIR) + "/examples/fig5_obstacles.toml");
  std::stringstream s;
  s << in.rdbuf();
  const std::string out = std::regex_replace(s.str(), std::regex("\\n" + key + " = [^\\n]*"),
                                             "\n" + line, std::regex_constants::format_first_only);
  REQUIRE(out != s.str());
  return out;
}

}  // namespace

TEST_CASE("cli: hjtab simulate fig5 writes its outputs and reaches B", "[cli][simulate]") {
  hjtab::test::TempDir dir;
  const auto out = dir / "fig5";
  const auto r = run_command(cli() + " simulate " + std::string(HJTAB_SOURCE_DIR) +
                             "/examples/fig5_obstacles.toml -o " + out.string());
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  for (const char* f :
       {"trajectory.csv", "events.csv", "obstacles.csv", "detections.csv", "summary.json"})
    CHECK(std::filesystem::exists(out / f));
  std::ifstream in(out / "summary.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["all_reached"].get<bool>());
  CHECK_FALSE(j["collision"].get<bool>());
  CHECK(j["vehicles"][0]["min_clearance"].get<double>() >= j["safety_distance"].get<double>());
  // The 12 transitions of Fig. 5 (tests/sim/closed_loop_test.cpp), one row each, plus the header.
  std::ifstream ev(out / "events.csv");
  std::string line;
  int rows = 0;
  while (std::getline(ev, line)) ++rows;
  CHECK(rows == 1 + 12);
  std::ifstream tr(out / "trajectory.csv");
  std::getline(tr, line);
  CHECK(line == "time,vehicle,x,y,psi,u,r,mode,ref_x,ref_y,aim_x,aim_y,nu_u,nu_v,nu_r");
}

TEST_CASE("cli: hjtab simulate names a bad scenario field", "[cli][simulate]") {
  hjtab::test::TempDir dir;
  std::ofstream(dir / "bad.toml")
      << "[table.model]\nname = 'unicycle'\n[[vehicles]]\nrole = 'captain'\n";
  const auto r = run_command(cli() + " simulate " + (dir / "bad.toml").string() + " -o " +
                             (dir / "o").string());
  CHECK(r.exit_code == 3);
  CHECK(r.out.find("vehicles[0].role") != std::string::npos);
}

TEST_CASE("cli: hjtab simulate refuses a misspelt scenario key", "[cli][simulate]") {
  hjtab::test::TempDir dir;
  std::ofstream(dir / "typo.toml") << fig5_with("lookahead", "lookahed = 3.0");
  const auto r = run_command(cli() + " simulate " + (dir / "typo.toml").string() + " -o " +
                             (dir / "o").string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("field 'simulation.lookahed': unknown key; allowed here: "));
}

// The case: a 6-D auv3dof table under a kinematic scenario flew, read thrust as speed,
// collided and exited 0. Now it is refused before anything is written.
TEST_CASE("cli: hjtab simulate refuses a table of another model before flying",
          "[cli][simulate]") {
  hjtab::test::TempDir dir;
  std::ofstream(dir / "auv.toml")
      << "[model]\nname = 'auv3dof'\n[grid]\naxes = [\n"
         "  { name = 'x', lo = -4.0, hi = 4.0, n = 3, unit = 'm' },\n"
         "  { name = 'y', lo = -4.0, hi = 4.0, n = 3, unit = 'm' },\n"
         "  { name = 'psi', lo = -3.141592653589793, hi = 3.141592653589793, n = 4, periodic = "
         "true, unit = 'rad' },\n"
         "  { name = 'u', lo = 0.0, hi = 1.0, n = 2 },\n"
         "  { name = 'v', lo = -0.2, hi = 0.2, n = 2 },\n"
         "  { name = 'r', lo = -0.5, hi = 0.5, n = 2 },\n]\n"
         "[problem]\nkind = 'minimum_time'\ntarget = { center = [0.0, 0.0], radius = 1.0 }\n"
         "[solver_options]\nscheme = 'value_iteration'\ncontrols = [2, 3]\ntolerance = 1e-3\n";
  const auto table = dir / "auv.hjt";
  auto r = run_command(cli() + " build " + (dir / "auv.toml").string() + " -o " + table.string());
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const std::string scenario = std::string(HJTAB_SOURCE_DIR) + "/examples/fig5_obstacles.toml";
  r = run_command(cli() + " simulate " + scenario + " --table " + table.string() + " -o " +
                  (dir / "o").string());
  CHECK(r.exit_code == 3);
  CHECK(r.out == "hjtab: error: " + table.string() + ": does not fit the scenario " + scenario +
                     ": its model is 'auv3dof', the scenario's [table.model] is 'unicycle' (the "
                     "plant flies that model's controls)\n");
  CHECK_FALSE(std::filesystem::exists(dir / "o" / "trajectory.csv"));
}

TEST_CASE("cli: hjtab simulate exits 5 when the goal is missed, the summary written",
          "[cli][simulate]") {
  hjtab::test::TempDir dir;
  std::ofstream(dir / "short.toml") << fig5_with("duration", "duration = 3.0");  // B is 12.6 s away
  const auto r = run_command(cli() + " simulate " + (dir / "short.toml").string() + " -o " +
                             (dir / "o").string() + " --no-plot");
  INFO(r.out);
  CHECK(r.exit_code == 5);
  CHECK_THAT(r.out, Catch::Contains("hjtab simulate: mission failed: a goal missed (exit 5)"));
  std::ifstream in(dir / "o" / "summary.json");
  const auto j = nlohmann::json::parse(in);
  CHECK_FALSE(j["all_reached"].get<bool>());
  CHECK_FALSE(j["collision"].get<bool>());
}

TEST_CASE("cli: hjtab simulate exits 5 after a collision, the summary written",
          "[cli][simulate]") {
  hjtab::test::TempDir dir;
  // A range finder that sees 1 cm: O1, on the straight line A-B, is found only on contact.
  std::ofstream(dir / "blind.toml") << fig5_with("max_range", "max_range = 0.01");
  const auto r = run_command(cli() + " simulate " + (dir / "blind.toml").string() + " -o " +
                             (dir / "o").string() + " --no-plot");
  INFO(r.out);
  CHECK(r.exit_code == 5);
  CHECK_THAT(r.out, Catch::Contains("collision: YES"));
  CHECK_THAT(r.out, Catch::Contains("hjtab simulate: mission failed: a collision (exit 5)"));
  std::ifstream in(dir / "o" / "summary.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["collision"].get<bool>());
  CHECK(j["vehicles"][0]["min_clearance"].get<double>() < 0);
}

TEST_CASE("cli: hjtab simulate --help documents the exit status", "[cli][simulate]") {
  const auto r = run_command(cli() + " simulate --help");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("5 when a vehicle\ncollided or missed its goal"));
}

TEST_CASE("cli: hjtab demo builds, compresses, flies and passes", "[cli][demo][slow]") {
  hjtab::test::TempDir dir;
  const auto r = run_command(cli() + " demo -o " + (dir / "d").string() + " --examples " +
                             std::string(HJTAB_SOURCE_DIR) + "/examples");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("demo passed") != std::string::npos);
  CHECK(r.out.find("goal reached: NO") == std::string::npos);
  CHECK(std::filesystem::exists(dir / "d" / "fig6" / "plot.png"));
}
