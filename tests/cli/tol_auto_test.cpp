// `hjtab compress --tol auto`: each situation's tolerance is --tol-fraction x its solve-error
// estimate, and that estimate equals Richardson's recomputed here from tables that `hjtab build`
// solved on the coarser grids; the decoded table never leaves the requested fraction.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjtab.h"
#include "hjtab/hjt_controller.h"
#include "richardson.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;
using nlohmann::json;

TEST_CASE("compress --tol auto: the tolerance is the fraction of an independently recomputed Richardson estimate",
          "[cli][compress][tol_auto]") {
  TempDir dir;
  const std::string h = build_unicycle(dir, 17, 41, 16), h2 = build_unicycle(dir, 9, 21, 8), h4 = build_unicycle(dir, 5, 11, 4);
  const hjtab::TableSet raw = hjtab::formats::read_hjt(h), s2 = hjtab::formats::read_hjt(h2), s4 = hjtab::formats::read_hjt(h4);
  const double fraction = GENERATE(0.1, 0.3);
  const std::string out = (dir / "a.hjt").string();
  const auto r = run_command(cli() + " compress " + h + " -o " + out + " --tol auto --tol-fraction " + std::to_string(fraction), false);
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("solve error estimate"));
  const json meta = json::parse(hjtab::formats::read_metadata_text(out));
  const hjtab::TableSet dec = hjtab::formats::read_hjt(out);
  for (std::size_t k = 0; k < raw.size(); ++k) {
    const hjtab::Table &t = raw.table(k), &t2 = s2.table(k), &t4 = s4.table(k);
    const Richardson rich = richardson(t, t2, t4);
    const double p_obs = rich.observed_order, estimate = rich.estimate;
    REQUIRE(estimate > 0);
    const json& c = meta["compression"]["situations"][k];
    const json& why = c["tol_auto"];
    CHECK(why["method"] == "richardson, observed order");
    CHECK(why["observed_order"].get<double>() == Approx(p_obs).epsilon(1e-12));
    CHECK(why["solve_error_estimate"].get<double>() == Approx(estimate).epsilon(1e-12));
    CHECK(why["fraction"].get<double>() == fraction);
    CHECK(c["tolerance"].get<double>() == Approx(fraction * estimate).epsilon(1e-12));
    CHECK(c["tol_argument"] == "auto");
    // Never beyond the requested fraction, measured here on every decoded node.
    double worst = 0;
    for (std::size_t i = 0; i < t.values.size(); ++i)
      if (std::isfinite(t.values[i])) worst = std::max(worst, std::fabs(t.values[i] - dec.table(k).values[i]));
    CHECK(worst > 0);
    CHECK(worst <= fraction * estimate);
    CHECK(c["measured_max_error"].get<double>() == worst);
  }
}

TEST_CASE("compress --tol auto: bad arguments and tables without a spec are one clear line", "[cli][compress][tol_auto]") {
  TempDir dir;
  const std::string h = build_unicycle(dir, 9, 21, 8), out = (dir / "a.hjt").string();
  auto r = run_command(cli() + " compress " + h + " -o " + out + " --tol auto --relative");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("--tol auto and --relative"));
  r = run_command(cli() + " compress " + h + " -o " + out + " --tol auto --tol-fraction 1.5");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("--tol-fraction must be in (0, 1]"));
  r = run_command(cli() + " compress " + h + " -o " + out + " --tol 1e-3x");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("--tol must be a number or auto"));
  // An odd cell count cannot be coarsened: the axis is named.
  const std::string odd = build_unicycle(dir, 6, 21, 8);
  r = run_command(cli() + " compress " + odd + " -o " + out + " --tol auto");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("axis x has 5 cells"));
  // A table `hjtab sample` wrote has no spec to solve again.
  const std::string s = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + s + " --speeds 1").exit_code == 0);
  r = run_command(cli() + " compress " + s + " -o " + out + " --tol auto");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("--tol auto, situation 0"));
  CHECK(run_command("test -e " + out).exit_code != 0);  // nothing written
}

namespace {

struct DecisionChanges {
  std::size_t steps = 0, changed = 0;
  double max_j_change = 0;
};

// AS-MPC steps from the same pseudo-random states on two files of one table (each with its cloud):
// how often the chosen cloud point differs, and the largest |J' - J| of the chosen points.
DecisionChanges compare_steps(const std::string& a, const std::string& b, std::uint32_t situation, std::size_t count) {
  auto ta = hjtab::formats::open_hjt(a), tb = hjtab::formats::open_hjt(b);
  hjt_status st;
  hjt_controller* ca = hjt_controller_create(ta.get(), nullptr, &st);
  REQUIRE(st == HJT_OK);
  hjt_controller* cb = hjt_controller_create(tb.get(), nullptr, &st);
  REQUIRE(st == HJT_OK);
  REQUIRE(hjt_controller_set_situation(ca, situation) == HJT_OK);
  REQUIRE(hjt_controller_set_situation(cb, situation) == HJT_OK);
  DecisionChanges d;
  std::uint64_t s = 12345;
  const auto uniform = [&s](double lo, double hi) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  for (std::size_t i = 0; i < count; ++i) {
    // Inside the box by more than a horizon's travel (0.5 s at 1 m/s), so z* stays on the table.
    const double x[3] = {uniform(0.6, 3.4), uniform(0.6, 9.4), uniform(-M_PI, M_PI)};
    hjt_asmpc_out oa, ob;
    if (hjt_asmpc_step(ca, x, &oa) != HJT_OK || hjt_asmpc_step(cb, x, &ob) != HJT_OK) continue;
    ++d.steps;
    d.changed += oa.point != ob.point;
    d.max_j_change = std::max(d.max_j_change, std::fabs(oa.value - ob.value));
  }
  hjt_controller_destroy(ca);
  hjt_controller_destroy(cb);
  return d;
}

}  // namespace

TEST_CASE("compress --tol auto: the AS-MPC decisions it changes are measured; J moves by at most the tolerance",
          "[cli][compress][tol_auto]") {
  TempDir dir;
  const std::string h = build_unicycle(dir, 17, 41, 16);
  const std::string cloud_args = " --horizon 0.5 --levels 3,9";
  const std::string raw = (dir / "raw.hjt").string(), a = (dir / "a.hjt").string(), ac = (dir / "ac.hjt").string(),
                    r = (dir / "r.hjt").string(), rc = (dir / "rc.hjt").string();
  REQUIRE(run_command(cli() + " cloud " + h + " -o " + raw + cloud_args).exit_code == 0);
  // compress keeps the values only: the cloud is added to each compressed file again.
  REQUIRE(run_command(cli() + " compress " + h + " -o " + a + " --tol auto").exit_code == 0);
  REQUIRE(run_command(cli() + " cloud " + a + " -o " + ac + cloud_args).exit_code == 0);
  REQUIRE(run_command(cli() + " compress " + h + " -o " + r + " --tol 1e-3 --relative").exit_code == 0);
  REQUIRE(run_command(cli() + " cloud " + r + " -o " + rc + cloud_args).exit_code == 0);
  const json ma = json::parse(hjtab::formats::read_metadata_text(a)), mr = json::parse(hjtab::formats::read_metadata_text(r));
  for (std::uint32_t k = 0; k < 2; ++k) {
    const double tol_a = ma["compression"]["situations"][k]["tolerance"], tol_r = mr["compression"]["situations"][k]["tolerance"];
    const DecisionChanges da = compare_steps(raw, ac, k, 2000), dr = compare_steps(raw, rc, k, 2000);
    REQUIRE(da.steps > 1500);
    REQUIRE(dr.steps == da.steps);
    // Interpolation is a convex combination of nodes, so every cloud point's J moves by <= tol,
    // and so does the minimum.
    CHECK(da.max_j_change <= tol_a * (1 + 1e-9));
    CHECK(dr.max_j_change <= tol_r * (1 + 1e-9));
    std::printf("situation %u: --tol auto (tol %.4g): %zu of %zu decisions changed, max |dJ| %.4g; "
                "1e-3 of range (tol %.4g): %zu changed, max |dJ| %.4g\n",
                k, tol_a, da.changed, da.steps, da.max_j_change, tol_r, dr.changed, dr.max_j_change);
  }
}
