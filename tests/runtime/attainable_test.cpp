// hjt_controller_attainable: the cloud moved to a state is the set the AS-MPC step scores (its
// argmin row is the predicted state), SE(2) clouds rotate with the heading, bad calls refused.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "controller_support.hpp"
#include "hjtab/hjb/models.hpp"

using namespace hjtab;

TEST_CASE("attainable set: the step's argmin is one of its rows", "[runtime][controller]") {
  test::TempDir dir;
  const Grid g({{"x", -4.0, 4.0, 33}, {"y", -4.0, 4.0, 33}, {"psi", -M_PI, M_PI, 24, true}});
  TableSet set(g, {});
  set.add({}, test::table_of(g, [](const double* x) {
            return test::turn_then_go(x, 1.0, -0.5, 0.3, 1.0, 1.0);
          }));
  hjb::CloudOptions o;
  o.horizon = 0.5;
  o.levels = {3, 5};
  o.max_step = 0.01;
  test::write_with_clouds(dir / "u.hjt", set, {hjb::make_cloud_section(hjb::Unicycle{}, o)});
  test::Handle h = test::open_controller(dir / "u.hjt");
  hjt_cloud_info info;
  REQUIRE(hjt_controller_cloud(h.ctrl, &info) == HJT_OK);
  REQUIRE(info.point_count == 15);
  std::vector<double> at0(15 * 3), at(15 * 3);
  const double origin[3] = {0.0, 0.0, 0.0};
  REQUIRE(hjt_controller_attainable(h.ctrl, origin, at0.data(), at0.size()) == HJT_OK);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int k = 0; k < 50; ++k) {
    const double s[3] = {u(rng), u(rng), u(rng)};
    REQUIRE(hjt_controller_attainable(h.ctrl, s, at.data(), at.size()) == HJT_OK);
    hjt_asmpc_out out;
    REQUIRE(hjt_asmpc_step(h.ctrl, s, &out) >= 0);
    for (int d = 0; d < 3; ++d) CHECK(at[out.point * 3 + d] == out.predicted[d]);
    // SE(2): the cloud at s is the cloud at the origin rotated by psi and moved to (x, y).
    const double c = std::cos(s[2]), sn = std::sin(s[2]);
    for (std::size_t j = 0; j < 15; ++j) {
      CHECK(at[j * 3 + 0] == Approx(s[0] + c * at0[j * 3] - sn * at0[j * 3 + 1]).margin(1e-12));
      CHECK(at[j * 3 + 1] == Approx(s[1] + sn * at0[j * 3] + c * at0[j * 3 + 1]).margin(1e-12));
      CHECK(at[j * 3 + 2] == Approx(s[2] + at0[j * 3 + 2]).margin(1e-12));
    }
  }
  CHECK(hjt_controller_attainable(h.ctrl, origin, at.data(), at.size() - 1) == HJT_ERR_ARGUMENT);
  const double bad[3] = {NAN, 0.0, 0.0};
  CHECK(hjt_controller_attainable(h.ctrl, bad, at.data(), at.size()) == HJT_ERR_ARGUMENT);
  CHECK(hjt_controller_attainable(nullptr, origin, at.data(), at.size()) == HJT_ERR_ARGUMENT);
}
