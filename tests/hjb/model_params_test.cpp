// A model rebuilt from the [model] object a table's metadata keeps: the spec's parameters, its
// checks, and errors that name the field.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "hjtab/error.hpp"
#include "hjtab/hjb/model_params.hpp"

using namespace hjtab::hjb;
using nlohmann::json;

TEST_CASE("model_from_json reads the spec's parameters", "[hjb][model_params]") {
  const AnyModel u = model_from_json(
      json{{"name", "unicycle"}, {"vmin", 0.0}, {"vmax", 2.0}, {"wmax", 0.5}}, "t.hjt");
  REQUIRE(std::holds_alternative<Unicycle>(u));
  CHECK(std::get<Unicycle>(u).vmax == 2.0);
  CHECK(std::get<Unicycle>(u).wmax == 0.5);
  // The current from speed and direction in degrees, as in the spec.
  const AnyModel a = model_from_json(json{{"name", "auv_kinematic"},
                                          {"umax", 1.5},
                                          {"current_speed", 0.3},
                                          {"current_direction", 90}},
                                     "t.hjt");
  REQUIRE(std::holds_alternative<AuvKinematic>(a));
  const AuvKinematic& k = std::get<AuvKinematic>(a);
  CHECK(k.umax == 1.5);
  CHECK(k.current[0] == Approx(0.0).margin(1e-15));
  CHECK(k.current[1] == Approx(0.3));
}

TEST_CASE("model_from_json refuses what the spec refuses, by field", "[hjb][model_params]") {
  auto message = [](const json& j) {
    try {
      model_from_json(j, "t.hjt");
    } catch (const hjtab::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message(json{{"name", "unicycle"}, {"vmaxx", 1.0}}).find("vmaxx") != std::string::npos);
  CHECK(message(json{{"name", "unicycle"}, {"wmax", -1.0}}).find("model.wmax") !=
        std::string::npos);
  CHECK(message(json{{"name", "boat"}}).find("\"boat\"") != std::string::npos);
  CHECK(message(json::array()).find("t.hjt: field 'model'") != std::string::npos);
}
