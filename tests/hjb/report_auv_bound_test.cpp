// Proposition 2 for the 3-DOF AUV: K_f and K on the velocity box reachable from x0 within Delta
// (Auv3dof::on_reachable_box), checked by flying random controls, and the bound they give against
// the measured Hausdorff distance.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>

#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/report/attainable.hpp"

using namespace hjtab;
namespace rep = hjtab::hjb::report;

namespace {

// Max |u|, |v|, |r| over [0, horizon] of an RK4 flight (step 1e-3 s) under piecewise-constant
// random controls, switching every `piece` seconds.
std::array<double, 3> peak_velocities(const hjb::Auv3dof& m, std::array<double, 6> x, double horizon,
                                      double piece, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0, 1);
  const auto lo = m.control_lower(), hi = m.control_upper();
  std::array<double, 3> peak{std::abs(x[3]), std::abs(x[4]), std::abs(x[5])};
  const double h = 1e-3;
  double c[2] = {0, 0}, next_switch = 0;
  for (double t = 0; t < horizon - 1e-12; t += h) {
    if (t >= next_switch) {
      for (int k = 0; k < 2; ++k) {
        const double r = unit(rng);  // bang-bang a third of the time: the box's far corners
        c[k] = r < 1.0 / 6 ? lo[k] : r > 5.0 / 6 ? hi[k] : lo[k] + unit(rng) * (hi[k] - lo[k]);
      }
      next_switch += piece;
    }
    double k1[6], k2[6], k3[6], k4[6], y[6];
    m.dynamics(x.data(), c, k1);
    for (int i = 0; i < 6; ++i) y[i] = x[i] + 0.5 * h * k1[i];
    m.dynamics(y, c, k2);
    for (int i = 0; i < 6; ++i) y[i] = x[i] + 0.5 * h * k2[i];
    m.dynamics(y, c, k3);
    for (int i = 0; i < 6; ++i) y[i] = x[i] + h * k3[i];
    m.dynamics(y, c, k4);
    for (int i = 0; i < 6; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    for (int i = 0; i < 3; ++i) peak[i] = std::max(peak[i], std::abs(x[3 + i]));
  }
  return peak;
}

}  // namespace

TEST_CASE("auv3dof: no flight leaves the velocity box reachable within Delta", "[hjb][report]") {
  const hjb::Auv3dof m;
  std::mt19937_64 rng(3);
  const std::array<std::array<double, 6>, 3> starts{{{0, 0, 0, 0, 0, 0},
                                                     {0, 0, 0.3, 1.2, 0.05, -0.2},
                                                     {0, 0, 0, 1.5, -0.1, 0.4}}};
  for (const auto& x0 : starts)
    for (double horizon : {0.25, 0.5, 1.0, 2.0}) {
      const std::vector<double> x(x0.begin(), x0.end());
      const hjb::Auv3dof local = m.on_reachable_box(x.data(), horizon);
      INFO("u0 " << x0[3] << " Delta " << horizon << " box " << local.u_bound << ", "
                 << local.v_bound << ", " << local.r_bound);
      CHECK(local.u_bound <= m.u_bound);
      CHECK(local.lipschitz_bound() <= m.lipschitz_bound());
      CHECK(local.speed_bound() <= m.speed_bound());
      if (local.u_bound == m.u_bound) continue;  // no box inside the domain: the global bounds
      for (int trial = 0; trial < 40; ++trial) {
        const auto peak = peak_velocities(m, x0, horizon, horizon / 4, rng);
        CHECK(peak[0] < local.u_bound);
        CHECK(peak[1] < local.v_bound);
        CHECK(peak[2] < local.r_bound);
      }
    }
  // From rest over 0.25 s the box is small (surge at most 10 N / 31.4 kg for 0.25 s, plus drift).
  const std::vector<double> rest(6, 0.0);
  const hjb::Auv3dof small = m.on_reachable_box(rest.data(), 0.25);
  CHECK(small.u_bound == Approx(0.25 * 10 / m.m11()).epsilon(0.05));
  CHECK(small.lipschitz_bound() < 0.5 * m.lipschitz_bound());
}

TEST_CASE("auv3dof: Proposition 2 with K_f and K on the reachable box", "[hjb][report]") {
  rep::AttainableOptions o;
  o.horizons = {0.25, 0.5, 1.0, 2.0};
  o.levels = {2, 3, 5};
  o.reference_levels = 9;
  o.reference_sequences = 2000;
  o.reference_switches = 2;
  const hjb::Auv3dof m;
  const rep::AttainableStudy s = rep::attainable_study(m, o);
  REQUIRE(s.rows.size() == 12);
  for (const auto& r : s.rows) {
    const double global = r.horizon * (r.eps + r.horizon * s.lipschitz_bound * s.speed_bound);
    INFO("Delta " << r.horizon << " levels " << r.levels << " d_H " << r.hausdorff << " bound "
                  << r.bound << " (global K_f, K: " << global << ") K_f " << r.lipschitz_bound
                  << " K " << r.speed_bound << " rate " << r.drift_rate);
    CHECK(r.hausdorff > 0.0);
    CHECK(r.hausdorff <= r.bound * (1 + 1e-12));
    CHECK(r.bound <= global * (1 + 1e-12));
    CHECK(r.lipschitz_bound <= s.lipschitz_bound);
  }
  // Measured (this grid of options): the bound is 2.5-6.2x the distance at Delta = 0.25 s, 8.7-24x
  // at 0.5 s, 23-50x at 1 s, 63-129x at 2 s, and 55-160x below the global K_f and K's 37-2380 m.
  // The Delta^2 term is the worst case of |d/dt f| (the yaw drag's 2 |N_rr| R / m33 against the
  // moment's rate), which no reference trajectory attains for long.
  for (const auto& r : s.rows) {
    const double global = r.horizon * (r.eps + r.horizon * s.lipschitz_bound * s.speed_bound);
    CHECK(r.bound <= global / 20);
    if (r.horizon <= 0.25) CHECK(r.bound <= 10 * r.hausdorff);
  }
}
