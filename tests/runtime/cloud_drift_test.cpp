// Clouds that carry the situation's current (issue 20 item 1): the cloud is built in still water
// and the controller adds the current as a uniform drift, per situation or as measured.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "controller_support.hpp"
#include "hjtab/hjb/situation_cloud.hpp"
#include "hjtab/hjt_controller.h"

using namespace hjtab;

namespace {

hjb::CloudOptions auv_options() {
  hjb::CloudOptions o;
  o.horizon = 1.0;
  o.levels = {3, 5};
  o.switches = 1;
  o.ras_steps = 4;
  o.max_step = 0.05;
  return o;
}

Grid pose_grid() {
  return Grid({{"x", -10, 10, 41}, {"y", -10, 10, 41}, {"psi", 0, 2 * M_PI, 32, true}});
}

Table pose_table() {
  return test::table_of(pose_grid(), [](const double* x) { return test::turn_then_go(x, 6, 2, 0.5, 1.5, 0.6); });
}

// The endpoint of control sequence j (the last segment's index fastest) integrated with `m`.
std::vector<double> rk4_endpoint(const hjb::AuvKinematic& m, const hjb::CloudOptions& o,
                                 const std::vector<std::vector<double>>& alphabet, std::size_t j,
                                 const double* x0) {
  const std::size_t S = o.switches + 1, K = alphabet.size();
  std::vector<double> controls(S * 2);
  for (std::size_t s = S; s-- > 0; j /= K)
    for (std::size_t q = 0; q < 2; ++q) controls[s * 2 + q] = alphabet[j % K][q];
  std::vector<double> x(3);
  double cost = 0;
  hjb::detail::integrate<hjb::AuvKinematic>(&m, x0, controls.data(), S, o.horizon / double(S),
                                            o.max_step, o, x.data(), &cost);
  return x;
}

}  // namespace

TEST_CASE("cloud endpoints with a current equal RK4 of the model in that current", "[runtime][cloud][drift]") {
  hjb::AuvKinematic m;
  m.current = {0.3, -0.1};
  const hjb::CloudOptions o = auv_options();
  const auto cloud = hjb::make_cloud_section(m, o);
  hjt_cloud_header h;
  std::memcpy(&h, cloud.data(), sizeof h);
  CHECK(h.drift_count == 1);
  CHECK(h.flags == HJT_CLOUD_SE2);  // in still water the model is SE(2)-invariant again

  test::TempDir dir;
  TableSet set(pose_grid(), {});
  set.add({}, pose_table());
  test::write_with_clouds(dir.path() / "t.hjt", set, {cloud});
  test::Handle c = test::open_controller(dir.path() / "t.hjt");
  double drift[3];
  REQUIRE(hjt_controller_drift(c.ctrl, drift) == HJT_OK);
  CHECK(drift[0] == 0.3);
  CHECK(drift[1] == -0.1);
  CHECK(drift[2] == 0.0);

  const auto lo = m.control_lower(), hi = m.control_upper();
  const auto alphabet = hjb::cloud_alphabet({lo.begin(), lo.end()}, {hi.begin(), hi.end()}, o);
  const double x0[3] = {-2.0, 1.5, 2.2};
  std::vector<double> pts(std::size_t{h.point_count} * 3);
  REQUIRE(hjt_controller_attainable(c.ctrl, x0, pts.data(), pts.size()) == HJT_OK);
  double worst = 0;
  for (std::size_t j = 0; j < h.point_count; ++j) {
    const auto e = rk4_endpoint(m, o, alphabet, j, x0);
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(pts[j * 3 + k] - e[k]));
  }
  INFO("largest endpoint difference " << worst);
  CHECK(worst < 1e-9);

  // The step's z* is the RK4 endpoint of the chosen sequence in the current.
  hjt_asmpc_out out;
  REQUIRE(hjt_asmpc_step(c.ctrl, x0, &out) == HJT_OK);
  const auto e = rk4_endpoint(m, o, alphabet, out.point, x0);
  for (int k = 0; k < 3; ++k) CHECK(std::abs(out.predicted[k] - e[k]) < 1e-9);

  // RAS: the stored constant-control sub-step samples move with the current too. From the state
  // the plan expects after one sub-step, the best constant control hits z*_1 exactly (miss 0).
  hjt_ras_out ras;
  std::vector<double> after(3);
  {
    double cost = 0;
    hjb::detail::integrate<hjb::AuvKinematic>(&m, x0, out.controls, 1, o.horizon / 4, o.max_step, o,
                                              after.data(), &cost);
  }
  REQUIRE(hjt_rasmpc_substep(c.ctrl, &out, 1, x0, &ras) == HJT_OK);
  for (int k = 0; k < 3; ++k) CHECK(std::abs(ras.target[k] - after[k]) < 1e-9);
}

TEST_CASE("per-situation drifts follow the situation blend and a measured current", "[runtime][cloud][drift]") {
  std::vector<hjb::AnyModel> models;
  hjb::AuvKinematic a, b;
  a.current = {0.2, 0.0};
  b.current = {0.0, -0.4};
  models.emplace_back(a);
  models.emplace_back(b);
  const hjb::CloudOptions o = auv_options();
  const auto cloud = hjb::make_situation_cloud(models, o);
  hjt_cloud_header h;
  std::memcpy(&h, cloud.data(), sizeof h);
  REQUIRE(h.drift_count == 2);

  test::TempDir dir;
  TableSet set(pose_grid(), {"current"});
  set.add({0.0}, pose_table());
  set.add({1.0}, pose_table());
  test::write_with_clouds(dir.path() / "t.hjt", set, {cloud});
  hjt_controller_options opt;
  hjt_controller_default_options(&opt);
  opt.situation_mode = HJT_SITUATION_INTERPOLATED;
  test::Handle c = test::open_controller(dir.path() / "t.hjt", &opt);
  double d[3];
  REQUIRE(hjt_controller_set_situation(c.ctrl, 1) == HJT_OK);
  hjt_controller_drift(c.ctrl, d);
  CHECK(d[0] == 0.0);
  CHECK(d[1] == -0.4);
  const double p = 0.25;  // a quarter of the way: weights 3/4 and 1/4 by inverse distance
  REQUIRE(hjt_controller_set_params(c.ctrl, &p) == HJT_OK);
  hjt_controller_drift(c.ctrl, d);
  CHECK(d[0] == Approx(0.75 * 0.2));
  CHECK(d[1] == Approx(0.25 * -0.4));

  // A measured current overrides the table's until it is cleared.
  const double measured[3] = {0.1, 0.1, 0.0};
  REQUIRE(hjt_controller_set_drift(c.ctrl, measured) == HJT_OK);
  REQUIRE(hjt_controller_set_situation(c.ctrl, 0) == HJT_OK);
  hjt_controller_drift(c.ctrl, d);
  CHECK(d[0] == 0.1);
  const double x0[3] = {0, 0, 0};
  hjt_asmpc_out with_measured;
  REQUIRE(hjt_asmpc_step(c.ctrl, x0, &with_measured) == HJT_OK);
  REQUIRE(hjt_controller_set_drift(c.ctrl, nullptr) == HJT_OK);
  hjt_controller_drift(c.ctrl, d);
  CHECK(d[0] == 0.2);
  const double turning[3] = {0.1, 0.1, 0.05};  // a current does not turn the vehicle
  CHECK(hjt_controller_set_drift(c.ctrl, turning) == HJT_ERR_ARGUMENT);

  // Situations that differ in more than the current cannot share one cloud.
  hjb::AuvKinematic faster = a;
  faster.umax = a.umax + 0.5;
  models.emplace_back(faster);
  try {
    hjb::make_situation_cloud(models, o);
    FAIL("expected a refusal");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::kUnsupported);
    CHECK(std::string(e.what()).find("situation 2 differs from situation 0 in more than its current") !=
          std::string::npos);
  }
}

TEST_CASE("a drift table that does not fit the table is refused at open", "[runtime][cloud][drift][hostile]") {
  hjb::AuvKinematic a, b, c3;
  a.current = {0.2, 0.0};
  b.current = {0.0, 0.1};
  c3.current = {0.1, 0.1};
  const auto cloud = hjb::make_situation_cloud({a, b, c3}, auv_options());  // 3 drifts
  test::TempDir dir;
  TableSet set(pose_grid(), {"current"});
  set.add({0.0}, pose_table());
  set.add({1.0}, pose_table());
  test::write_with_clouds(dir.path() / "t.hjt", set, {cloud});
  hjt_status st;
  hjt_table* t = hjt_open((dir.path() / "t.hjt").c_str(), &st);
  REQUIRE(st == HJT_OK);
  CHECK(hjt_controller_create(t, nullptr, &st) == nullptr);
  CHECK(st == HJT_ERR_LAYOUT);  // 3 drifts for 2 situations

  // A non-finite drift with the section's hash made valid again is refused as well.
  auto bad = hjb::make_situation_cloud({a, b}, auv_options());
  const double inf = INFINITY;
  std::memcpy(bad.data() + bad.size() - 8, &inf, 8);
  test::write_with_clouds(dir.path() / "u.hjt", set, {bad});
  hjt_table* u = hjt_open((dir.path() / "u.hjt").c_str(), &st);
  REQUIRE(st == HJT_OK);
  CHECK(hjt_controller_create(u, nullptr, &st) == nullptr);
  CHECK(st == HJT_ERR_LAYOUT);
  hjt_close(u);
  hjt_close(t);
}

TEST_CASE("the prediction miss in a 0.3 m/s current drops with a drifting cloud", "[runtime][cloud][drift]") {
  hjb::AuvKinematic plant;
  plant.current = {0.0, 0.3};
  const hjb::CloudOptions o = auv_options();
  test::TempDir dir;
  TableSet set(pose_grid(), {});
  set.add({}, pose_table());
  test::write_with_clouds(dir.path() / "t.hjt", set,
                          {hjb::make_cloud_section(hjb::still_water(plant), o), hjb::make_cloud_section(plant, o)});
  double miss[2] = {0, 0};
  for (std::uint32_t which = 0; which < 2; ++which) {
    hjt_controller_options opt;
    hjt_controller_default_options(&opt);
    opt.cloud = which;
    test::Handle c = test::open_controller(dir.path() / "t.hjt", &opt);
    double x[3] = {-6, -4, 0.3};
    const int steps = 8;
    for (int k = 0; k < steps; ++k) {
      hjt_asmpc_out out;
      REQUIRE(hjt_asmpc_step(c.ctrl, x, &out) == HJT_OK);
      std::vector<double> next(3);
      double cost = 0;
      hjb::detail::integrate<hjb::AuvKinematic>(&plant, x, out.controls, o.switches + 1,
                                                o.horizon / double(o.switches + 1), o.max_step, o,
                                                next.data(), &cost);
      miss[which] += std::hypot(next[0] - out.predicted[0], next[1] - out.predicted[1]) / steps;
      std::memcpy(x, next.data(), sizeof x);
    }
  }
  std::printf("mean prediction miss over 8 steps in a 0.3 m/s current: still-water cloud %.6f m, "
              "drifting cloud %.3g m\n", miss[0], miss[1]);
  CHECK(miss[0] == Approx(0.3).epsilon(1e-9));  // w * Delta, every step
  CHECK(miss[1] < 1e-9);
}

TEST_CASE("the drift estimator learns an unknown current from the prediction misses", "[runtime][cloud][drift]") {
  hjb::AuvKinematic plant;
  plant.current = {-0.2, 0.3};
  const hjb::CloudOptions o = auv_options();
  test::TempDir dir;
  TableSet set(pose_grid(), {});
  set.add({}, pose_table());
  test::write_with_clouds(dir.path() / "t.hjt", set, {hjb::make_cloud_section(hjb::still_water(plant), o)});
  test::Handle c = test::open_controller(dir.path() / "t.hjt");
  double x[3] = {-6, -4, 0.3};
  double estimate[3] = {0, 0, 0}, first_miss = 0, last_miss = 0;
  for (int k = 0; k < 12; ++k) {
    hjt_asmpc_out out;
    REQUIRE(hjt_asmpc_step(c.ctrl, x, &out) == HJT_OK);
    std::vector<double> next(3);
    double cost = 0;
    hjb::detail::integrate<hjb::AuvKinematic>(&plant, x, out.controls, o.switches + 1,
                                              o.horizon / double(o.switches + 1), o.max_step, o,
                                              next.data(), &cost);
    const double miss = std::hypot(next[0] - out.predicted[0], next[1] - out.predicted[1]);
    if (k == 0) first_miss = miss;
    last_miss = miss;
    REQUIRE(hjt_controller_estimate_drift(c.ctrl, &out, next.data(), 0.5, estimate) == HJT_OK);
    CHECK(estimate[2] == 0.0);  // the heading never drifts
    REQUIRE(hjt_controller_set_drift(c.ctrl, estimate) == HJT_OK);
    std::memcpy(x, next.data(), sizeof x);
  }
  std::printf("drift estimator (gain 0.5): miss %.4f m at step 1, %.2g m at step 12; estimate (%.6f, %.6f)\n",
              first_miss, last_miss, estimate[0], estimate[1]);
  CHECK(first_miss == Approx(std::hypot(0.2, 0.3)));
  CHECK(std::abs(estimate[0] + 0.2) < 1e-3);  // halves each step: 0.36 * 2^-12
  CHECK(std::abs(estimate[1] - 0.3) < 1e-3);
  CHECK(last_miss < 1e-3);
  hjt_asmpc_out dummy{};
  CHECK(hjt_controller_estimate_drift(c.ctrl, &dummy, x, 0.0, estimate) == HJT_ERR_ARGUMENT);  // gain
}
