// Proposition 1 (i) of the seed paper on the unicycle example (examples/unicycle_target.toml, its
// grid and target, situation target_x = 2): the closed-loop AS-MPC cost sum_k J_k over V(x0)
// approaches 1 as the horizon Delta of the cloud shrinks.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "controller_support.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/report/closed_loop.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"
#include "hjtab/hjt_controller.h"

using namespace hjtab;
namespace rep = hjb::report;

namespace {

TableSet example_table() {
  const Grid g({{"x", 0.0, 4.0, 41, false, "m"}, {"y", 0.0, 10.0, 101, false, "m"},
                {"psi", -M_PI, M_PI, 32, true, "rad"}});
  hjb::Problem p;
  p.target_center = {2.0, 8.0};
  p.target_radius = 0.3;
  hjb::SolverOptions o;
  o.control_samples = {3, 9};
  hjb::SolveSummary summary;
  auto v = hjb::solve_semi_lagrangian(hjb::Unicycle{}, g, p, o, summary);
  for (double& x : v) x = hjb::kruzkov_to_time(x, 100.0);  // seconds, as store = "time"
  TableSet set(g, {});
  set.add({}, Table(g, std::move(v)));
  return set;
}

}  // namespace

TEST_CASE("Proposition 1: closed-loop cost / V(x0) falls towards 1 as Delta shrinks (unicycle)",
          "[runtime][closed_loop][prop1]") {
  const TableSet set = example_table();
  const std::vector<std::vector<double>> starts = {
      {2.0, 1.0, M_PI / 2}, {0.5, 2.0, 0.0}, {3.5, 3.0, M_PI}, {1.0, 5.0, -M_PI / 2}, {3.0, 1.5, -2.5}};
  test::TempDir dir;
  std::vector<rep::ClosedLoopSummary> rows;
  for (const double delta : {1.0, 0.5, 0.25, 0.125}) {
    hjb::CloudOptions co;
    co.horizon = delta;
    co.levels = {3, 9};
    const auto path = dir.path() / "t.hjt";
    test::write_with_clouds(path, set, {hjb::make_cloud_section(hjb::Unicycle{}, co)});
    test::Handle h = test::open_controller(path);
    const auto controller = [&](const std::vector<double>& x) {
      hjt_asmpc_out out;
      REQUIRE(hjt_asmpc_step(h.ctrl, x.data(), &out) >= 0);
      return std::vector<double>(out.control, out.control + 2);
    };
    const auto value = [&](const std::vector<double>& x) {
      double v = 0;
      REQUIRE(hjt_value(h.table, 0, x.data(), &v) >= 0);
      return v;
    };
    rep::ClosedLoopOptions lo;
    lo.delta = delta;
    lo.target_center = {2.0, 8.0};
    lo.target_radius = 0.3;
    lo.max_time = 60;
    std::vector<rep::ClosedLoopRun> runs;
    for (const auto& s : starts) runs.push_back(rep::closed_loop_run(hjb::Unicycle{}, controller, value, s, lo));
    rows.push_back(rep::summarize(delta, runs));
    const auto& r = rows.back();
    std::printf("Delta %.3f s: reached %zu/%zu, cost/V(x0) mean %.4f (min %.4f, max %.4f), "
                "step gap %.4f\n", delta, r.reached, r.runs, r.mean_ratio, r.min_ratio, r.max_ratio,
                r.mean_step_gap);
    CHECK(r.reached == r.runs);
  }
  // Monotone towards 1 within a noise of 0.01 (the table's own O(dx) error in V(x0)), and close.
  for (std::size_t k = 1; k < rows.size(); ++k)
    CHECK(std::abs(rows[k].mean_ratio - 1) <= std::abs(rows[k - 1].mean_ratio - 1) + 0.01);
  CHECK(std::abs(rows.back().mean_ratio - 1) < std::abs(rows.front().mean_ratio - 1));
}
