// `hjtab cloud`: adds a CLOUD section the runtime controller accepts, keeps the values; errors are
// one line and exit 1.
#include <catch2/catch.hpp>
#include <cmath>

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
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("unknown model 'nope'") != std::string::npos);
  r = run_command(cli() + " cloud " + t + " -o " + c + " --model unicycle --horizon 0.2 --levels 2");
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("levels has 1 entries, expected one per control (2)") != std::string::npos);
}
