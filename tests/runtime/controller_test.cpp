// hjt_asmpc_step against an independent brute-force argmin; situations, obstacles, simplex
// estimator, outside policy, concurrency and bounded work.
#include <catch2/catch.hpp>
#include <chrono>
#include <cstring>
#include <cmath>
#include <random>
#include <thread>

#include "controller_support.hpp"
#include "hjtab/hjb/models.hpp"

using namespace hjtab;
using test::Handle;
using test::open_controller;

namespace {

constexpr double kDelta = 1.0;

Grid pose_grid() {
  return Grid({{"x", -5.0, 5.0, 41, false, "m"}, {"y", -5.0, 5.0, 41, false, "m"},
               {"psi", -M_PI, M_PI, 32, true, "rad"}});
}

double smooth_v(const double* x, double w) {
  return 0.5 * std::hypot(x[0] - 1 - w, x[1] + 0.5) + 0.3 * (1 - std::cos(x[2] - 0.7)) + 0.1 * std::sin(x[0]);
}

hjb::CloudOptions unicycle_cloud_options() {
  hjb::CloudOptions o;
  o.horizon = kDelta;
  o.levels = {5, 9};
  o.max_step = 0.01;
  o.control_weights = {0.1, 0.05};
  return o;
}

// Closed-form unicycle endpoint from pose s under constant (v, omega) for time d.
void unicycle_end(const double* s, double v, double w, double d, double* out) {
  double lx, ly;
  if (std::abs(w) < 1e-12) {
    lx = v * d, ly = 0;
  } else {
    lx = v / w * std::sin(w * d), ly = v / w * (1 - std::cos(w * d));
  }
  out[0] = s[0] + std::cos(s[2]) * lx - std::sin(s[2]) * ly;
  out[1] = s[1] + std::sin(s[2]) * lx + std::cos(s[2]) * ly;
  out[2] = s[2] + w * d;
}

struct Brute {
  double value;
  double v, w;
  double end[3];
};

// The argmin computed with the offline Grid interpolation and the closed-form endpoints.
Brute brute_force(const TableSet& set, std::size_t sit, const double* s,
                  const std::vector<hjt_obstacle>& obstacles = {}, double ow = 10, double ds = 0.5) {
  Brute best{INFINITY, 0, 0, {0, 0, 0}};
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 9; ++j) {
      const double v = 0.25 * i, w = -1.0 + 0.25 * j;
      double e[3];
      unicycle_end(s, v, w, kDelta, e);
      const auto loc = set.grid().locate(e);
      double J = kDelta * (1 + 0.1 * v * v + 0.05 * w * w) +
                 set.grid().interpolate(set.table(sit).values, loc) + set.outside_slope * loc.outside_distance;
      for (const auto& o : obstacles)
        J += hjt_obstacle_penalty(ow, ds, std::hypot(e[0] - o.x, e[1] - o.y) - o.radius);
      if (J < best.value) best = {J, v, w, {e[0], e[1], e[2]}};
    }
  return best;
}

TableSet two_situations() {
  TableSet set(pose_grid(), {"w"});
  for (double w : {0.0, 1.0}) set.add({w}, test::table_of(set.grid(), [w](const double* x) { return smooth_v(x, w); }));
  set.outside_slope = 3.0;
  return set;
}

}  // namespace

TEST_CASE("AS-MPC step equals a brute-force argmin", "[runtime][controller]") {
  test::TempDir dir;
  const TableSet set = two_situations();
  const auto cloud = hjb::make_cloud_section(hjb::Unicycle{}, unicycle_cloud_options());
  for (auto type : {formats::ValueType::kFloat64, formats::ValueType::kFloat32}) {
    test::write_with_clouds(dir / "u.hjt", set, {cloud}, type);
    TableSet stored = formats::read_hjt(dir / "u.hjt");  // float32 rounding included
    Handle h = open_controller(dir / "u.hjt");
    hjt_cloud_info info;
    REQUIRE(hjt_controller_cloud(h.ctrl, &info) == HJT_OK);
    CHECK(info.point_count == 45);
    CHECK(info.flags == HJT_CLOUD_SE2);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(-4, 4), up(-7, 7);
    int mismatches = 0;
    for (std::uint32_t sit = 0; sit < 2; ++sit) {
      REQUIRE(hjt_controller_set_situation(h.ctrl, sit) == HJT_OK);
      for (int k = 0; k < 300; ++k) {
        const double s[3] = {ux(rng), ux(rng), up(rng)};
        hjt_asmpc_out out;
        REQUIRE(hjt_asmpc_step(h.ctrl, s, &out) >= 0);
        const Brute b = brute_force(stored, sit, s);
        mismatches += out.control[0] != Approx(b.v).margin(1e-12) || out.control[1] != Approx(b.w).margin(1e-12);
        CHECK(out.value == Approx(b.value).margin(1e-7));
        CHECK(out.predicted[0] == Approx(b.end[0]).margin(1e-7));
        CHECK(out.predicted[1] == Approx(b.end[1]).margin(1e-7));
        CHECK(out.value == Approx(out.running_cost + out.table_value + out.penalty).margin(1e-12));
      }
    }
    CHECK(mismatches == 0);
  }
}

TEST_CASE("obstacle penalties change the argmin as the brute force says", "[runtime][controller]") {
  CHECK(hjt_obstacle_penalty(10, 0.5, 0.5) == 0.0);
  CHECK(hjt_obstacle_penalty(10, 0.5, 2.0) == 0.0);
  CHECK(hjt_obstacle_penalty(10, 0.5, 0.0) == Approx(10.0));
  CHECK(hjt_obstacle_penalty(10, 0.5, 0.25) == Approx(2.5));
  CHECK(hjt_obstacle_penalty(10, 0.5, -0.5) == Approx(40.0));
  test::TempDir dir;
  const TableSet set = two_situations();
  test::write_with_clouds(dir / "u.hjt", set, {hjb::make_cloud_section(hjb::Unicycle{}, unicycle_cloud_options())});
  Handle h = open_controller(dir / "u.hjt");
  const double s[3] = {-2.0, -0.5, 0.0};  // heading straight at the valley of V
  hjt_asmpc_out free_out, blocked;
  hjt_asmpc_step(h.ctrl, s, &free_out);
  const std::vector<hjt_obstacle> obs{{free_out.predicted[0], free_out.predicted[1], 0.3}, {3, 3, 0.5}};
  REQUIRE(hjt_controller_set_obstacles(h.ctrl, obs.data(), 2) == HJT_OK);
  hjt_asmpc_step(h.ctrl, s, &blocked);
  const Brute b = brute_force(set, 0, s, obs);
  CHECK(blocked.control[0] == Approx(b.v).margin(1e-12));
  CHECK(blocked.control[1] == Approx(b.w).margin(1e-12));
  CHECK(blocked.value == Approx(b.value).margin(1e-7));
  const double moved = std::hypot(blocked.predicted[0] - free_out.predicted[0], blocked.predicted[1] - free_out.predicted[1]);
  CHECK(moved > 0.3);  // the old optimum lies inside the obstacle now
  CHECK(hjt_controller_set_obstacles(h.ctrl, obs.data(), 17) == HJT_ERR_ARGUMENT);  // capacity 16
}

TEST_CASE("situation selection: nearest and inverse-distance interpolation", "[runtime][controller]") {
  test::TempDir dir;
  Grid g({{"x", 0.0, 1.0, 5, false, "m"}, {"y", 0.0, 1.0, 5, false, "m"}});
  TableSet set(g, {"current"});
  for (double c : {0.0, 0.5, 2.0}) set.add({c}, test::table_of(g, [c](const double* x) { return x[0] + x[1] + c; }));
  test::write_with_clouds(dir / "s.hjt", set, {hjb::make_cloud_section(hjb::Integrator2{}, [] {
                            hjb::CloudOptions o;
                            o.horizon = 0.1;
                            o.levels = {2, 8};
                            return o;
                          }())});
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  Handle h = open_controller(dir / "s.hjt", &o);
  const double x[2] = {0.3, 0.6};
  double v;
  const double p1 = 1.4;
  REQUIRE(hjt_controller_set_params(h.ctrl, &p1) == HJT_OK);
  REQUIRE(hjt_controller_value(h.ctrl, x, &v) == HJT_OK);
  CHECK(v == Approx(0.9 + 2.0));  // nearest of {0, 0.5, 2} to 1.4 is 2
  o.situation_mode = HJT_SITUATION_INTERPOLATED;
  Handle hi = open_controller(dir / "s.hjt", &o);
  REQUIRE(hjt_controller_set_params(hi.ctrl, &p1) == HJT_OK);
  REQUIRE(hjt_controller_value(hi.ctrl, x, &v) == HJT_OK);
  CHECK(v == Approx(0.9 + 1.4));  // two nearest, inverse distance: linear in the parameter
  const double p0 = 0.5;
  REQUIRE(hjt_controller_set_params(hi.ctrl, &p0) == HJT_OK);
  REQUIRE(hjt_controller_value(hi.ctrl, x, &v) == HJT_OK);
  CHECK(v == Approx(0.9 + 0.5));
}

TEST_CASE("simplex estimator (Proposition 3): exact on affine V, within its bound", "[runtime][controller]") {
  test::TempDir dir;
  Grid g({{"x", -1.0, 1.0, 21, false, "m"}, {"y", -1.0, 1.0, 11, false, "m"}, {"z", 0.0, 2.0, 9, false, "m"}});
  TableSet affine(g, {});
  affine.add({}, test::table_of(g, [](const double* x) { return 1 + 2 * x[0] - 3 * x[1] + 0.5 * x[2]; }));
  TableSet smooth(g, {});
  smooth.add({}, test::table_of(g, [](const double* x) { return std::sin(2 * x[0]) * std::cos(x[1]) + x[2] * x[2]; }));
  hjb::CloudOptions co;
  co.horizon = 0.1;
  co.levels = {2, 4, 3};
  const auto cloud = hjb::make_cloud_section(hjb::Integrator3{}, co);
  test::write_with_clouds(dir / "a.hjt", affine, {cloud});
  test::write_with_clouds(dir / "s.hjt", smooth, {cloud});
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.interpolation = HJT_INTERP_SIMPLEX;
  Handle ha = open_controller(dir / "a.hjt", &o);
  Handle hs = open_controller(dir / "s.hjt", &o);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  double worst_excess = -INFINITY, worst_error = 0;
  for (int k = 0; k < 2000; ++k) {
    const double x[3] = {-1 + 2 * u(rng), -1 + 2 * u(rng), 2 * u(rng)};
    double v;
    REQUIRE(hjt_controller_value(ha.ctrl, x, &v) == HJT_OK);
    CHECK(v == Approx(1 + 2 * x[0] - 3 * x[1] + 0.5 * x[2]).margin(1e-12));
    REQUIRE(hjt_controller_value(hs.ctrl, x, &v) == HJT_OK);
    // Prop. 3: |V - V~| <= max |V_i - V_j| + c delta; c = |grad V| <= sqrt(4 + 1 + 16), delta =
    // the cell diagonal. The interpolation error itself is O(h^2): checked separately.
    const auto loc = g.locate(x);
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t c = 0; c < 8; ++c) {
      const std::size_t idx[3] = {(c & 1) ? loc.upper[0] : loc.lower[0], (c & 2) ? loc.upper[1] : loc.lower[1],
                                  (c & 4) ? loc.upper[2] : loc.lower[2]};
      lo = std::min(lo, smooth.table(0).values[g.flat_index(idx)]);
      hi = std::max(hi, smooth.table(0).values[g.flat_index(idx)]);
    }
    const double exact = std::sin(2 * x[0]) * std::cos(x[1]) + x[2] * x[2];
    const double c_delta = std::sqrt(21.0) * std::sqrt(0.1 * 0.1 + 0.2 * 0.2 + 0.25 * 0.25);
    worst_excess = std::max(worst_excess, std::abs(v - exact) - (hi - lo) - c_delta);
    worst_error = std::max(worst_error, std::abs(v - exact));
  }
  INFO("simplex estimator max error " << worst_error);
  CHECK(worst_error < 0.05);  // second derivatives <= 4, spacing <= 0.25: h^2 M / 8 per axis
  CHECK(worst_excess <= 0.0);
}

TEST_CASE("outside the grid: clamp plus slope, reported", "[runtime][controller]") {
  test::TempDir dir;
  const TableSet set = two_situations();
  test::write_with_clouds(dir / "u.hjt", set, {hjb::make_cloud_section(hjb::Unicycle{}, unicycle_cloud_options())});
  Handle h = open_controller(dir / "u.hjt");
  const double s[3] = {9.0, 0.0, M_PI};  // facing the box; every point is outside x <= 5
  hjt_asmpc_out out;
  CHECK(hjt_asmpc_step(h.ctrl, s, &out) == HJT_OUTSIDE);
  double ref;
  CHECK(hjt_value(h.table, 0, out.predicted, &ref) == HJT_OUTSIDE);
  CHECK(out.table_value == Approx(ref).margin(1e-12));
  CHECK(out.predicted[0] < 9.0);  // the slope pulls the vehicle back toward the box
  // A heading so large that it has no digits left below 2 pi still gives a valid, finite step.
  const double huge[3] = {0.0, 0.0, 1e300};
  CHECK(hjt_asmpc_step(h.ctrl, huge, &out) == HJT_OK);
  CHECK(std::isfinite(out.value));
  const double bad[3] = {NAN, 0, 0};
  CHECK(hjt_asmpc_step(h.ctrl, bad, &out) == HJT_ERR_ARGUMENT);
  CHECK(hjt_asmpc_step(nullptr, s, &out) == HJT_ERR_ARGUMENT);
}

TEST_CASE("concurrent steps on one controller agree with serial ones", "[runtime][controller]") {
  test::TempDir dir;
  const TableSet set = two_situations();
  test::write_with_clouds(dir / "u.hjt", set, {hjb::make_cloud_section(hjb::Unicycle{}, unicycle_cloud_options())});
  Handle h = open_controller(dir / "u.hjt");
  constexpr int kStates = 400, kThreads = 4;
  std::vector<double> states(3 * kStates);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-4, 4);
  for (double& s : states) s = u(rng);
  std::vector<std::uint32_t> serial(kStates);
  for (int i = 0; i < kStates; ++i) {
    hjt_asmpc_out out;
    hjt_asmpc_step(h.ctrl, &states[3 * i], &out);
    serial[i] = out.point;
  }
  std::vector<int> wrong(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 5; ++rep)
        for (int i = 0; i < kStates; ++i) {
          hjt_asmpc_out out;
          double v;
          hjt_asmpc_step(h.ctrl, &states[3 * i], &out);
          hjt_value(h.table, 0, &states[3 * i], &v);
          wrong[t] += out.point != serial[i];
        }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) CHECK(wrong[t] == 0);
}

TEST_CASE("bounded work: inside, outside and wrapped states cost the same", "[runtime][controller]") {
  test::TempDir dir;
  const TableSet set = two_situations();
  test::write_with_clouds(dir / "u.hjt", set, {hjb::make_cloud_section(hjb::Unicycle{}, [] {
                            auto o = unicycle_cloud_options();
                            o.levels = {20, 50};
                            return o;
                          }())});
  Handle h = open_controller(dir / "u.hjt");
  const double states[3][3] = {{0.1, 0.2, 0.3}, {40.0, -30.0, 0.3}, {0.1, 0.2, 1e4}};
  double best[3];
  for (int s = 0; s < 3; ++s) {
    best[s] = INFINITY;
    for (int rep = 0; rep < 200; ++rep) {
      hjt_asmpc_out out;
      const auto t0 = std::chrono::steady_clock::now();
      hjt_asmpc_step(h.ctrl, states[s], &out);
      const auto t1 = std::chrono::steady_clock::now();
      best[s] = std::min(best[s], std::chrono::duration<double>(t1 - t0).count());
    }
  }
  const double lo = std::min({best[0], best[1], best[2]}), hi = std::max({best[0], best[1], best[2]});
  INFO("best step times [s]: " << best[0] << " " << best[1] << " " << best[2]);
  CHECK(hi < 3.0 * lo);
}

TEST_CASE("create refuses missing or malformed clouds and bad options", "[runtime][controller]") {
  test::TempDir dir;
  const TableSet set = two_situations();
  auto cloud = hjb::make_cloud_section(hjb::Unicycle{}, unicycle_cloud_options());
  hjt_status st;
  auto try_create = [&](const std::vector<std::vector<unsigned char>>& clouds, const hjt_controller_options* o) {
    test::write_with_clouds(dir / "m.hjt", set, clouds);
    hjt_table* t = hjt_open((dir / "m.hjt").c_str(), &st);
    REQUIRE(t);
    hjt_controller* c = hjt_controller_create(t, o, &st);
    hjt_controller_destroy(c);
    hjt_close(t);
    return c != nullptr;
  };
  CHECK_FALSE(try_create({}, nullptr));
  CHECK(st == HJT_ERR_MISSING);
  auto truncated = cloud;
  truncated.resize(truncated.size() - 8);
  CHECK_FALSE(try_create({truncated}, nullptr));
  CHECK(st == HJT_ERR_LAYOUT);
  auto bad_index = cloud;  // the first sequence entry points past the alphabet
  hjt_cloud_header h;
  std::memcpy(&h, cloud.data(), sizeof h);
  const std::size_t seq_at = sizeof h + h.alphabet_size * h.control_dim * 8 + h.point_count * (h.state_dim + 1) * 8;
  const std::uint32_t k = h.alphabet_size;
  std::memcpy(bad_index.data() + seq_at, &k, 4);
  CHECK_FALSE(try_create({bad_index}, nullptr));
  CHECK(st == HJT_ERR_LAYOUT);
  auto nan_end = cloud;
  const double nan = NAN;
  std::memcpy(nan_end.data() + sizeof h + h.alphabet_size * h.control_dim * 8, &nan, 8);
  CHECK_FALSE(try_create({nan_end}, nullptr));
  CHECK(st == HJT_ERR_LAYOUT);
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.cloud = 1;  // only one cloud
  CHECK_FALSE(try_create({cloud}, &o));
  CHECK(st == HJT_ERR_MISSING);
  hjt_controller_default_options(&o);
  o.table_axes_count = 3;
  o.table_axes[0] = 0, o.table_axes[1] = 1, o.table_axes[2] = 5;  // the unicycle has 3 states
  CHECK_FALSE(try_create({cloud}, &o));
  CHECK(st == HJT_ERR_ARGUMENT);
  CHECK(try_create({cloud, cloud}, nullptr));
  CHECK(st == HJT_OK);
}

TEST_CASE("situation interpolation: a current between two swept gives a step between theirs; "
          "outside the range it is clamped with a status",
          "[runtime][controller]") {
  test::TempDir dir;
  Grid g({{"x", -2.0, 2.0, 21, false, "m"}, {"y", -2.0, 2.0, 21, false, "m"}});
  TableSet set(g, {"current"});
  for (double c : {0.0, 0.4})  // the value rises toward +x more steeply in the stronger current
    set.add({c}, test::table_of(g, [c](const double* x) { return (1.0 + c) * x[0] + 0.1 * x[1]; }));
  test::write_with_clouds(dir / "s.hjt", set, {hjb::make_cloud_section(hjb::Integrator2{}, [] {
                            hjb::CloudOptions o;
                            o.horizon = 0.2;
                            o.levels = {2, 16};
                            return o;
                          }())});
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.situation_mode = HJT_SITUATION_INTERPOLATED;
  Handle h = open_controller(dir / "s.hjt", &o);
  const double x[2] = {0.5, 0.5};
  const auto step_at = [&](double current, hjt_status want) {
    REQUIRE(hjt_controller_set_params(h.ctrl, &current) == want);
    hjt_asmpc_out out;
    REQUIRE(hjt_asmpc_step(h.ctrl, x, &out) == HJT_OK);
    return out;
  };
  const hjt_asmpc_out a = step_at(0.0, HJT_OK), b = step_at(0.4, HJT_OK), m = step_at(0.2, HJT_OK);
  CHECK(m.table_value > std::min(a.table_value, b.table_value));
  CHECK(m.table_value < std::max(a.table_value, b.table_value));
  double v0, v1, vm;
  REQUIRE(hjt_controller_value(h.ctrl, x, &vm) == HJT_OK);
  CHECK(vm == Approx(1.2 * 0.5 + 0.05));  // the blend is linear between the two situations
  // Beyond the swept range: clamped to the edge situation (not extrapolated), with HJT_OUTSIDE.
  const hjt_asmpc_out hi = step_at(0.9, HJT_OUTSIDE);
  REQUIRE(hjt_controller_value(h.ctrl, x, &v1) == HJT_OK);
  CHECK(v1 == Approx(1.4 * 0.5 + 0.05));
  CHECK(hi.table_value == Approx(b.table_value));
  const hjt_asmpc_out lo = step_at(-0.3, HJT_OUTSIDE);
  REQUIRE(hjt_controller_value(h.ctrl, x, &v0) == HJT_OK);
  CHECK(v0 == Approx(1.0 * 0.5 + 0.05));
  CHECK(lo.table_value == Approx(a.table_value));
  CHECK(std::string(hjt_status_message(HJT_OUTSIDE)).size() > 0);
}
