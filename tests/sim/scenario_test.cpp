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
  CHECK(f.formation_turn_rate == Approx(0.2));
  CHECK(f.plant == "kinematic");
  const Scenario d = load_scenario(std::string(HJTAB_SOURCE_DIR) + "/examples/fig5_auv3dof.toml");
  CHECK(d.plant == "auv3dof");
  CHECK(d.rmax == Approx(0.2));
  CHECK(d.auv.tau_u[0] == Approx(-10.0));  // overridden in [plant]
  CHECK(d.auv.n_rr == Approx(-94.0));      // REMUS default kept
  CHECK(d.inner.yaw_gain == Approx(4.0));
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
  CHECK(msg(t + "[simulation]\nplant='boat'\n[[vehicles]]\n").find("simulation.plant") !=
        std::string::npos);
  CHECK(msg(t + "[plant]\nyaw_gain=1\n[[vehicles]]\n").find("[plant]") != std::string::npos);
  const std::string dyn = t + "[simulation]\nplant='auv3dof'\n";
  CHECK(msg(dyn + "[plant]\nx_uu=1.0\n[[vehicles]]\n").find("x_uu") != std::string::npos);
  CHECK(msg(dyn + "[plant]\nfins=2\n[[vehicles]]\n").find("fins") != std::string::npos);
  CHECK(msg(dyn + "[plant]\nyaw_gain=0\n[[vehicles]]\n").find("plant.surge_gain") !=
        std::string::npos);
  CHECK(msg("[table.model]\nname='air3d'\n[[vehicles]]\n").find("table.model.name") !=
        std::string::npos);
  CHECK(msg(t + "[simulation]\ndt=-1\n[[vehicles]]\n").find("simulation.dt") != std::string::npos);
}
