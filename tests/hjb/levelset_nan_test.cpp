// The level-set solver refuses NaN (issue 23, item 1): a NaN dissipation bound would drop out of
// the CFL step's max, and a NaN value would count as neither reached nor negative.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "hjtab/hjb/distributed/levelset_slab.hpp"
#include "hjtab/hjb/levelset/solver.hpp"

using namespace hjtab;
using namespace hjtab::hjb::levelset;
using Catch::Matchers::Contains;

namespace {

// Expansion at speed 1 (H = -|p|), with a NaN alpha or a NaN H on nodes x > 0.55.
template <bool kNanAlpha>
struct NanExpansion {
  static constexpr std::size_t kDim = 2;
  static constexpr std::string_view kName = "nan_expansion";
  template <class R>
  struct Kernel {
    R hamiltonian(const R* x, const std::size_t*, const R* p) const {
      if (!kNanAlpha && x[0] > R(0.55)) return std::numeric_limits<R>::quiet_NaN();
      return -std::sqrt(p[0] * p[0] + p[1] * p[1]);
    }
    void alpha(const R* x, const std::size_t*, R* a) const {
      a[0] = a[1] = R(1);
      if (kNanAlpha && x[0] > R(0.55)) a[0] = std::numeric_limits<R>::quiet_NaN();
    }
  };
  template <class R>
  Kernel<R> kernel(const Grid&) const {
    return {};
  }
};

LevelSetProblem problem() {
  LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -1.0, 1.0, 21, false, ""}, Axis{"y", -1.0, 1.0, 21, false, ""}});
  prob.boundary = {Boundary::kExtrapolate, Boundary::kExtrapolate};
  std::vector<double> x(2);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 0.3);
  }
  return prob;
}

LevelSetOptions options() {
  LevelSetOptions opt;
  opt.set = SetKind::kReachSet;
  opt.final_time = 0.2;
  opt.threads = 1;
  return opt;
}

}  // namespace

TEST_CASE("levelset refuses a NaN dissipation bound before marching", "[hjb][levelset][nan]") {
  // Node 336 = (16, 0): x = -1 + 16 * 0.1 = 0.6, the first node with x > 0.55.
  CHECK_THROWS_WITH(solve_levelset(NanExpansion<true>{}, problem(), options()),
                    "levelset: the model's dissipation bound |dH/dp_0| at node 336 is NaN");
}

TEST_CASE("levelset refuses a NaN value instead of storing it", "[hjb][levelset][nan]") {
  CHECK_THROWS_WITH(
      solve_levelset(NanExpansion<false>{}, problem(), options()),
      Contains("levelset: the value at node ") && Contains(" is NaN at t = 0.200000"));
}

TEST_CASE("the slab level-set driver refuses NaN on every rank together",
          "[hjb][levelset][slab][nan]") {
  hjb::SerialSlabComm comm;
  CHECK_THROWS_WITH(solve_levelset_slab(NanExpansion<true>{}, problem(), options(), comm),
                    "levelset: the model's dissipation bound |dH/dp| at node 336 is NaN");
  CHECK_THROWS_WITH(
      solve_levelset_slab(NanExpansion<false>{}, problem(), options(), comm),
      Contains("levelset: the value at node ") && Contains(" is NaN at t = 0.200000"));
}
