// `hjtab simulate` end to end: the output files, the summary's numbers and the error line.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using hjtab::test::cli;
using hjtab::test::run_command;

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
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("vehicles[0].role") != std::string::npos);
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
