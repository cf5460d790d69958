// One strict field reader (hjtab/hjb/spec_fields.hpp) behind SL specs, level-set specs and
// scenarios: bad scenarios in each table refused with the file, field, value and what is allowed,
// and the same kind of mistake refused in the same shape by all three readers.
#include <catch2/catch.hpp>
#include <regex>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/hjb/levelset/spec.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/sim/scenario.hpp"

namespace {

using hjtab::Error;
using hjtab::ErrorCode;

template <class Fn>
std::string refusal(Fn&& fn) {
  try {
    fn();
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::kInvalidSpec);
    return e.what();
  }
  return "no error";
}

std::string scenario(const std::string& text) {
  return refusal([&] { hjtab::sim::parse_scenario(text, "s.toml"); });
}

// A semi-Lagrangian build spec whose [model] is unicycle plus `model`.
std::string sl(const std::string& model) {
  const std::string text = "[model]\nname = \"unicycle\"\n" + model + R"(
[grid]
axes = [ { name = "x", lo = -1.0, hi = 1.0, n = 5 }, { name = "y", lo = -1.0, hi = 1.0, n = 5 },
         { name = "psi", lo = -3.141592653589793, hi = 3.141592653589793, n = 4, periodic = true } ]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.5 }
)";
  return refusal([&] { hjtab::hjb::plan_build(text, "sl.toml"); });
}

// A level-set spec of the dubins model with `params` in [levelset.model_params].
std::string levelset(const std::string& params) {
  const std::string text = R"(
[levelset]
model = "dubins"
final_time = 0.5
[levelset.model_params]
)" + params + R"(
[[levelset.axes]]
name = "x"
lo = -1.0
hi = 1.0
n = 5
[[levelset.axes]]
name = "y"
lo = -1.0
hi = 1.0
n = 5
[[levelset.axes]]
name = "th"
lo = -3.141592653589793
hi = 3.141592653589793
n = 4
periodic = true
[levelset.target]
shape = "cylinder"
center = [0.0, 0.0, 0.0]
radius = 0.5
ignore = ["th"]
)";
  return refusal([&] { hjtab::hjb::levelset::parse_levelset_spec_text(text, "ls.toml"); });
}

const std::string kTable = "[table.model]\nname = 'unicycle'\n";
const std::string kVehicle = "[[vehicles]]\nstart = [0, 0, 0]\ngoal = [1, 1]\n";
const std::string kAuv = kTable + "[simulation]\nplant = 'auv3dof'\n";

}  // namespace

TEST_CASE("field reader: bad scenarios name the file, field, value and what is allowed",
          "[sim][scenario][field_reader]") {
  // [plant]: an unknown key lists every coefficient and gain.
  CHECK(scenario(kAuv + "[plant]\nsurge_gian = 2\n" + kVehicle) ==
        "s.toml: field 'plant.surge_gian': unknown key; allowed here: current, current_direction, "
        "current_speed, izz, m, n_rdot, n_rr, r_bound, surge_gain, tau_r, tau_u, u_bound, "
        "v_bound, x_udot, x_uu, y_vdot, y_vv, yaw_gain");
  // [plant]: a wrong type and an interval out of order.
  CHECK(scenario(kAuv + "[plant]\nm = '30 kg'\n" + kVehicle) ==
        "s.toml: field 'plant.m': found \"30 kg\", expected a number");
  CHECK(scenario(kAuv + "[plant]\ntau_u = [10.0, -10.0]\n" + kVehicle) ==
        "s.toml: field 'plant.tau_u': found [ 10.0, -10.0 ], expected [lo, hi] with lo <= hi");
  // [controller]: a wrong type, a value out of range, a choice not offered.
  CHECK(scenario(kTable + "[controller]\nhorizon = '0.5'\n" + kVehicle) ==
        "s.toml: field 'controller.horizon': found \"0.5\", expected a number");
  CHECK(scenario(kTable + "[controller]\nestimator_gain = 1.5\ncurrent = 'estimated'\n" +
                 kVehicle) ==
        "s.toml: field 'controller.estimator_gain': found 1.5, expected a finite number > "
        "0.000000 <= 1.000000");
  CHECK(scenario(kTable + "[controller]\nsituation = 'closest'\n" + kVehicle) ==
        "s.toml: field 'controller.situation': found \"closest\", expected one of \"nearest\", "
        "\"interpolated\"");
  CHECK(scenario(kTable + "[controller]\nras_steps = 2.5\n" + kVehicle) ==
        "s.toml: field 'controller.ras_steps': found 2.5, expected an integer >= 0");
  // [table]: the model is required, and its parameters are hjb's (type and range).
  CHECK(scenario("[table]\nsolver = 'sl'\n" + kVehicle) ==
        "s.toml: field 'table.model': found nothing, expected a [table.model] table: unicycle, "
        "auv_kinematic or auv3dof");
  CHECK(scenario("[table.model]\nname = 'unicycle'\nvmax = true\n" + kVehicle) ==
        "s.toml: field 'table.model.vmax': found true, expected a number");
  CHECK(scenario("[table.model]\nname = 'auv_kinematic'\nrmax = -0.5\n" + kVehicle) ==
        "s.toml: field 'table.model.rmax': found -0.5, expected a finite number >= 0.000000");
  // [automaton], [range_finder], [disturbance], [path]: range, type, unknown key.
  CHECK(scenario(kTable + "[automaton]\ndelta_max_deg = 270\n" + kVehicle) ==
        "s.toml: field 'automaton.delta_max_deg': found 270, expected a finite number > 0.000000 "
        "<= 180.000000");
  CHECK(scenario(kTable + "[range_finder]\nmax_range = [2]\n" + kVehicle) ==
        "s.toml: field 'range_finder.max_range': found [ 2 ], expected a number");
  CHECK(scenario(kTable + "[disturbance]\nseed = -1\n" + kVehicle) ==
        "s.toml: field 'disturbance.seed': found -1, expected an integer >= 0");
  CHECK(scenario(kTable + "[path]\nwave_length = 4\n" + kVehicle) ==
        "s.toml: field 'path.wave_length': unknown key; allowed here: amplitude, direction, "
        "length, origin, speed, wavelength");
  // [[obstacles]]: a required field missing.
  CHECK(scenario(kTable + kVehicle + "[[obstacles]]\ncenter = [1, 1]\n") ==
        "s.toml: field 'obstacles[0].radius': found nothing, expected a number (this field is "
        "required)");
}

TEST_CASE("field reader: one mistake, one message shape in SL specs, level-set specs and scenarios",
          "[sim][scenario][spec][field_reader]") {
  // FILE: field 'TABLE.KEY': found VALUE, expected WHAT  /  ...: unknown key; allowed here: ...
  const std::regex found(R"(^[a-z]+\.toml: field '[a-z_.]+': found .+, expected .+$)");
  const std::regex unknown(R"(^[a-z]+\.toml: field '[a-z_.]+': unknown key; allowed here: .+$)");

  // An unknown key in the model's parameters.
  const std::string a = sl("vmaxx = 2.0");
  const std::string b = levelset("w_maxx = 2.0");
  const std::string c = scenario(kTable + "vmaxx = 2.0\n" + kVehicle);
  CHECK(a == "sl.toml: field 'model.vmaxx': unknown key; allowed here: name, vmax, vmin, wmax");
  CHECK(b == "ls.toml: field 'levelset.model_params.w_maxx': unknown key; allowed here: mode, v, "
             "w_max");
  CHECK(c == "s.toml: field 'table.model.vmaxx': unknown key; allowed here: name, vmax, vmin, "
             "wmax");
  for (const auto& m : {a, b, c}) CHECK(std::regex_match(m, unknown));

  // A wrong type.
  const std::string d = sl("wmax = \"fast\"");
  const std::string e = levelset("w_max = \"fast\"");
  const std::string f = scenario(kTable + "wmax = \"fast\"\n" + kVehicle);
  CHECK(d == "sl.toml: field 'model.wmax': found \"fast\", expected a number");
  CHECK(e == "ls.toml: field 'levelset.model_params.w_max': found \"fast\", expected a number");
  CHECK(f == "s.toml: field 'table.model.wmax': found \"fast\", expected a number");
  for (const auto& m : {d, e, f}) CHECK(std::regex_match(m, found));

  // A value out of range (a negative turn-rate bound).
  const std::string g = sl("wmax = -1.0");
  const std::string h = levelset("w_max = -1.0");
  const std::string i = scenario(kTable + "wmax = -1.0\n" + kVehicle);
  CHECK(g == "sl.toml: field 'model.wmax': found -1.0, expected a finite number >= 0.000000");
  CHECK(h == "ls.toml: field 'levelset.model_params.w_max': found -1.0, expected a finite number "
             ">= 0.000000");
  CHECK(i == "s.toml: field 'table.model.wmax': found -1.0, expected a finite number >= 0.000000");
  for (const auto& m : {g, h, i}) CHECK(std::regex_match(m, found));

  // A choice not offered.
  const std::string j = sl("");  // control: the base spec is valid
  CHECK(j == "no error");
  const std::string k = levelset("mode = \"reach\"");
  const std::string l = scenario(kTable + "[simulation]\nframe = 'body'\n" + kVehicle);
  CHECK(k == "ls.toml: field 'levelset.model_params.mode': found \"reach\", expected one of "
             "\"min\", \"max\"");
  CHECK(l == "s.toml: field 'simulation.frame': found \"body\", expected one of \"absolute\", "
             "\"relative\"");
  for (const auto& m : {k, l}) CHECK(std::regex_match(m, found));
}

TEST_CASE("field reader: level-set spec tables are strict like the others",
          "[spec][levelset][field_reader]") {
  const std::string base = levelset("");
  CHECK(base == "no error");
  // A boolean that was read leniently before (periodic = "yes" silently meant false).
  const std::string text = R"(
[levelset]
model = "dubins"
final_time = 0.5
[[levelset.axes]]
name = "x"
lo = -1.0
hi = 1.0
n = 5
periodic = "yes"
[levelset.target]
shape = "sphere"
center = [0.0]
radius = 0.5
)";
  CHECK(refusal([&] { hjtab::hjb::levelset::parse_levelset_spec_text(text, "ls.toml"); }) ==
        "ls.toml: field 'levelset.axes[0].periodic': found \"yes\", expected true or false");
  // A key of another shape: a sphere has no lo.
  std::string other = text;
  other.replace(other.find("periodic = \"yes\"\n"), 17, "");
  other += "lo = [0.0]\n";
  CHECK(refusal([&] { hjtab::hjb::levelset::parse_levelset_spec_text(other, "ls.toml"); }) ==
        "ls.toml: field 'levelset.target.lo': unknown key; allowed here: center, radius, shape");
  // An integer field given a fraction, and an enum given a number.
  std::string frac = other;
  frac.replace(frac.find("lo = [0.0]\n"), 11, "");
  frac.replace(frac.find("n = 5"), 5, "n = 5.5");
  CHECK(refusal([&] { hjtab::hjb::levelset::parse_levelset_spec_text(frac, "ls.toml"); }) ==
        "ls.toml: field 'levelset.axes[0].n': found 5.5, expected an integer 4..999999999");
  std::string num = other;
  num.replace(num.find("lo = [0.0]\n"), 11, "");
  num.replace(num.find("final_time = 0.5"), 16, "final_time = 0.5\nscheme = 5");
  CHECK(refusal([&] { hjtab::hjb::levelset::parse_levelset_spec_text(num, "ls.toml"); }) ==
        "ls.toml: field 'levelset.scheme': found 5, expected one of \"upwind1\", \"eno2\", "
        "\"eno3\", \"weno5\", \"eno1\"");
}
