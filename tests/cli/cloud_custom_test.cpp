// `hjtab cloud` on tables of custom models ([model] name = "custom"): the model is recompiled from
// the stored spec, its clouds are SE(2) with a family over the non-pose axes (a car's speed), every
// point an RK4 trajectory of the spec's expressions (written again here), and a model whose
// declared se2 axes do not hold, or that declares none, is refused with the reason.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_controller.h"
#include "hjtab/hjtab.h"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;

namespace {

std::string car_spec(const std::string& dynamics_x, const std::string& extra) {
  return R"T(title = "car4d, small"
[model]
name = "custom"
states = ["x", "y", "psi", "v"]
controls = [ { name = "a", lo = -0.5, hi = 0.5 }, { name = "omega", lo = -1.0, hi = 1.0 } ]
parameters = { k = 1.0 }
dynamics = { x = ")T" + dynamics_x + R"T(", y = "v*sin(psi)", psi = "k*omega", v = "a" }
se2 = ["x", "y", "psi"]
[grid]
axes = [
  { name = "x", lo = -3.0, hi = 3.0, n = 9 },
  { name = "y", lo = -3.0, hi = 3.0, n = 9 },
  { name = "psi", lo = -3.141592653589793, hi = 3.141592653589793, n = 8, periodic = true },
  { name = "v", lo = 0.0, hi = 1.0, n = 3 },
]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.5 }
[solver_options]
scheme = "value_iteration"
controls = [3, 5]
tolerance = 1e-3
)T" + extra;
}

// The spec's car: x' = v cos psi, y' = v sin psi, psi' = k omega, v' = a; RK4 in `steps` steps.
void car_rk4(double* s, const double* c, double k, double t, int steps) {
  auto f = [&](const double* y, double* d) {
    d[0] = y[3] * std::cos(y[2]);
    d[1] = y[3] * std::sin(y[2]);
    d[2] = k * c[1];
    d[3] = c[0];
  };
  const double h = t / steps;
  for (int i = 0; i < steps; ++i) {
    double k1[4], k2[4], k3[4], k4[4], y[4];
    f(s, k1);
    for (int q = 0; q < 4; ++q) y[q] = s[q] + 0.5 * h * k1[q];
    f(y, k2);
    for (int q = 0; q < 4; ++q) y[q] = s[q] + 0.5 * h * k2[q];
    f(y, k3);
    for (int q = 0; q < 4; ++q) y[q] = s[q] + h * k3[q];
    f(y, k4);
    for (int q = 0; q < 4; ++q) s[q] += h / 6 * (k1[q] + 2 * k2[q] + 2 * k3[q] + k4[q]);
  }
}

// Max |cloud point - RK4| over the CLOUD section of `path` (layout of docs/format.md).
double max_rk4_error(const std::string& path, double k, std::uint32_t* clouds, std::uint32_t* points) {
  auto t = hjtab::formats::open_hjt(path);
  const auto sec = hjtab::formats::copy_sections(t.get(), HJT_SECTION_CLOUD);
  REQUIRE(sec.size() == 1);
  const auto& b = sec[0].payload;
  hjt_cloud_header h;
  std::memcpy(&h, b.data(), sizeof h);
  REQUIRE(h.flags == HJT_CLOUD_SE2);
  REQUIRE(h.state_dim == 4);
  REQUIRE(h.family_dim == 1);
  hjt_cloud_family_axis fa;
  std::memcpy(&fa, b.data() + sizeof h, sizeof fa);
  CHECK(fa.state_index == 3);  // v, as the table's axis
  CHECK(fa.lo == 0.0);
  CHECK(fa.hi == 1.0);
  CHECK(fa.n == 3);
  const std::size_t P = h.point_count, alpha = sizeof h + sizeof fa;
  const std::size_t off = alpha + std::size_t{h.alphabet_size} * 2 * 8;
  const std::size_t cloud_bytes = P * 5 * 8 + (P * 4 + 7) / 8 * 8;
  REQUIRE(b.size() == off + cloud_bytes * h.cloud_count);
  double err = 0;
  for (std::size_t c = 0; c < h.cloud_count; ++c)
    for (std::size_t j = 0; j < P; ++j) {
      std::uint32_t a;
      std::memcpy(&a, b.data() + off + c * cloud_bytes + P * 5 * 8 + j * 4, 4);
      double u[2];
      std::memcpy(u, b.data() + alpha + a * 16, 16);
      double s[4] = {0, 0, 0, fa.lo + (fa.hi - fa.lo) * double(c) / double(fa.n - 1)};
      car_rk4(s, u, k, 0.5, 10);
      for (std::size_t q = 0; q < 4; ++q) {
        double e;
        std::memcpy(&e, b.data() + off + c * cloud_bytes + (q * P + j) * 8, 8);
        err = std::max(err, std::abs(e - s[q]));
      }
    }
  *clouds = h.cloud_count;
  *points = h.point_count;
  return err;
}

}  // namespace

TEST_CASE("hjtab cloud: a custom model's clouds from the stored spec", "[cli][cloud][custom]") {
  TempDir dir;
  const std::string spec = (dir / "car.toml").string(), t = (dir / "car.hjt").string(),
                    c = (dir / "c.hjt").string();
  std::ofstream(spec) << car_spec("v*cos(psi)", "");
  auto r = run_command(cli() + " build " + spec + " -o " + t + " -q");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  r = run_command(cli() + " cloud " + t + " -o " + c + " --horizon 0.5 --levels 3,5 --max-step 0.05");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("cloud: model custom, family v (3 on [0, 1]) (the table's axes)"));
  std::uint32_t clouds = 0, points = 0;
  const double err = max_rk4_error(c, 1.0, &clouds, &points);
  std::printf("custom car4d cloud: %u x %u points, max |point - RK4 of the expressions| = %.3g\n",
              clouds, points, err);
  CHECK(clouds == 3);
  CHECK(points == 15);
  CHECK(err < 1e-13);
  // The controller flies it: from rest at (2, 0) heading -x toward the target, full acceleration
  // straight ahead.
  auto table = hjtab::formats::open_hjt(c);
  hjt_status st;
  hjt_controller* ctrl = hjt_controller_create(table.get(), nullptr, &st);
  REQUIRE(st == HJT_OK);
  const double x[4] = {2.0, 0.0, M_PI, 0.0};
  hjt_asmpc_out out;
  REQUIRE(hjt_asmpc_step(ctrl, x, &out) == HJT_OK);
  CHECK(out.control[0] == Approx(0.5));
  CHECK(out.control[1] == Approx(0.0).margin(1e-12));
  CHECK(out.predicted[0] == Approx(2.0 - 0.5 * 0.5 * 0.5 * 0.5));
  hjt_controller_destroy(ctrl);
}

TEST_CASE("hjtab cloud: custom-model sweeps and refusals", "[cli][cloud][custom]") {
  TempDir dir;
  const std::string spec = (dir / "car.toml").string(), t = (dir / "car.hjt").string(),
                    c = (dir / "c.hjt").string();
  // A parameter sweep changes f: one cloud cannot serve both; --situation picks one.
  std::ofstream(spec) << car_spec("v*cos(psi)", "[[sweep]]\nkey = \"model.parameters.k\"\nname = \"k\"\nvalues = [1.0, 0.5]\n");
  auto r = run_command(cli() + " build " + spec + " -o " + t + " -q");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  r = run_command(cli() + " cloud " + t + " -o " + c + " --horizon 0.5 --levels 3,5");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("situation 1 differs from situation 0 in more than its current"));
  r = run_command(cli() + " cloud " + t + " -o " + c + " --situation 1 --horizon 0.5 --levels 3,5 --max-step 0.05");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  std::uint32_t clouds = 0, points = 0;
  CHECK(max_rk4_error(c, 0.5, &clouds, &points) < 1e-13);  // situation 1's k = 0.5
  r = run_command(cli() + " cloud " + t + " -o " + c + " --model unicycle --horizon 0.5 --levels 3,5");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("model 'unicycle' but " + t + " was built with model 'custom'"));

  // se2 declared, but x' has a position term: not invariant under planar motions.
  std::ofstream(spec) << car_spec("v*cos(psi) - 0.1*y", "");
  REQUIRE(run_command(cli() + " build " + spec + " -o " + t + " -q").exit_code == 0);
  r = run_command(cli() + " cloud " + t + " -o " + c + " --horizon 0.5 --levels 3,5");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("declares se2 axes (0, 1, 2) but f is not invariant under planar motions: d/dt of state 0"));

  // No se2 and f reads the state: nothing to rotate the cloud with.
  std::string no_se2 = car_spec("v*cos(psi)", "");
  no_se2.erase(no_se2.find("se2 = "), std::string("se2 = [\"x\", \"y\", \"psi\"]\n").size());
  std::ofstream(spec) << no_se2;
  REQUIRE(run_command(cli() + " build " + spec + " -o " + t + " -q").exit_code == 0);
  r = run_command(cli() + " cloud " + t + " -o " + c + " --horizon 0.5 --levels 3,5");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("the custom model's f reads the state and the spec declares no se2 axes"));
  CHECK_THAT(r.out, !Catch::Contains("--situation K"));  // one situation: that hint would not help
}
