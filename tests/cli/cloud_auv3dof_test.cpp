// `hjtab cloud` on a 6-D auv3dof table (thrust and moment): the family covers (u, v, r) as the
// table's axes do, every point is an RK4 trajectory of the table's own model (its coefficients,
// not the defaults) from its family node, each situation's current is its drift, and the
// controller's step is the brute-force argmin over the cloud of cost + simplex-interpolated V.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_controller.h"
#include "hjtab/hjtab.h"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;

namespace {

// The spec's coefficients (not REMUS's defaults: m, x_uu, n_rr, tau_u differ).
struct Auv {
  double m = 32.0, izz = 3.45, x_udot = -0.93, y_vdot = -35.5, n_rdot = -4.88;
  double x_uu = -2.0, y_vv = -1310.0, n_rr = -80.0;
  // Fossen's planar model with diagonal added mass, quadratic drag, no current (still water).
  void f(const double* s, const double* c, double* d) const {
    const double m11 = m - x_udot, m22 = m - y_vdot, m33 = izz - n_rdot;
    const double u = s[3], v = s[4], r = s[5];
    d[0] = u * std::cos(s[2]) - v * std::sin(s[2]);
    d[1] = u * std::sin(s[2]) + v * std::cos(s[2]);
    d[2] = r;
    d[3] = (c[0] + m22 * v * r + x_uu * u * std::abs(u)) / m11;
    d[4] = (-m11 * u * r + y_vv * v * std::abs(v)) / m22;
    d[5] = (c[1] + (m11 - m22) * u * v + n_rr * r * std::abs(r)) / m33;
  }
  void rk4(double* s, const double* c, double t, int steps) const {
    const double h = t / steps;
    for (int i = 0; i < steps; ++i) {
      double k1[6], k2[6], k3[6], k4[6], y[6];
      f(s, c, k1);
      for (int q = 0; q < 6; ++q) y[q] = s[q] + 0.5 * h * k1[q];
      f(y, c, k2);
      for (int q = 0; q < 6; ++q) y[q] = s[q] + 0.5 * h * k2[q];
      f(y, c, k3);
      for (int q = 0; q < 6; ++q) y[q] = s[q] + h * k3[q];
      f(y, c, k4);
      for (int q = 0; q < 6; ++q) s[q] += h / 6 * (k1[q] + 2 * k2[q] + 2 * k3[q] + k4[q]);
    }
  }
};

const char* kSpec = R"(title = "tiny auv3dof"
[model]
name = "auv3dof"
m = 32.0
x_uu = -2.0
n_rr = -80.0
tau_u = [-5.0, 10.0]
u_bound = 1.0
v_bound = 0.2
r_bound = 0.5
current_direction = 30.0
[grid]
axes = [
  { name = "x", lo = -4.0, hi = 4.0, n = 5, unit = "m" },
  { name = "y", lo = -4.0, hi = 4.0, n = 5, unit = "m" },
  { name = "psi", lo = -3.141592653589793, hi = 3.141592653589793, n = 6, periodic = true, unit = "rad" },
  { name = "u", lo = 0.0, hi = 1.0, n = 3 },
  { name = "v", lo = -0.2, hi = 0.2, n = 3 },
  { name = "r", lo = -0.5, hi = 0.5, n = 4 },
]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 1.0 }
[solver_options]
scheme = "value_iteration"
controls = [2, 3]
tolerance = 1e-3
[[sweep]]
key = "model.current_speed"
name = "current"
values = [0.0, 0.1]
)";

// Independent reader of the CLOUD payload (docs/format.md).
struct Cloud {
  std::vector<unsigned char> b;
  hjt_cloud_header h;
  std::vector<hjt_cloud_family_axis> fam;
  std::vector<double> alphabet;
  std::size_t off = 0, cloud_bytes = 0;
  double at(std::size_t byte) const {
    double v;
    std::memcpy(&v, b.data() + byte, 8);
    return v;
  }
  double end(std::size_t c, std::size_t k, std::size_t j) const {
    return at(off + c * cloud_bytes + (k * h.point_count + j) * 8);
  }
  double cost(std::size_t c, std::size_t j) const {
    return at(off + c * cloud_bytes + (h.state_dim * h.point_count + j) * 8);
  }
  std::uint32_t seq(std::size_t c, std::size_t j) const {
    std::uint32_t v;
    std::memcpy(&v, b.data() + off + c * cloud_bytes + (h.state_dim + 1) * h.point_count * 8 + j * 4, 4);
    return v;
  }
  double drift(std::size_t d, std::size_t k) const {
    return at(off + cloud_bytes * h.cloud_count + (d * h.state_dim + k) * 8);
  }
};

Cloud read_cloud(const std::string& path) {
  auto t = hjtab::formats::open_hjt(path);
  const auto sections = hjtab::formats::copy_sections(t.get(), HJT_SECTION_CLOUD);
  REQUIRE(sections.size() == 1);
  Cloud c;
  c.b = sections[0].payload;
  std::memcpy(&c.h, c.b.data(), sizeof c.h);
  std::size_t off = sizeof c.h;
  c.fam.resize(c.h.family_dim);
  std::memcpy(c.fam.data(), c.b.data() + off, c.fam.size() * sizeof(hjt_cloud_family_axis));
  off += c.fam.size() * sizeof(hjt_cloud_family_axis);
  c.alphabet.resize(std::size_t{c.h.alphabet_size} * c.h.control_dim);
  std::memcpy(c.alphabet.data(), c.b.data() + off, c.alphabet.size() * 8);
  off += c.alphabet.size() * 8;
  c.off = off;
  const std::size_t P = c.h.point_count;
  c.cloud_bytes = P * (c.h.state_dim + 1) * 8 + (P * c.h.segment_count * 4 + 7) / 8 * 8 +
                  std::size_t{c.h.alphabet_size} * c.h.ras_steps * c.h.state_dim * 8;
  REQUIRE(c.b.size() == off + c.cloud_bytes * c.h.cloud_count + c.h.drift_count * c.h.state_dim * 8);
  return c;
}

// Family member c's body state (u, v, r), row-major over the family axes, the last fastest.
void member_state(const Cloud& cl, std::size_t c, double* s) {
  for (std::size_t k = cl.fam.size(); k-- > 0;) {
    const auto& a = cl.fam[k];
    const std::size_t i = c % a.n;
    c /= a.n;
    s[a.state_index] = a.n == 1 ? a.lo : a.lo + (a.hi - a.lo) * double(i) / double(a.n - 1);
  }
}

// The Kuhn-simplex (Proposition 3) value of a 6-D table at q, with the outside term.
double simplex_value(const hjtab::TableSet& set, std::size_t s, const double* q, double slope) {
  const auto& g = set.grid();
  const auto& v = set.table(s).values;
  std::size_t stride[6];
  stride[5] = 1;
  for (int k = 4; k >= 0; --k) stride[k] = stride[k + 1] * g.axis(k + 1).n;
  std::size_t lo[6], up[6];
  double w[6], out2 = 0;
  for (int k = 0; k < 6; ++k) {
    const auto& a = g.axis(k);
    double t = (q[k] - a.lo) / a.spacing();
    if (a.periodic) {
      t -= double(a.n) * std::floor(t / double(a.n));
      std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(t), a.n - 1);
      w[k] = t - double(i), lo[k] = i, up[k] = (i + 1) % a.n;
    } else {
      const double qc = std::clamp(q[k], a.lo, a.hi);
      out2 += (q[k] - qc) * (q[k] - qc);
      t = (qc - a.lo) / a.spacing();
      std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(t), a.n - 2);
      w[k] = std::min(t - double(i), 1.0), lo[k] = i, up[k] = i + 1;
    }
  }
  int order[6] = {0, 1, 2, 3, 4, 5};
  std::stable_sort(order, order + 6, [&](int a, int b) { return w[a] > w[b]; });
  std::size_t idx[6];
  for (int k = 0; k < 6; ++k) idx[k] = lo[k];
  auto node = [&] {
    std::size_t i = 0;
    for (int k = 0; k < 6; ++k) i += idx[k] * stride[k];
    return v[i];
  };
  double sum = (1 - w[order[0]]) * node();
  for (int i = 0; i < 6; ++i) {
    idx[order[i]] = up[order[i]];
    sum += (i < 5 ? w[order[i]] - w[order[i + 1]] : w[order[i]]) * node();
  }
  return sum + slope * std::sqrt(out2);
}

}  // namespace

TEST_CASE("hjtab cloud: an auv3dof table's clouds in thrust and moment", "[cli][cloud]") {
  TempDir dir;
  const std::string spec = (dir / "auv.toml").string(), t = (dir / "auv.hjt").string(),
                    c = (dir / "c.hjt").string();
  std::ofstream(spec) << kSpec;
  auto r = run_command(cli() + " build " + spec + " -o " + t + " -q");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  // 0.5 s in 10 RK4 steps; thrust 5 levels over [-5, 10] N, moment 5 over [-5, 5] N m.
  r = run_command(cli() + " cloud " + t + " -o " + c + " --horizon 0.5 --levels 5,5 --max-step 0.05");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("family u (3 on [0, 1]) x v (3 on [-0.2, 0.2]) x r (4 on [-0.5, 0.5])"));
  CHECK_THAT(r.out, Catch::Contains("x 36 clouds"));
  const Cloud cl = read_cloud(c);
  CHECK(cl.h.flags == HJT_CLOUD_SE2);
  CHECK(cl.h.point_count == 25);
  // The family axes are the table's u, v, r axes: the same ranges and nodes.
  auto table = hjtab::formats::open_hjt(t);
  REQUIRE(cl.fam.size() == 3);
  for (std::uint32_t k = 0; k < 3; ++k) {
    hjt_axis_info ai;
    REQUIRE(hjt_axis(table.get(), 3 + k, &ai) == HJT_OK);
    CHECK(cl.fam[k].state_index == 3 + k);
    CHECK(cl.fam[k].lo == ai.lo);
    CHECK(cl.fam[k].hi == ai.hi);
    CHECK(cl.fam[k].n == ai.n);
  }
  CHECK(cl.h.cloud_count == 36);
  // Every point: an independent RK4 of the spec's model from its member's body state at the
  // origin pose, under its alphabet control (thrust, moment).
  const Auv auv;
  double max_err = 0, max_fine = 0, max_cost_err = 0;
  for (std::size_t m = 0; m < cl.h.cloud_count; ++m)
    for (std::size_t j = 0; j < cl.h.point_count; ++j) {
      double s[6] = {0, 0, 0, 0, 0, 0}, fine[6];
      member_state(cl, m, s);
      std::memcpy(fine, s, sizeof s);
      const double* u = &cl.alphabet[cl.seq(m, j) * 2];
      auv.rk4(s, u, 0.5, 10);
      auv.rk4(fine, u, 0.5, 200);
      for (int k = 0; k < 6; ++k) {
        max_err = std::max(max_err, std::abs(cl.end(m, k, j) - s[k]));
        max_fine = std::max(max_fine, std::abs(cl.end(m, k, j) - fine[k]));
      }
      max_cost_err = std::max(max_cost_err, std::abs(cl.cost(m, j) - 0.5));
    }
  std::printf("auv3dof cloud: 36 x 25 points, max |point - RK4 (same 10 steps)| = %.3g, "
              "max |point - RK4 (200 steps)| = %.3g\n", max_err, max_fine);
  CHECK(max_err < 1e-12);
  CHECK(max_fine < 1e-3);  // the 0.05 s step's own error, with the stiff sway drag
  CHECK(max_cost_err < 1e-14);
  // The alphabet is the box of the spec (tau_u = [-5, 10]), last control fastest.
  CHECK(cl.alphabet[0] == -5.0);
  CHECK(cl.alphabet[1] == -5.0);
  CHECK(cl.alphabet[2 * 24] == 10.0);
  CHECK(cl.alphabet[2 * 24 + 1] == 5.0);
  // Each situation's current (0 and 0.1 m/s at 30 degrees) is its drift.
  REQUIRE(cl.h.drift_count == 2);
  const double want[2][6] = {{0, 0, 0, 0, 0, 0},
                             {0.1 * std::cos(M_PI / 6), 0.1 * std::sin(M_PI / 6), 0, 0, 0, 0}};
  for (int d = 0; d < 2; ++d)
    for (int k = 0; k < 6; ++k) CHECK(cl.drift(d, k) == Approx(want[d][k]).margin(1e-15));
  // --family-nodes resamples the table's ranges: one count per non-pose axis.
  r = run_command(cli() + " cloud " + t + " -o " + c + " --horizon 0.5 --levels 5,5 --family-nodes 2,3");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("family nodes: 2 counts, expected one per non-pose axis (3: u, v, r)"));
}

TEST_CASE("AS-MPC step on a 6-D auv3dof table is the brute-force argmin over its 1000-point cloud",
          "[cli][cloud]") {
  TempDir dir;
  const std::string spec = (dir / "auv.toml").string(), t = (dir / "auv.hjt").string(),
                    c = (dir / "c.hjt").string();
  std::ofstream(spec) << kSpec;
  REQUIRE(run_command(cli() + " build " + spec + " -o " + t + " -q").exit_code == 0);
  // 25 thrust x 40 moment levels = 1000 points; a running cost that depends on the control.
  auto r = run_command(cli() + " cloud " + t + " -o " + c +
                       " --horizon 0.5 --levels 25,40 --max-step 0.05 --control-weights 0.01,0.02");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const hjtab::TableSet set = hjtab::formats::read_hjt(c);
  auto table = hjtab::formats::open_hjt(c);
  const double slope = hjt_outside_slope(table.get());
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.interpolation = HJT_INTERP_SIMPLEX;
  hjt_status st;
  hjt_controller* ctrl = hjt_controller_create(table.get(), &o, &st);
  REQUIRE(st == HJT_OK);
  hjt_cloud_info info;
  REQUIRE(hjt_controller_cloud(ctrl, &info) == HJT_OK);
  REQUIRE(info.point_count == 1000);
  const Auv auv;
  const double lo[6] = {-3, -3, -M_PI, 0, -0.2, -0.5}, hi[6] = {3, 3, M_PI, 1, 0.2, 0.5};
  const double du[3] = {0.5, 0.2, 1.0 / 3.0};  // family spacing of u, v, r
  std::mt19937_64 rng(7);
  int same_index = 0;
  double max_gap = 0, max_pred = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const std::uint32_t situation = trial % 2;
    REQUIRE(hjt_controller_set_situation(ctrl, situation) == HJT_OK);
    const double wx = situation ? 0.1 * std::cos(M_PI / 6) : 0.0, wy = situation ? 0.1 * std::sin(M_PI / 6) : 0.0;
    double x[6];
    for (int k = 0; k < 6; ++k) x[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    // The member: the nearest family node of (u, v, r).
    double body[6];
    const double base[3] = {0.0, -0.2, -0.5};
    const std::size_t n[3] = {3, 3, 4};
    for (int k = 0; k < 3; ++k) {
      const long i = std::lround((x[3 + k] - base[k]) / du[k]);
      body[3 + k] = base[k] + du[k] * double(std::clamp<long>(i, 0, long(n[k]) - 1));
    }
    // Brute force: every control of the alphabet (25 x 40, moment fastest), RK4 from the member's
    // body state, rotated and moved to x, carried by the current for the horizon.
    double best = INFINITY, best_pt[6] = {};
    std::uint32_t best_j = 0;
    std::vector<double> score(1000);
    for (std::uint32_t j = 0; j < 1000; ++j) {
      const double u[2] = {-5.0 + 15.0 * double(j / 40) / 24.0, -5.0 + 10.0 * double(j % 40) / 39.0};
      double s[6] = {0, 0, 0, body[3], body[4], body[5]};
      auv.rk4(s, u, 0.5, 10);
      const double cs = std::cos(x[2]), sn = std::sin(x[2]);
      const double p[6] = {x[0] + wx * 0.5 + cs * s[0] - sn * s[1], x[1] + wy * 0.5 + sn * s[0] + cs * s[1],
                           x[2] + s[2], s[3], s[4], s[5]};
      const double cost = 0.5 * (1.0 + 0.01 * u[0] * u[0] + 0.02 * u[1] * u[1]);
      score[j] = cost + simplex_value(set, situation, p, slope);
      if (score[j] < best) best = score[j], best_j = j, std::memcpy(best_pt, p, sizeof p);
    }
    hjt_asmpc_out out;
    const hjt_status s = hjt_asmpc_step(ctrl, x, &out);
    REQUIRE((s == HJT_OK || s == HJT_OUTSIDE));
    INFO("trial " << trial << ": step point " << out.point << " (" << score[out.point]
                  << "), brute force " << best_j << " (" << best << ")");
    max_gap = std::max(max_gap, score[out.point] - best);
    CHECK(score[out.point] - best <= 1e-9);
    CHECK(out.value == Approx(score[out.point]).margin(1e-9));
    same_index += out.point == best_j;
    if (out.point == best_j)
      for (int k = 0; k < 6; ++k) max_pred = std::max(max_pred, std::abs(out.predicted[k] - best_pt[k]));
    CHECK(out.control[0] == Approx(-5.0 + 15.0 * double(out.point / 40) / 24.0));
    CHECK(out.control[1] == Approx(-5.0 + 10.0 * double(out.point % 40) / 39.0));
  }
  std::printf("auv3dof step vs brute force: 12 states, same argmin %d/12, max score gap %.3g, "
              "max |z* - brute z*| %.3g\n", same_index, max_gap, max_pred);
  CHECK(same_index >= 9);  // the rest: ties within round-off (the gap check above holds for all)
  CHECK(max_pred < 1e-12);
  hjt_controller_destroy(ctrl);
}
