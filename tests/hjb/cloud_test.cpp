// Cloud generation: endpoints against closed-form trajectories, running costs, piecewise-constant
// sequences, the AUV velocity family and the Proposition 2 Hausdorff bound.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjt_layout.h"

using namespace hjtab;

namespace {

// Independent reader of the CLOUD layout (docs/format.md), for checking what was written.
struct Parsed {
  std::vector<unsigned char> bytes;
  hjt_cloud_header h;
  std::vector<hjt_cloud_family_axis> family;
  std::vector<double> alphabet;
  const unsigned char* clouds;
  std::size_t cloud_bytes;
  double end(std::size_t c, std::size_t k, std::size_t j) const {
    double v;
    std::memcpy(&v, clouds + c * cloud_bytes + (k * h.point_count + j) * 8, 8);
    return v;
  }
  double cost(std::size_t c, std::size_t j) const {
    double v;
    std::memcpy(&v, clouds + c * cloud_bytes + (h.state_dim * h.point_count + j) * 8, 8);
    return v;
  }
  std::uint32_t seq(std::size_t c, std::size_t j, std::size_t s) const {
    std::uint32_t v;
    std::memcpy(&v, clouds + c * cloud_bytes + (h.state_dim + 1) * h.point_count * 8 + (j * h.segment_count + s) * 4, 4);
    return v;
  }
};

Parsed parse(std::vector<unsigned char> bytes) {
  Parsed p;
  p.bytes = std::move(bytes);
  const std::vector<unsigned char>& b = p.bytes;
  REQUIRE(b.size() >= sizeof p.h);
  std::memcpy(&p.h, b.data(), sizeof p.h);
  std::size_t off = sizeof p.h;
  p.family.resize(p.h.family_dim);
  if (p.h.family_dim > 0) std::memcpy(p.family.data(), b.data() + off, p.h.family_dim * sizeof(hjt_cloud_family_axis));
  off += p.h.family_dim * sizeof(hjt_cloud_family_axis);
  p.alphabet.resize(std::size_t{p.h.alphabet_size} * p.h.control_dim);
  std::memcpy(p.alphabet.data(), b.data() + off, p.alphabet.size() * 8);
  off += p.alphabet.size() * 8;
  const std::size_t P = p.h.point_count;
  p.cloud_bytes = P * (p.h.state_dim + 1) * 8 + (P * p.h.segment_count * 4 + 7) / 8 * 8 +
                  std::size_t{p.h.alphabet_size} * p.h.ras_steps * p.h.state_dim * 8;
  REQUIRE(b.size() == off + p.cloud_bytes * p.h.cloud_count);
  p.clouds = b.data() + off;
  return p;
}

void arc(double x, double y, double psi, double v, double w, double d, double* out) {
  const double lx = std::abs(w) < 1e-12 ? v * d : v / w * std::sin(w * d);
  const double ly = std::abs(w) < 1e-12 ? 0.0 : v / w * (1 - std::cos(w * d));
  out[0] = x + std::cos(psi) * lx - std::sin(psi) * ly;
  out[1] = y + std::sin(psi) * lx + std::cos(psi) * ly;
  out[2] = psi + w * d;
}

}  // namespace

TEST_CASE("unicycle cloud endpoints and costs equal the closed form", "[hjb][cloud]") {
  hjb::CloudOptions o;
  o.horizon = 0.8;
  o.levels = {3, 5};
  o.control_weights = {0.2, 0.1};
  o.time_weight = 1.0;
  const Parsed p = parse(hjb::make_cloud_section(hjb::Unicycle{}, o));
  CHECK(p.h.flags == HJT_CLOUD_SE2);
  CHECK(p.h.point_count == 15);
  CHECK(p.h.cloud_count == 1);
  double worst = 0;
  for (std::size_t j = 0; j < 15; ++j) {
    const double v = p.alphabet[2 * p.seq(0, j, 0)], w = p.alphabet[2 * p.seq(0, j, 0) + 1];
    CHECK(v == Approx(0.5 * (j / 5)));
    CHECK(w == Approx(-1.0 + 0.5 * (j % 5)));
    double e[3];
    arc(0, 0, 0, v, w, 0.8, e);
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(p.end(0, k, j) - e[k]));
    CHECK(p.cost(0, j) == Approx(0.8 * (1 + 0.2 * v * v + 0.1 * w * w)).epsilon(1e-12));
  }
  INFO("max endpoint error of RK4 with the model's step: " << worst);
  CHECK(worst < 1e-5);  // RK4, h = 0.5 / K_f = 0.5 s, error O(h^4)
}

TEST_CASE("piecewise-constant controls: K^(N+1) points composed of arcs", "[hjb][cloud]") {
  hjb::CloudOptions o;
  o.horizon = 1.0;
  o.levels = {2, 3};
  o.switches = 2;
  o.max_step = 0.01;
  const Parsed p = parse(hjb::make_cloud_section(hjb::Dubins{}, [&] {
    auto q = o;
    q.levels = {5};
    return q;
  }()));
  CHECK(p.h.point_count == 125);
  CHECK(p.h.segment_count == 3);
  const double third = 1.0 / 3.0;
  for (std::size_t j = 0; j < 125; ++j) {
    double s[3] = {0, 0, 0};
    for (std::size_t seg = 0; seg < 3; ++seg) {
      CHECK(p.seq(0, j, seg) == (j / (seg == 0 ? 25 : seg == 1 ? 5 : 1)) % 5);
      const double w = p.alphabet[p.seq(0, j, seg)];
      double e[3];
      arc(s[0], s[1], s[2], 1.0, w, third, e);
      std::memcpy(s, e, sizeof s);
    }
    for (int k = 0; k < 3; ++k) CHECK(p.end(0, k, j) == Approx(s[k]).margin(1e-9));
  }
}

TEST_CASE("AUV 3-DOF: one cloud per body-velocity node, surge decay in closed form", "[hjb][cloud]") {
  hjb::Auv3dof m;
  hjb::CloudOptions o;
  o.horizon = 1.0;
  o.alphabet = {{0.0, 0.0}, {10.0, 0.0}, {5.0, 5.0}, {5.0, -5.0}};
  o.family = {{3, 0.5, 1.5, 3}, {4, -0.1, 0.1, 2}, {5, -0.2, 0.2, 3}};
  o.ras_steps = 4;
  const Parsed p = parse(hjb::make_cloud_section(m, o));
  CHECK(p.h.cloud_count == 18);
  CHECK(p.h.flags == HJT_CLOUD_SE2);
  CHECK(p.h.ras_steps == 4);
  // Cloud (u = 1.0, v = -0.1... ) ordering: last family axis fastest. Pick u0 = 1.5, v = 0... no
  // v node is 0, so check the pure-surge closed form on the member u0 = 1.0 via a separate cloud.
  hjb::CloudOptions q;
  q.horizon = 2.0;
  q.alphabet = {{0.0, 0.0}};
  q.reference = {0, 0, 0, 1.2, 0, 0};
  const Parsed s = parse(hjb::make_cloud_section(m, q));
  // m11 u' = X_uu u|u|, so u(t) = u0 / (1 + c u0 t), x(t) = ln(1 + c u0 t) / c, c = -X_uu / m11.
  const double c = -m.x_uu / m.m11(), u0 = 1.2, t = 2.0;
  CHECK(s.end(0, 3, 0) == Approx(u0 / (1 + c * u0 * t)).epsilon(1e-7));
  CHECK(s.end(0, 0, 0) == Approx(std::log(1 + c * u0 * t) / c).epsilon(1e-7));
  CHECK(s.end(0, 1, 0) == Approx(0.0).margin(1e-12));
  // Family member 0 has reference (u, v, r) = (0.5, -0.1, -0.2); member 17 (1.5, 0.1, 0.2): a
  // faster start goes further with the same control.
  CHECK(p.end(17, 0, 0) > p.end(0, 0, 0));
  for (std::size_t cl = 0; cl < 18; ++cl)
    for (std::size_t j = 0; j < 4; ++j) CHECK(std::isfinite(p.end(cl, 5, j)));
}

TEST_CASE("cloud attainable set within the Proposition 2 Hausdorff bound", "[hjb][cloud]") {
  // Dubins car, omega in [-1, 1]: eps = spacing of a 5-level alphabet applied to f (|df/du| = 1).
  hjb::Dubins m;
  hjb::CloudOptions coarse, dense;
  coarse.horizon = dense.horizon = 0.5;
  coarse.levels = {5};
  coarse.switches = 1;
  dense.levels = {21};
  dense.switches = 3;  // a dense reference of piecewise-constant controls
  const Parsed a = parse(hjb::make_cloud_section(m, coarse));
  const Parsed b = parse(hjb::make_cloud_section(m, dense));
  auto dist = [](const Parsed& p, std::size_t i, const Parsed& q, std::size_t j) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += std::pow(p.end(0, k, i) - q.end(0, k, j), 2);
    return std::sqrt(d2);
  };
  double dh = 0;
  for (std::size_t j = 0; j < b.h.point_count; ++j) {
    double best = INFINITY;
    for (std::size_t i = 0; i < a.h.point_count; ++i) best = std::min(best, dist(b, j, a, i));
    dh = std::max(dh, best);
  }
  const double eps = 0.5, delta = 0.5;
  const double bound = delta * (eps + delta * m.lipschitz_bound() * m.speed_bound());
  INFO("measured d_H " << dh << ", bound " << bound);
  CHECK(dh <= bound);
  CHECK(dh > 0.01);  // the coarse cloud really is coarser
}

TEST_CASE("cloud options are checked", "[hjb][cloud]") {
  hjb::CloudOptions o;
  o.levels = {3};  // unicycle has 2 controls
  CHECK_THROWS_AS(hjb::make_cloud_section(hjb::Unicycle{}, o), Error);
  o.levels = {3, 3};
  o.horizon = -1;
  CHECK_THROWS_AS(hjb::make_cloud_section(hjb::Unicycle{}, o), Error);
  o.horizon = 1;
  o.drifts = {{0.2, 0.0, 0.1}};  // a current cannot turn the heading of an SE(2) cloud
  CHECK_THROWS_AS(hjb::make_cloud_section(hjb::Unicycle{}, o), Error);
  o.drifts = {{0.2, 0.0}};  // one rate per state
  CHECK_THROWS_AS(hjb::make_cloud_section(hjb::Unicycle{}, o), Error);
  o.drifts.clear();
  CHECK_THROWS_AS(hjb::make_cloud_section("no_such_model", o), Error);
  CHECK(hjb::make_cloud_section("unicycle", o).size() > sizeof(hjt_cloud_header));
}
