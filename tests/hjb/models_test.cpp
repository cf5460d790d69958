// Each model's dynamics against derivatives computed by hand at chosen states and controls.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hjtab/hjb/models.hpp"

using namespace hjtab::hjb;
using Catch::Detail::Approx;

TEST_CASE("integrator2d: speed and heading plus current", "[hjb][models]") {
  Integrator2 m{.vmax = 2.0, .current = {0.3, -0.1}};
  const double x[2] = {5, 7}, u[2] = {2.0, std::numbers::pi / 2};
  double dx[2];
  m.dynamics(x, u, dx);
  CHECK(dx[0] == Approx(0.3).margin(1e-15));
  CHECK(dx[1] == Approx(1.9));
  CHECK(m.speed_bound() == Approx(2.0 + std::hypot(0.3, 0.1)));
  CHECK(m.lipschitz_bound() == 0.0);
  CHECK(m.control_upper()[0] == 2.0);
}

TEST_CASE("integrator3d: elevation 30 degrees, azimuth 0", "[hjb][models]") {
  Integrator3 m{.vmax = 1.0, .current = {0, 0, 0.5}};
  const double x[3] = {0, 0, 0}, u[3] = {1.0, 0.0, std::numbers::pi / 6};
  double dx[3];
  m.dynamics(x, u, dx);
  CHECK(dx[0] == Approx(std::sqrt(3.0) / 2));
  CHECK(dx[1] == Approx(0.0).margin(1e-15));
  CHECK(dx[2] == Approx(1.0));
}

TEST_CASE("unicycle and dubins at psi = 60 degrees", "[hjb][models]") {
  Unicycle uni{.vmin = 0.0, .vmax = 2.0, .wmax = 1.5};
  const double x[3] = {1, 2, std::numbers::pi / 3}, u[2] = {2.0, -1.5};
  double dx[3];
  uni.dynamics(x, u, dx);
  CHECK(dx[0] == Approx(1.0));
  CHECK(dx[1] == Approx(std::sqrt(3.0)));
  CHECK(dx[2] == -1.5);
  CHECK(uni.lipschitz_bound() == 2.0);
  CHECK(uni.speed_bound() == Approx(2.5));
  CHECK(Unicycle::kSe2Invariant);

  Dubins dub{.v = 0.5, .wmax = 1.0};
  const double w[1] = {0.25};
  dub.dynamics(x, w, dx);
  CHECK(dx[0] == Approx(0.25));
  CHECK(dx[1] == Approx(0.25 * std::sqrt(3.0)));
  CHECK(dx[2] == 0.25);
}

TEST_CASE("double integrator", "[hjb][models]") {
  DoubleIntegrator m{.umax = 1.0, .vbound = 3.0};
  const double x[2] = {4, -0.7}, u[1] = {0.6};
  double dx[2];
  m.dynamics(x, u, dx);
  CHECK(dx[0] == -0.7);
  CHECK(dx[1] == 0.6);
  CHECK(m.speed_bound() == Approx(std::sqrt(10.0)));
}

TEST_CASE("auv3dof: REMUS-100 terms by hand", "[hjb][models]") {
  Auv3dof m;
  // u = 1.5, v = 0.1, r = 0.2, psi = 0; tau_u = 4, tau_r = 1.
  const double x[6] = {0, 0, 0, 1.5, 0.1, 0.2}, c[2] = {4.0, 1.0};
  double dx[6];
  m.dynamics(x, c, dx);
  const double m11 = 30.48 + 0.93, m22 = 30.48 + 35.5, m33 = 3.45 + 4.88;
  CHECK(dx[0] == Approx(1.5));
  CHECK(dx[1] == Approx(0.1));
  CHECK(dx[2] == Approx(0.2));
  // m11 u' = 4 + 65.98*0.1*0.2 - 1.62*2.25 = 4 + 1.3196 - 3.645
  CHECK(dx[3] == Approx((4 + 1.3196 - 3.645) / m11));
  // m22 v' = -31.41*1.5*0.2 - 1310*0.01 = -9.423 - 13.1
  CHECK(dx[4] == Approx((-9.423 - 13.1) / m22));
  // m33 r' = 1 + (31.41 - 65.98)*1.5*0.1 - 94*0.04 = 1 - 5.1855 - 3.76
  CHECK(dx[5] == Approx((1 - 5.1855 - 3.76) / m33));
  // Drag opposes motion in every axis when the other velocities vanish.
  const double back[6] = {0, 0, 0, -1.0, 0, 0}, zero[2] = {0, 0};
  m.dynamics(back, zero, dx);
  CHECK(dx[3] == Approx(1.62 / m11));
  // Heading 90 degrees turns surge into +y.
  const double turned[6] = {0, 0, std::numbers::pi / 2, 1.0, 0.5, 0}, none[2] = {0, 0};
  m.dynamics(turned, none, dx);
  CHECK(dx[0] == Approx(-0.5));
  CHECK(dx[1] == Approx(1.0));
  CHECK(m.se2_invariant());
  m.current = {0.2, 0};
  CHECK_FALSE(m.se2_invariant());
  // K_f must at least cover the stiff sway drag derivative 2*1310*v_bound/m22.
  CHECK(m.lipschitz_bound() >= 2 * 1310 * 0.5 / m22);
}

TEST_CASE("auv_kinematic with a current", "[hjb][models]") {
  AuvKinematic m{.umin = 0.0, .umax = 1.5, .rmax = 0.5, .current = {-0.2, 0.1}};
  const double x[3] = {0, 0, std::numbers::pi}, u[2] = {1.0, 0.3};
  double dx[3];
  m.dynamics(x, u, dx);
  CHECK(dx[0] == Approx(-1.2));
  CHECK(dx[1] == Approx(0.1));
  CHECK(dx[2] == 0.3);
  CHECK_FALSE(m.se2_invariant());
  CHECK(m.speed_bound() == Approx(std::hypot(1.5 + std::hypot(0.2, 0.1), 0.5)));
  CHECK(is_model_name("auv_kinematic"));
  CHECK_FALSE(is_model_name("auv"));
}
