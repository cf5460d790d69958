// The slab level-set driver in one process (halo wrapping onto itself) against solve_levelset:
// air3D with WENO5/RK3 and a periodic first axis, and the bounded first axis of the reference.
#include <catch2/catch.hpp>
#include <cmath>

#include "hjtab/hjb/distributed/levelset_slab.hpp"
#include "hjtab/hjb/levelset/models.hpp"

using namespace hjtab;
using namespace hjtab::hjb::levelset;

TEST_CASE("levelset slab: one slab process equals solve_levelset", "[hjb][levelset][slab]") {
  for (bool periodic : {true, false}) {
    LevelSetProblem prob;
    prob.grid = Grid({Axis{"x", -6, 6, 15, periodic, ""}, Axis{"y", -6, 6, 12, false, ""},
                      Axis{"psi", 0, 2 * M_PI, 10, true, "rad"}});
    std::vector<double> x(3);
    for (std::size_t f = 0; f < prob.grid.size(); ++f) {
      prob.grid.node_coordinates(f, x);
      prob.target.push_back(std::hypot(x[0] - 1.0, x[1]) - 2.0);
    }
    LevelSetOptions opt;
    opt.final_time = 0.5;
    opt.dissipation = Dissipation::kLocal;
    opt.time_to_reach = true;
    const LevelSetResult a = solve_levelset(Air3D{}, prob, opt);
    hjb::SerialSlabComm comm;
    hjb::SlabLayout layout;
    const LevelSetResult b = solve_levelset_slab(Air3D{}, prob, opt, comm, &layout);
    CHECK(layout.halo == 3);
    REQUIRE(b.values.size() == 1);
    double d = 0.0, t = 0.0;
    for (std::size_t i = 0; i < prob.grid.size(); ++i) {
      d = std::max(d, std::abs(a.values.back()[i] - b.values[0][i]));
      if (std::isfinite(a.time_to_reach[i]))
        t = std::max(t, std::abs(a.time_to_reach[i] - b.time_to_reach[i]));
      else
        CHECK_FALSE(std::isfinite(b.time_to_reach[i]));
    }
    CHECK(d <= 1e-12);
    CHECK(t <= 1e-12);
    CHECK(b.summary.steps == a.summary.steps);
    CHECK(b.summary.negative_nodes == a.summary.negative_nodes);
    CHECK(b.summary.min_value == a.summary.min_value);
    // A reach tube only lowers the value: V <= phi_0 at every node.
    double rise = -1.0;  // largest V - phi_0 (Runge-Kutta round-off at most)
    for (std::size_t i = 0; i < prob.grid.size(); ++i)
      rise = std::max(rise, b.values[0][i] - prob.target[i]);
    CHECK(rise <= 1e-12);
  }
}
