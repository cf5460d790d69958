// Scenario files: the shipped examples parse to the stated numbers, and bad fields name themselves.
#include "hjtab/sim/scenario.hpp"

#include <catch2/catch.hpp>
#include <string>

#include "hjtab/error.hpp"

using namespace hjtab::sim;

TEST_CASE("sim: shipped scenarios parse", "[sim][scenario]") {
  const Scenario a = load_scenario(std::string(HJTAB_SOURCE_DIR) + "/examples/fig5_obstacles.toml");
  CHECK(a.obstacles.size() == 3);
  CHECK(a.vehicles.size() == 1);
  CHECK(a.safety_distance == Approx(0.3));
  CHECK(a.umax == Approx(1.0));
  CHECK(a.table_toml.find("minimum_time") != std::string::npos);
  const Scenario f = load_scenario(std::string(HJTAB_SOURCE_DIR) + "/examples/fig6_formation.toml");
  CHECK(f.vehicles.size() == 3);
  CHECK(f.frame == "relative");
  CHECK(f.path.enabled);
  CHECK(f.path.length == Approx(20.0));
}

TEST_CASE("sim: scenario errors name the field", "[sim][scenario]") {
  auto msg = [](const std::string& text) {
    try {
      parse_scenario(text, "s.toml");
    } catch (const hjtab::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(msg("[[vehicles]]\nname='a'\n").find("[table]") != std::string::npos);
  const std::string t = "[table.model]\nname='unicycle'\n";
  CHECK(msg(t).find("[[vehicles]]") != std::string::npos);
  CHECK(msg(t + "[[vehicles]]\nrole='boss'\n").find("vehicles[0].role") != std::string::npos);
  CHECK(msg(t + "[[vehicles]]\nrole='follower'\n").find("exactly one leader") != std::string::npos);
  CHECK(msg(t + "[[vehicles]]\nstart=[1,2]\n").find("vehicles[0].start") != std::string::npos);
  CHECK(msg("[table.model]\nname='air3d'\n[[vehicles]]\n").find("table.model.name") !=
        std::string::npos);
  CHECK(msg(t + "[simulation]\ndt=-1\n[[vehicles]]\n").find("simulation.dt") != std::string::npos);
}
