// RAS-MPC with a backward set over piecewise-constant controls (one switch at a sub-step boundary)
// against a brute force over closed-form unicycle arcs, and in a closed loop with a current.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "controller_support.hpp"
#include "hjtab/hjb/models.hpp"

using namespace hjtab;
using test::Handle;
using test::open_controller;

namespace {

constexpr double kHorizon = 1.0;
constexpr std::uint32_t kSteps = 4;

// Pose after constant (v, w) for time d from s, with a current (wx, wy).
void arc(const double* s, double v, double w, double d, double* out, double wx = 0, double wy = 0) {
  double lx, ly;
  if (std::abs(w) < 1e-12)
    lx = v * d, ly = 0;
  else
    lx = v / w * std::sin(w * d), ly = v / w * (1 - std::cos(w * d));
  const double c = std::cos(s[2]), sn = std::sin(s[2]);
  out[0] = s[0] + c * lx - sn * ly + wx * d;
  out[1] = s[1] + sn * lx + c * ly + wy * d;
  out[2] = s[2] + w * d;
}

double distance(const double* a, const double* b) {
  const double e = std::remainder(a[2] - b[2], 2 * M_PI);
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + e * e);
}

std::filesystem::path write_table(const test::TempDir& dir, std::size_t lv, std::size_t lw) {
  Grid g({{"x", -8.0, 8.0, 41, false, "m"},
          {"y", -8.0, 8.0, 41, false, "m"},
          {"psi", -M_PI, M_PI, 36, true, "rad"}});
  TableSet set(g, {});
  set.add({}, test::table_of(
                  g, [](const double* x) { return test::turn_then_go(x, 0, 0, 0.3, 1.0, 1.0); }));
  set.outside_slope = 1.0;
  hjb::CloudOptions co;
  co.horizon = kHorizon;
  co.levels = {lv, lw};
  co.ras_steps = kSteps;
  co.max_step = 0.005;
  const auto path = dir.path() / "r.hjt";
  test::write_with_clouds(path, set, {hjb::make_cloud_section(hjb::Unicycle{}, co)});
  return path;
}

// The cloud's alphabet (K controls of 2 values), read from its section.
std::vector<double> alphabet(const Handle& h) {
  hjt_cloud_info info;
  REQUIRE(hjt_controller_cloud(h.ctrl, &info) == HJT_OK);
  hjt_section_view cs{};
  for (std::uint32_t i = 0; i < hjt_section_count(h.table); ++i)
    if (hjt_section(h.table, i, &cs) == HJT_OK && cs.type == HJT_SECTION_CLOUD) break;
  std::vector<double> a(2 * info.alphabet_size);
  std::memcpy(a.data(), static_cast<const unsigned char*>(cs.data) + sizeof(hjt_cloud_header),
              a.size() * 8);
  return a;
}

Handle controller(const std::filesystem::path& path, std::uint32_t switches,
                  double heading_weight = 1) {
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.ras_switches = switches;
  o.ras_weights[2] = heading_weight;
  return open_controller(path, &o);
}

}  // namespace

TEST_CASE("RAS-MPC with one switch equals a brute force and never misses more", "[runtime][ras]") {
  test::TempDir dir;
  const auto path = write_table(dir, 3, 5);
  Handle h0 = controller(path, 0), h1 = controller(path, 1);
  const std::vector<double> u = alphabet(h1);
  const std::size_t K = u.size() / 2;
  const double d = kHorizon / kSteps;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-5, 5), up(-M_PI, M_PI), un(-0.15, 0.15);
  int better = 0, calls = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const double s[3] = {ux(rng), ux(rng), up(rng)};
    hjt_asmpc_out plan;
    REQUIRE(hjt_asmpc_step(h1.ctrl, s, &plan) >= 0);
    for (std::uint32_t i = 1; i <= kSteps; ++i) {
      const double sensed[3] = {s[0] + un(rng), s[1] + un(rng), s[2] + un(rng)};  // disturbed
      hjt_ras_out r0, r1;
      REQUIRE(hjt_rasmpc_substep(h0.ctrl, &plan, i, sensed, &r0) == HJT_OK);
      REQUIRE(hjt_rasmpc_substep(h1.ctrl, &plan, i, sensed, &r1) == HJT_OK);
      // Brute force: every a, then b for m sub-steps and c for the rest (m = rem: constant).
      const std::uint32_t rem = kSteps - i;
      double best = INFINITY;
      for (std::size_t a = 0; a < K; ++a) {
        double w[3];
        arc(sensed, u[2 * a], u[2 * a + 1], d, w);
        double miss = rem == 0 ? distance(w, plan.predicted) : INFINITY;
        for (std::uint32_t m = 1; m <= rem; ++m)
          for (std::size_t b = 0; b < K; ++b) {
            double y[3], z[3];
            arc(w, u[2 * b], u[2 * b + 1], m * d, y);
            for (std::size_t c = 0; c < (m < rem ? K : 1); ++c) {
              if (m < rem)
                arc(y, u[2 * c], u[2 * c + 1], (rem - m) * d, z);
              else
                std::memcpy(z, y, sizeof z);
              miss = std::min(miss, distance(z, plan.predicted));
            }
          }
        best = std::min(best, miss);
      }
      INFO("trial " << trial << " sub-step " << i);
      CHECK(r1.miss == Approx(best).margin(1e-6));
      CHECK(r1.miss <= r0.miss + 1e-12);
      if (rem < 2) CHECK(r1.miss == r0.miss);  // no room for a switch
      better += r1.miss < r0.miss - 1e-9;
      ++calls;
    }
  }
  INFO(better << " of " << calls << " sub-steps found a closer switching sequence");
  CHECK(better > 0);
}

TEST_CASE("RAS-MPC with one switch tracks z* in a current at least as well", "[runtime][ras]") {
  test::TempDir dir;
  const auto path = write_table(dir, 5, 7);
  const double wx = 0.15, wy = -0.1, d = kHorizon / kSteps;
  double err[2] = {0, 0};
  for (std::uint32_t sw = 0; sw < 2; ++sw) {
    Handle h = controller(path, sw, 0.0);  // re-steer the position
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> ux(-5, 5), up(-M_PI, M_PI);
    for (int k = 0; k < 8; ++k) {
      double b[3] = {ux(rng), ux(rng), up(rng)};
      for (int step = 0; step < 4; ++step) {
        hjt_asmpc_out plan;
        hjt_asmpc_step(h.ctrl, b, &plan);
        for (std::uint32_t i = 1; i <= kSteps; ++i) {
          hjt_ras_out ro;
          REQUIRE(hjt_rasmpc_substep(h.ctrl, &plan, i, b, &ro) == HJT_OK);
          double next[3];
          arc(b, ro.control[0], ro.control[1], d, next, wx, wy);
          std::memcpy(b, next, sizeof b);
        }
        err[sw] += std::hypot(b[0] - plan.predicted[0], b[1] - plan.predicted[1]) / 32;
      }
    }
  }
  INFO("mean |x(t+Delta) - z*|: constant " << err[0] << " m, one switch " << err[1] << " m, drift "
                                           << std::hypot(wx, wy) * kHorizon << " m");
  CHECK(err[0] < 0.8 * std::hypot(wx, wy) * kHorizon);
  CHECK(err[1] <= err[0] * 1.05);
}

TEST_CASE("RAS-MPC dead band keeps the plan's control unless another misses z* by more less",
          "[runtime][ras]") {
  test::TempDir dir;
  const auto path = write_table(dir, 3, 5);
  Handle free = controller(path, 0, 0.0);
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.ras_weights[2] = 0.0;
  const double band = 0.04;
  o.ras_dead_band = band;
  Handle banded = open_controller(path, &o);
  o.ras_dead_band = -0.1;  // refused
  hjt_status st;
  CHECK(hjt_controller_create(banded.table, &o, &st) == nullptr);
  CHECK(st == HJT_ERR_ARGUMENT);
  const std::vector<double> u = alphabet(banded);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-5, 5), up(-M_PI, M_PI), un(-0.05, 0.05);
  int kept = 0, overridden = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const double s[3] = {ux(rng), ux(rng), up(rng)};
    hjt_asmpc_out plan;
    REQUIRE(hjt_asmpc_step(banded.ctrl, s, &plan) >= 0);
    for (std::uint32_t i = 1; i <= kSteps; ++i) {
      const double sensed[3] = {s[0] + un(rng), s[1] + un(rng), s[2] + un(rng)};
      hjt_ras_out rf, rb;
      REQUIRE(hjt_rasmpc_substep(free.ctrl, &plan, i, sensed, &rf) == HJT_OK);
      REQUIRE(hjt_rasmpc_substep(banded.ctrl, &plan, i, sensed, &rb) == HJT_OK);
      // The plan's control (one segment: the same for every sub-step).
      const bool planned = rb.control[0] == plan.control[0] && rb.control[1] == plan.control[1];
      INFO("trial " << trial << " sub-step " << i);
      CHECK(rb.miss >= rf.miss);               // never better than the free choice ...
      CHECK(rb.miss <= rf.miss + band + 1e-12);  // ... and within the band of it
      if (!planned) CHECK(rb.alphabet_index == rf.alphabet_index);  // overridden: the best one
      (planned ? kept : overridden) += 1;
    }
  }
  INFO(kept << " kept, " << overridden << " overridden");
  CHECK(kept > 0);
  CHECK(u.size() >= 2);
}
