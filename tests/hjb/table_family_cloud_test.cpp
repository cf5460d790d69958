// The family of a table's SE(2) clouds: one axis per non-pose state over the table's range and
// nodes (the AUV's u, v, r), resampled on request, refused past the runtime's limits.
#include <catch2/catch.hpp>
#include <cmath>

#include "hjtab/error.hpp"
#include "hjtab/hjb/situation_cloud.hpp"

using namespace hjtab;

namespace {
std::vector<Axis> auv_axes() {
  return {{"x", -4, 4, 5, false, "m"},          {"y", -4, 4, 5, false, "m"},
          {"psi", -M_PI, M_PI, 6, true, "rad"}, {"u", 0, 1, 3, false, ""},
          {"v", -0.2, 0.2, 3, false, ""},       {"r", -0.5, 0.5, 4, false, ""}};
}
}  // namespace

TEST_CASE("table_family: the auv3dof table's u, v, r axes", "[hjb][cloud]") {
  const auto fam = hjb::table_family(auv_axes(), 6, {0, 1, 2}, {}, "t.hjt");
  REQUIRE(fam.size() == 3);
  const double lo[3] = {0, -0.2, -0.5}, hi[3] = {1, 0.2, 0.5};
  const std::size_t n[3] = {3, 3, 4};
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(fam[k].state_index == 3 + k);
    CHECK(fam[k].lo == lo[k]);
    CHECK(fam[k].hi == hi[k]);
    CHECK(fam[k].n == n[k]);
  }
  // Resampled: the same ranges, other counts; one node is the range's middle.
  const auto two = hjb::table_family(auv_axes(), 6, {0, 1, 2}, {5, 2, 1}, "t.hjt");
  CHECK(two[0].n == 5);
  CHECK(two[1].lo == -0.2);
  CHECK(two[1].hi == 0.2);
  CHECK(two[2].n == 1);
  CHECK(two[2].lo == 0.0);
  // Another axis count than the model's states: no family (the caller's cloud at the reference).
  const std::vector<Axis> all = auv_axes(), pose(all.begin(), all.begin() + 3);
  CHECK(hjb::table_family(pose, 6, {0, 1, 2}, {}, "t").empty());
  CHECK_THROWS_WITH(hjb::table_family(auv_axes(), 6, {0, 1, 2}, {2, 2}, "t.hjt"),
                    "t.hjt: family nodes: 2 counts, expected one per non-pose axis (3: u, v, r)");
  CHECK_THROWS_WITH(hjb::table_family(auv_axes(), 6, {0, 1, 2}, {3, 0, 3}, "t.hjt"),
                    "t.hjt: family nodes of axis 'v': 0, expected 1..4096");
  // A periodic non-pose axis ends one spacing before hi (hi is node 0 again).
  auto axes = auv_axes();
  axes[5] = {"r", 0, 1, 4, true, ""};
  CHECK(hjb::table_family(axes, 6, {0, 1, 2}, {}, "t")[2].hi == Approx(0.75));
  // Five non-pose axes: past HJT_CLOUD_MAX_FAMILY.
  std::vector<Axis> eight = auv_axes();
  eight.push_back({"a", 0, 1, 2, false, ""});
  eight.push_back({"b", 0, 1, 2, false, ""});
  CHECK_THROWS_WITH(hjb::table_family(eight, 8, {0, 1, 2}, {}, "t"),
                    "t: 5 non-pose axes (u, v, r, a, b): a cloud family has at most 4 axes (the "
                    "runtime's HJT_CLOUD_MAX_FAMILY)");
}
