// NaN never passes a check (issue 23, item 1): a model or table that yields NaN somewhere makes
// the solvers, error measures and clouds refuse with the place named, instead of reading as 0.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>

#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/distributed/sl_slab.hpp"
#include "hjtab/hjb/levelset/solver.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/report/attainable.hpp"
#include "hjtab/hjb/report/errors.hpp"
#include "hjtab/hjb/report/hausdorff.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"

using namespace hjtab;
using namespace hjtab::hjb;
using Catch::Matchers::Contains;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// x' = u (speed, heading), but NaN for the heading-0 control in the patch x, y > 0.55: one bad
// control among 8, which std::min over the controls used to drop.
struct NanPatch {
  static constexpr std::string_view kName = "nan_patch";
  static constexpr std::size_t kStateDim = 2;
  static constexpr std::size_t kControlDim = 2;
  static constexpr bool kSe2Invariant = false;
  static constexpr std::array<int, 3> kSe2Axes = kNoSe2Axes;
  static constexpr std::array<std::string_view, 2> kStateNames{"x", "y"};
  static constexpr std::array<std::string_view, 2> kControlNames{"speed", "heading"};
  void dynamics(const double* x, const double* u, double* dx) const {
    const bool bad = x[0] > 0.55 && x[1] > 0.55 && u[1] == 0.0;
    dx[0] = bad ? kNan : u[0] * std::cos(u[1]);
    dx[1] = u[0] * std::sin(u[1]);
  }
  std::array<double, 2> control_lower() const { return {0.0, -std::numbers::pi}; }
  std::array<double, 2> control_upper() const { return {1.0, std::numbers::pi}; }
  double lipschitz_bound() const { return 0.0; }
  double speed_bound() const { return 1.0; }
  bool se2_invariant() const { return false; }
};
static_assert(Model<NanPatch>);

// The same NaN for a model with translation axes: its feet go to the precomputed foot table.
struct NanTranslation : NanPatch {
  static constexpr std::array<bool, 2> kTranslationAxes{true, true};
  void dynamics(const double*, const double* u, double* dx) const {
    dx[0] = u[1] == 0.0 ? kNan : u[0] * std::cos(u[1]);
    dx[1] = u[0] * std::sin(u[1]);
  }
};

Grid square() { return Grid({{"x", -1.0, 1.0, 11, false, ""}, {"y", -1.0, 1.0, 11, false, ""}}); }

Problem disk() {
  Problem p;
  p.target_center = {0.0, 0.0};
  p.target_radius = 0.25;
  return p;
}

SolverOptions options(Scheme scheme) {
  SolverOptions o;
  o.scheme = scheme;
  o.control_samples = {2, 4};  // headings -pi, -pi/2, 0, pi/2
  o.tolerance = 1e-8;
  return o;
}

// Node 96 = (8, 8): x = y = -1 + 8 * 0.2, the patch's first node in row-major order.
const char* kPatchNode = "the value at node 96 (x = [0.600000, 0.600000]) is NaN";

}  // namespace

TEST_CASE("value iteration refuses a NaN value instead of converging", "[hjb][nan]") {
  SolveSummary s;
  CHECK_THROWS_WITH(
      solve_semi_lagrangian(NanPatch{}, square(), disk(), options(Scheme::kValueIteration), s),
      Contains("semi-Lagrangian sweep 1: ") && Contains(kPatchNode));
}

TEST_CASE("policy iteration refuses a NaN value instead of converging", "[hjb][nan]") {
  SolveSummary s;
  CHECK_THROWS_WITH(
      solve_semi_lagrangian(NanPatch{}, square(), disk(), options(Scheme::kPolicyIteration), s),
      Contains("semi-Lagrangian sweep 1: ") && Contains(kPatchNode));
}

TEST_CASE("a finite-horizon march refuses a NaN value", "[hjb][nan]") {
  Problem p = disk();
  p.kind = ProblemKind::kFiniteHorizon;
  p.horizon = 0.5;
  p.q_terminal = {1.0, 1.0};
  SolveSummary s;
  CHECK_THROWS_WITH(
      solve_semi_lagrangian(NanPatch{}, square(), p, options(Scheme::kValueIteration), s),
      Contains("semi-Lagrangian sweep 1: ") && Contains(kPatchNode));
}

TEST_CASE("the decomposed sweep refuses a NaN value on every rank", "[hjb][nan]") {
  SolverOptions o = options(Scheme::kValueIteration);
  o.gauss_seidel = false;
  SerialSlabComm comm;
  SolveSummary s;
  CHECK_THROWS_WITH(solve_semi_lagrangian_slab(NanPatch{}, square(), disk(), o, comm, s),
                    Contains("semi-Lagrangian sweep 1: ") && Contains(kPatchNode));
}

// Declares translation axes but is NaN on x > 0.55 (a broken contract): the foot table, built at
// x = -1, is clean, so only the per-node feet of nodes near the grid's ends meet the NaN, in the
// in-place Gauss-Seidel sweep.
struct NanEdges : NanPatch {
  static constexpr std::array<bool, 2> kTranslationAxes{true, true};
};

TEST_CASE("a Gauss-Seidel sweep refuses a NaN value instead of converging", "[hjb][nan]") {
  SolverOptions o = options(Scheme::kValueIteration);
  REQUIRE(o.gauss_seidel);
  SolveSummary s;
  CHECK_THROWS_WITH(solve_semi_lagrangian(NanEdges{}, square(), disk(), o, s),
                    Contains("semi-Lagrangian sweep 1: the value at node ") &&
                        Contains(") is NaN; the model's dynamics, costs or penalties give NaN"));
}

TEST_CASE("a NaN foot in the precomputed foot table is refused before the first sweep",
          "[hjb][nan]") {
  SolveSummary s;
  // Control 2 is (speed 0, heading 0): the first NaN foot, at the layer node (-1, -1).
  CHECK_THROWS_WITH(solve_semi_lagrangian(NanTranslation{}, square(), disk(),
                                          options(Scheme::kValueIteration), s),
                    Contains("semi-Lagrangian: the foot of x = [-1.000000, -1.000000] under "
                             "control 2 is ") &&
                        Contains("non-finite state"));
}

TEST_CASE("error measures refuse NaN errors and name the node or point", "[hjb][nan]") {
  const Grid g = square();
  std::vector<double> raw(g.size()), decoded(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) raw[i] = decoded[i] = 0.01 * static_cast<double>(i);
  decoded[17] = kNan;
  const auto pts = report::random_points(g, 20, 1);
  CHECK_THROWS_WITH(
      report::compression_study(g, raw, decoded, pts),
      Contains("compression study: the error at node 17 (decoded ") && Contains("is NaN"));
  CHECK_THROWS_WITH(
      report::gradient_bound(g, decoded),
      Contains("gradient bound: the difference between nodes ") && Contains("is NaN"));
  CHECK_THROWS_WITH(report::error_stats({0.1, kNan, 0.2}),
                    Contains("error statistics: error 1 is NaN"));
  // A NaN reference at one point: the multilinear error there must not read as 0.
  auto ref = [](std::span<const double> x) { return x[0] > 0.0 ? kNan : x[0]; };
  std::vector<double> pts2 = {-0.5, 0.0, 0.5, 0.0};
  CHECK_THROWS_WITH(report::interpolation_study(g, raw, ref, pts2),
                    Contains("interpolation study: the reference at point 1 [0.500000, "
                             "0.000000] is NaN"));
}

TEST_CASE("hausdorff refuses a NaN point instead of ignoring it", "[hjb][nan]") {
  report::PointCloud a{2, {0.0, 0.0, 1.0, 1.0}}, b{2, {0.0, 0.0, kNan, 5.0}};
  CHECK_THROWS_WITH(report::hausdorff(a, b),
                    Contains("hausdorff: point 1 of cloud B has coordinate 0 = "));
  CHECK_THROWS_WITH(report::hausdorff_brute_force(b, a),
                    Contains("hausdorff: point 1 of cloud A has coordinate 0 = "));
}

TEST_CASE("a cloud whose endpoints are NaN is refused, naming the sequence", "[hjb][nan]") {
  CloudOptions o;
  o.horizon = 0.5;
  o.alphabet = {{1.0, 0.5}, {1.0, 0.0}};
  // NanTranslation: K_f = 0, so a translation cloud; heading 0 (sequence 1) gives NaN.
  CHECK_THROWS_WITH(make_cloud_section(NanTranslation{}, o),
                    Contains("cloud: cloud 0: endpoint of sequence 1, state 0 is "));
}

TEST_CASE("the alphabet's eps refuses a NaN derivative", "[hjb][nan]") {
  CHECK_THROWS_WITH(report::alphabet_eps(NanTranslation{}, {0.0, 0.0}, {1.0, 0.5, 1.0, 1.0}, 9),
                    Contains("attainable study: the model's dynamics give NaN for probe "
                             "control "));
}
