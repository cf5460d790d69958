// Slab decomposition without MPI: the partition and halo bounds, the one-process periodic halo
// wrap, and the slab SL driver against solve_semi_lagrangian on a grid periodic in its first axis.
#include <catch2/catch.hpp>
#include <cmath>

#include "hjtab/hjb/distributed/sl_slab.hpp"
#include "hjtab/hjb/models/integrator.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"

using namespace hjtab;
using namespace hjtab::hjb;

TEST_CASE("slab: even partition, wrapped local slabs and the halo bound", "[hjb][slab]") {
  const SlabLayout a = partition_slabs(10, 6, 0, 3, true), b = partition_slabs(10, 6, 1, 3, true),
                   c = partition_slabs(10, 6, 2, 3, true);
  CHECK(a.begin == 0);
  CHECK(a.end == 4);
  CHECK(b.begin == 4);
  CHECK(b.end == 7);
  CHECK(c.begin == 7);
  CHECK(c.end == 10);
  CHECK(a.min_owned == 3);
  SlabLayout l = a;
  set_halo(l, 2, "test");
  CHECK(l.window() == 8);
  CHECK(l.local(0) == 2);
  CHECK(l.local(9) == 1);  // periodic: global slab 9 sits just left of slab 0
  CHECK(l.local(8) == 0);
  CHECK(l.local(5) == 7);
  CHECK(l.local(6) == SlabLayout::kNone);
  SlabLayout bounded = partition_slabs(10, 6, 0, 3, false);
  set_halo(bounded, 2, "test");
  CHECK(bounded.local(9) == SlabLayout::kNone);
  CHECK_THROWS_WITH(set_halo(l, 4, "test"), Catch::Contains("owns only 3"));
  CHECK_THROWS_WITH(partition_slabs(2, 6, 0, 3, false), Catch::Contains("fewer than 3 ranks"));
}

TEST_CASE("slab: one process wraps the periodic halo onto its own slabs", "[hjb][slab]") {
  SlabLayout l = partition_slabs(5, 2, 0, 1, true);
  set_halo(l, 2, "test");
  std::vector<double> w(l.window() * 2, -1.0);
  for (std::size_t g = 0; g < 5; ++g) w[(2 + g) * 2] = w[(2 + g) * 2 + 1] = static_cast<double>(g);
  SerialSlabComm comm;
  comm.exchange(w.data(), l);
  const std::vector<double> want{3, 3, 4, 4, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 0, 0, 1, 1};
  CHECK(w == want);
}

TEST_CASE("slab: the slab SL driver equals solve_semi_lagrangian, periodic first axis",
          "[hjb][slab]") {
  const Grid g({Axis{"x", -1, 1, 12, true, ""}, Axis{"y", -1, 1, 9, false, ""},
                Axis{"z", -1, 1, 7, false, ""}});
  Problem p;
  p.target_center = {0.8, 0.0, 0.0};
  p.target_radius = 0.4;
  SolverOptions o;
  o.scheme = Scheme::kValueIteration;
  o.gauss_seidel = false;  // slabs reproduce Jacobi sweeps only (Gauss-Seidel is refused below)
  o.control_samples = {2, 6, 3};
  o.tolerance = 1e-8;
  const Integrator3 m{.vmax = 1.0, .current = {0.3, 0.1, 0.0}};
  SolveSummary s1, s2;
  const auto v1 = solve_semi_lagrangian(m, g, p, o, s1);
  SerialSlabComm comm;
  SlabLayout layout;
  const auto v2 = solve_semi_lagrangian_slab(m, g, p, o, comm, s2, &layout);
  REQUIRE(v2.size() == v1.size());
  double d = 0.0;
  for (std::size_t i = 0; i < v1.size(); ++i) d = std::max(d, std::abs(v1[i] - v2[i]));
  CHECK(d <= 1e-12);
  CHECK(s2.iterations == s1.iterations);
  CHECK(layout.halo == 0);  // one rank owns every slab; the MPI tests see halo 1
  // Kruzkov v = 1 - exp(-T) of the far corner: T at least (distance to the ball) / (vmax + |c|).
  const double far = std::hypot(0.2 + 1.0, 1.0, 1.0) - 0.4;  // (-1,-1,-1) to (0.8,0,0) via the seam
  CHECK(-std::log(1.0 - v1[0]) >= far / (1.0 + std::hypot(0.3, 0.1)) - 0.2);
  o.scheme = Scheme::kPolicyIteration;
  CHECK_THROWS_WITH(solve_semi_lagrangian_slab(m, g, p, o, comm, s2),
                    Catch::Contains("value_iteration"));
  o.scheme = Scheme::kValueIteration;
  o.gauss_seidel = true;
  CHECK_THROWS_WITH(solve_semi_lagrangian_slab(m, g, p, o, comm, s2),
                    Catch::Contains("sweeps = \"jacobi\""));
}
