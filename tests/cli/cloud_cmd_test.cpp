// `hjtab cloud`: adds a CLOUD section the runtime controller accepts, keeps the values; errors are
// one line and exit 3 (bad input).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjtab.h"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;

TEST_CASE("hjtab cloud adds a cloud the controller flies", "[cli][cloud]") {
  TempDir dir;
  const std::string t = (dir / "t.hjt").string(), c = (dir / "c.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + t + " --speeds 1").exit_code == 0);
  auto r = run_command(cli() + " cloud " + t + " -o " + c + " --model integrator2d --horizon 0.2 --levels 2,9");
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("18 points") != std::string::npos);
  auto table = hjtab::formats::open_hjt(c);
  hjt_status st;
  hjt_controller* ctrl = hjt_controller_create(table.get(), nullptr, &st);
  REQUIRE(st == HJT_OK);
  hjt_cloud_info info;
  REQUIRE(hjt_controller_cloud(ctrl, &info) == HJT_OK);
  CHECK(info.point_count == 18);
  CHECK(info.horizon == 0.2);
  // From (2, 2) the target (2, 8) lies straight ahead along +y: heading pi/2 is in the alphabet
  // (9 levels over [-pi, pi]), at full speed.
  const double x[2] = {2.0, 2.0};
  hjt_asmpc_out out;
  REQUIRE(hjt_asmpc_step(ctrl, x, &out) == HJT_OK);
  CHECK(out.control[0] == Approx(1.0));
  CHECK(out.control[1] == Approx(M_PI / 2));
  CHECK(out.predicted[1] == Approx(2.2));
  double v_in, v_out;
  auto original = hjtab::formats::open_hjt(t);
  hjt_value(original.get(), 0, x, &v_in);
  hjt_value(table.get(), 0, x, &v_out);
  CHECK(v_in == v_out);
  hjt_controller_destroy(ctrl);
  r = run_command(cli() + " cloud " + t + " -o " + c + " --model nope --horizon 0.2 --levels 2,9");
  CHECK(r.exit_code == 3);
  CHECK(r.out.find("unknown model 'nope'") != std::string::npos);
  r = run_command(cli() + " cloud " + t + " -o " + c + " --model unicycle --horizon 0.2 --levels 2");
  CHECK(r.exit_code == 3);
  CHECK(r.out.find("levels has 1 entries, expected one per control (2)") != std::string::npos);
}

// A table built over currents: the cloud comes from the stored model, each situation's current
// its drift; a sweep of anything else needs --situation.
TEST_CASE("hjtab cloud uses the table's own model and situation currents", "[cli][cloud]") {
  TempDir dir;
  const std::string spec = (dir / "s.toml").string(), t = (dir / "t.hjt").string(),
                    c = (dir / "c.hjt").string();
  const std::string head = R"(title = "drifting disk"
[model]
name = "integrator2d"
vmax = 1.0
current_direction = 90.0
[grid]
axes = [ { name = "x", lo = -2.0, hi = 2.0, n = 21 }, { name = "y", lo = -2.0, hi = 2.0, n = 21 } ]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.3 }
[solver_options]
controls = [2, 16]
[[sweep]]
)";
  {
    std::ofstream(spec) << head << "key = \"model.current_speed\"\nname = \"current\"\nvalues = [0.0, 0.25, 0.5]\n";
  }
  REQUIRE(run_command(cli() + " build " + spec + " -o " + t + " -q").exit_code == 0);
  auto r = run_command(cli() + " cloud " + t + " -o " + c + " --horizon 0.2 --levels 2,9");
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("a drift (current) per situation") != std::string::npos);
  auto table = hjtab::formats::open_hjt(c);
  hjt_status st;
  hjt_controller* ctrl = hjt_controller_create(table.get(), nullptr, &st);
  REQUIRE(st == HJT_OK);
  double d[2];
  for (std::uint32_t s = 0; s < 3; ++s) {
    REQUIRE(hjt_controller_set_situation(ctrl, s) == HJT_OK);
    hjt_controller_drift(ctrl, d);
    CHECK(std::abs(d[0]) < 1e-15);  // 90 degrees: along +y
    CHECK(d[1] == Approx(0.25 * s));
  }
  hjt_controller_destroy(ctrl);
  r = run_command(cli() + " cloud " + t + " -o " + c + " --model unicycle --horizon 0.2 --levels 2,9");
  CHECK(r.exit_code == 3);
  CHECK(r.out.find("model 'unicycle' but " + t + " was built with model 'integrator2d'") != std::string::npos);

  {
    std::ofstream(spec) << head << "key = \"model.vmax\"\nname = \"speed\"\nvalues = [0.5, 1.0]\n";
  }
  REQUIRE(run_command(cli() + " build " + spec + " -o " + t + " -q").exit_code == 0);
  r = run_command(cli() + " cloud " + t + " -o " + c + " --horizon 0.2 --levels 2,9");
  CHECK(r.exit_code == 3);
  CHECK(r.out.find("situation 1 differs from situation 0 in more than its current") != std::string::npos);
  CHECK(r.out.find("--situation K builds the cloud of situation K alone") != std::string::npos);
  r = run_command(cli() + " cloud " + t + " -o " + c + " --situation 0 --horizon 0.2 --levels 2,9");
  REQUIRE(r.exit_code == 0);
  auto slow = hjtab::formats::open_hjt(c);
  ctrl = hjt_controller_create(slow.get(), nullptr, &st);
  REQUIRE(st == HJT_OK);
  const double x[2] = {1.5, 0.0};
  hjt_asmpc_out out;
  REQUIRE(hjt_asmpc_step(ctrl, x, &out) == HJT_OK);
  CHECK(out.control[0] == Approx(0.5));  // situation 0's speed bound, not the default 1
  CHECK(out.predicted[0] == Approx(1.5 - 0.5 * 0.2));
  hjt_controller_destroy(ctrl);
  r = run_command(cli() + " cloud " + t + " -o " + c + " --situation 2 --horizon 0.2 --levels 2,9");
  CHECK(r.exit_code == 3);
  CHECK(r.out.find("--situation 2: " + t + " has situations 0 to 1") != std::string::npos);

  const std::string bare = (dir / "bare.hjt").string();  // no stored spec: --model is needed
  REQUIRE(run_command(cli() + " sample -o " + bare + " --speeds 1").exit_code == 0);
  r = run_command(cli() + " cloud " + bare + " -o " + c + " --horizon 0.2 --levels 2,9");
  CHECK(r.exit_code == 3);
  CHECK(r.out.find("holds no [model] spec (not written by hjtab build): name a model (--model NAME") != std::string::npos);
}

TEST_CASE("hjtab compress keeps a table's clouds", "[cli][cloud]") {
  TempDir dir;
  const std::string t = (dir / "t.hjt").string(), c = (dir / "c.hjt").string(),
                    z = (dir / "z.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + t + " --speeds 1").exit_code == 0);
  REQUIRE(run_command(cli() + " cloud " + t + " -o " + c + " --model integrator2d --horizon 0.2 --levels 2,9").exit_code == 0);
  const auto r = run_command(cli() + " compress " + c + " -o " + z + " --tol 1e-3");
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("kept 1 CLOUD section(s) of " + c) != std::string::npos);
  auto raw = hjtab::formats::open_hjt(c), packed = hjtab::formats::open_hjt(z);
  CHECK(hjtab::formats::copy_sections(packed.get(), HJT_SECTION_CLOUD)[0].payload ==
        hjtab::formats::copy_sections(raw.get(), HJT_SECTION_CLOUD)[0].payload);
  hjt_status st;
  hjt_controller* ctrl = hjt_controller_create(packed.get(), nullptr, &st);
  REQUIRE(st == HJT_OK);
  const double x[2] = {2.0, 2.0};
  hjt_asmpc_out out;
  CHECK(hjt_asmpc_step(ctrl, x, &out) == HJT_OK);
  CHECK(out.predicted[1] == Approx(2.2));  // as on the raw table (cloud_cmd_test's first case)
  hjt_controller_destroy(ctrl);
}
