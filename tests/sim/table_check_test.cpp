// A table that does not fit the scenario is refused before anything flies, naming the mismatch:
// tables solved from other scenarios' specs, and hand-written ones for what a build cannot make.
#include "hjtab/sim/table_check.hpp"

#include <catch2/catch.hpp>
#include <memory>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/sim/simulate.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::sim;
namespace fs = std::filesystem;

namespace {

const hjtab::test::TempDir& dir() {
  static const hjtab::test::TempDir d;
  return d;
}

struct Parts {
  std::string model = "name = 'unicycle'\nvmin = 0.0\nvmax = 1.0\nwmax = 1.0\n";
  std::string names[3] = {"dx", "dy", "psi"};
  std::string psi_unit = "rad";
  std::string periodic = "true";
  std::string controller = "horizon = 0.5\nlevels = [3, 7]\n";
};

// A small minimum-time scenario (9 x 9 x 8 nodes, solved in well under a second).
Scenario scenario(const Parts& p) {
  const std::string text =
      "[table.model]\n" + p.model +
      "[table.grid]\naxes = [\n"
      "  { name = '" +
      p.names[0] +
      "', lo = -4.0, hi = 4.0, n = 9, unit = 'm' },\n"
      "  { name = '" +
      p.names[1] +
      "', lo = -4.0, hi = 4.0, n = 9, unit = 'm' },\n"
      "  { name = '" +
      p.names[2] +
      "', lo = -3.141592653589793, hi = 3.141592653589793, n = 8,"
      " periodic = " +
      p.periodic + ", unit = '" + p.psi_unit +
      "' },\n]\n"
      "[table.problem]\nkind = 'minimum_time'\ntarget = { center = [0.0, 0.0], radius = 0.5 }\n"
      "[table.solver_options]\nscheme = 'value_iteration'\ncontrols = [3, 5]\ntolerance = 1e-4\n"
      "[controller]\n" +
      p.controller + "[[vehicles]]\nstart = [0, 0, 0]\ngoal = [1, 1]\n";
  return parse_scenario(text, "s.toml");
}

// The table (with its cloud) that `hjtab simulate` would solve for the scenario of `p`.
fs::path table_of(const Parts& p) {
  return prepare_table(scenario(p), dir().path(), true, nullptr);
}

// A one-situation table of zeros with `axes` and the set metadata `meta`, and `cloud` if any.
fs::path handmade(const std::string& name, std::vector<hjtab::Axis> axes, const std::string& meta,
                  const std::vector<unsigned char>& cloud) {
  const hjtab::Grid g(std::move(axes));
  hjtab::TableSet set(g, {});
  set.add({}, hjtab::Table(g, std::vector<double>(g.size(), 0.0)));
  set.metadata_json = meta;
  auto sections = hjtab::formats::table_set_sections(set, {});
  if (!cloud.empty()) {
    hjtab::formats::HjtSection s;
    s.type = HJT_SECTION_CLOUD;
    s.codec = HJT_CODEC_NONE;
    s.payload = cloud;
    sections.push_back(std::move(s));
  }
  const fs::path path = dir() / name;
  hjtab::formats::write_checked_container(path, sections);
  return path;
}

std::vector<hjtab::Axis> se2_axes() {
  return {{"dx", -4, 4, 9, false, "m"},
          {"dy", -4, 4, 9, false, "m"},
          {"psi", -M_PI, M_PI, 8, true, "rad"}};
}

// check_table's message for the scenario of `p` flying `table` ("fits" when none).
std::string refusal(const Parts& p, const fs::path& table) {
  hjt_status st;
  std::unique_ptr<hjt_table, void (*)(hjt_table*)> t(hjt_open(table.c_str(), &st), hjt_close);
  REQUIRE(t);
  try {
    check_table(scenario(p), t.get(), "t.hjt");
  } catch (const hjtab::Error& e) {
    CHECK(e.code() == hjtab::ErrorCode::kInvalidArgument);
    return e.what();
  }
  return "fits";
}

const std::string kPrefix = "t.hjt: does not fit the scenario s.toml: ";

}  // namespace

TEST_CASE("sim: the scenario's own table fits", "[sim][table_check]") {
  const Parts p;
  CHECK(refusal(p, table_of(p)) == "fits");
}

TEST_CASE("sim: a table of another model is refused", "[sim][table_check]") {
  Parts k;
  k.model = "name = 'auv_kinematic'\numax = 1.0\nrmax = 1.0\n";
  CHECK(refusal(Parts{}, table_of(k)) ==
        kPrefix +
            "its model is 'auv_kinematic', the scenario's [table.model] is 'unicycle' (the "
            "plant flies that model's controls)");
  // The 6-D auv3dof table of the issue (it flew under a kinematic plant, thrust read as speed).
  std::vector<hjtab::Axis> six = se2_axes();
  for (const char* n : {"u", "v", "r"}) six.push_back({n, -1, 1, 3, false, ""});
  six[0].name = "x", six[1].name = "y";
  CHECK(refusal(Parts{}, handmade("auv3dof.hjt", six, R"({"model": {"name": "auv3dof"}})", {})) ==
        kPrefix +
            "its model is 'auv3dof', the scenario's [table.model] is 'unicycle' (the plant "
            "flies that model's controls)");
}

TEST_CASE("sim: a table of other model parameters is refused", "[sim][table_check]") {
  Parts slow;
  slow.model = "name = 'unicycle'\nvmax = 0.5\n";
  CHECK(refusal(Parts{}, table_of(slow)) ==
        kPrefix + "its unicycle has v in [0, 0.5], the scenario's [table.model] [0, 1]");
  Parts a, b;
  a.model = "name = 'auv_kinematic'\ncurrent = [0.25, 0.0]\n";
  b.model = "name = 'auv_kinematic'\n";
  CHECK(refusal(b, table_of(a)) ==
        kPrefix + "its auv_kinematic has current [0.25, 0], the scenario's [table.model] [0, 0]");
}

TEST_CASE("sim: a table without a stored model is refused", "[sim][table_check]") {
  CHECK(refusal(Parts{}, handmade("bare.hjt", se2_axes(), "{}", {})) ==
        kPrefix +
            "its metadata keeps no [model] table (a table of `hjtab build` keeps its "
            "spec's)");
}

TEST_CASE("sim: a table with other axes is refused", "[sim][table_check]") {
  Parts xy;
  xy.names[0] = "x";
  CHECK(refusal(Parts{}, table_of(xy)) ==
        kPrefix + "axis 0 is 'x', the scenario's [table.grid] axis is 'dx'");
  Parts open;
  open.periodic = "false";
  CHECK(refusal(Parts{}, table_of(open)) ==
        kPrefix + "axis 2 'psi' is not periodic, the scenario's [table.grid] axis is periodic");
  auto two = se2_axes();
  two.resize(2);
  CHECK(refusal(Parts{}, handmade("two.hjt", two, R"({"model": {"name": "unicycle"}})", {})) ==
        kPrefix + "it has 2 axes, the scenario's [table.grid] 3");
}

TEST_CASE("sim: a table in other units is refused", "[sim][table_check]") {
  Parts deg;
  deg.psi_unit = "deg";
  CHECK(refusal(Parts{}, table_of(deg)) ==
        kPrefix + "axis 2 'psi' is in 'deg', the scenario's [table.grid] in 'rad'");
  // A scenario whose own table is in degrees: the plant integrates the heading in radians.
  CHECK(refusal(deg, table_of(deg)) ==
        kPrefix + "axis 2 'psi' is in 'deg', the plant's state is in rad");
}

TEST_CASE("sim: a table with another cloud is refused", "[sim][table_check]") {
  Parts slow;
  slow.controller = "horizon = 1.0\nlevels = [3, 7]\n";
  CHECK(refusal(Parts{}, table_of(slow)) ==
        kPrefix + "its cloud's horizon is 1 s, [controller] horizon 0.5 s");
  Parts fine;
  fine.controller = "horizon = 0.5\nlevels = [3, 9]\n";
  CHECK(refusal(Parts{}, table_of(fine)) ==
        kPrefix + "its cloud has 27 controls, [controller] levels 3 x 7 = 21");
  hjtab::hjb::CloudOptions co;
  co.horizon = 0.5;
  co.levels = {2, 2, 2};
  const auto cube = hjtab::hjb::make_cloud_section(hjtab::hjb::Integrator3{}, co);
  CHECK(refusal(Parts{},
                handmade("i3.hjt", se2_axes(), R"({"model": {"name": "unicycle"}})", cube)) ==
        kPrefix +
            "its cloud has 3 states and 3 controls, the plant flies 3 (x, y, psi) and 2 "
            "(speed, turn rate)");
  const std::string none = refusal(
      Parts{}, handmade("nocloud.hjt", se2_axes(), R"({"model": {"name": "unicycle"}})", {}));
  CHECK(none.rfind(kPrefix + "its cloud: ", 0) == 0);
}

TEST_CASE("sim: simulate refuses a table that does not fit before flying", "[sim][table_check]") {
  Parts slow;
  slow.model = "name = 'unicycle'\nvmax = 0.5\n";
  SimOptions o;
  o.table = table_of(slow);
  CHECK_THROWS_WITH(simulate(scenario(Parts{}), o),
                    o.table.string() +
                        ": does not fit the scenario s.toml: its unicycle has v in "
                        "[0, 0.5], the scenario's [table.model] [0, 1]");
}
