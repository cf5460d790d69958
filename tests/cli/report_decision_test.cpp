// `hjtab report`'s AS-MPC decision row of the error budget (issue 25): the argmin changes and |dJ|
// equal the runtime controller stepped here on the same states, with tables made independently
// (`hjtab build` for the raw one, `hjtab compress --tol auto` for the compressed one, the refined
// solve written and given its cloud by `hjtab cloud`), and each situation's budget figure is drawn.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/report/errors.hpp"
#include "hjtab/hjb/report/refine.hpp"
#include "hjtab/hjt_controller.h"
#include "hjtab/hjtab.h"
#include "richardson.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;
using nlohmann::json;
namespace rep = hjtab::hjb::report;

namespace {

const std::size_t kStates = 150;
const std::string kStudy = " -q --horizons 0.5,1 --levels 2,3 --reference-levels 5 --reference-sequences 300"
                           " --reference-switches 1 --points 200 --max-refined-nodes 20000";
const std::string kReport = kStudy + " --decision-states 150";

struct Steps {
  std::vector<std::uint32_t> point;
  std::vector<double> j, value;
  std::vector<bool> ok;
};

// `path` + a cloud (Delta = 1 s, the spec's controls 3 x 9) by `hjtab cloud`, stepped from `x`.
Steps step_all(const TempDir& dir, const std::string& path, std::uint32_t situation, const std::vector<double>& x) {
  const std::string with_cloud = (dir / (std::filesystem::path(path).stem().string() + "_cloud.hjt")).string();
  if (!std::filesystem::exists(with_cloud))
    REQUIRE(run_command(cli() + " cloud " + path + " -o " + with_cloud + " --horizon 1 --levels 3,9").exit_code == 0);
  hjt_status st;
  hjt_table* t = hjt_open(with_cloud.c_str(), &st);
  REQUIRE(t);
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.situation = situation;
  hjt_controller* c = hjt_controller_create(t, &o, &st);
  REQUIRE(c);
  Steps s;
  for (std::size_t i = 0; i < x.size() / 3; ++i) {
    hjt_asmpc_out r;
    const bool ok = hjt_asmpc_step(c, &x[3 * i], &r) >= 0 && std::isfinite(r.value);
    double v = NAN;
    if (hjt_controller_value(c, &x[3 * i], &v) < 0) v = NAN;
    s.point.push_back(r.point), s.j.push_back(r.value), s.value.push_back(v), s.ok.push_back(ok);
  }
  hjt_controller_destroy(c);
  hjt_close(t);
  return s;
}

// The states both count: off the target by the gate table's value, every step successful.
std::vector<std::size_t> used_states(const Steps& gate, const std::vector<const Steps*>& all) {
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < gate.value.size(); ++i) {
    bool ok = std::isfinite(gate.value[i]) && gate.value[i] > 0;
    for (const Steps* s : all) ok = ok && s->ok[i];
    if (ok) used.push_back(i);
  }
  return used;
}

// The pair a/b of a decision row (null when the report has none).
json pair_of(const json& decision, const std::string& a, const std::string& b) {
  for (const auto& p : decision["pairs"])
    if (p["a"] == a && p["b"] == b) return p;
  return nullptr;
}

void check_pair(const json& p, const Steps& a, const Steps& b, const std::vector<std::size_t>& used) {
  REQUIRE(p.is_object());
  std::size_t changed = 0;
  double dmax = 0, dsum = 0;
  for (std::size_t i : used) {
    changed += a.point[i] != b.point[i];
    dmax = std::max(dmax, std::abs(a.j[i] - b.j[i]));
    dsum += std::abs(a.j[i] - b.j[i]);
  }
  INFO(p.dump());
  CHECK(p["changed"] == changed);
  CHECK(p["rate"].get<double>() == Approx(double(changed) / double(used.size())).epsilon(1e-12));
  CHECK(p["dj_max"].get<double>() == Approx(dmax).epsilon(1e-9).margin(1e-15));
  CHECK(p["dj_mean"].get<double>() == Approx(dsum / double(used.size())).epsilon(1e-9).margin(1e-15));
}

}  // namespace

TEST_CASE("report: the budget's AS-MPC decision changes equal the controller stepped on the same states",
          "[cli][report][budget]") {
  TempDir dir;
  const std::string h = build_unicycle(dir, 9, 21, 12), out = (dir / "rep").string();
  // The report on the raw table compresses it at 0.1 x its solve estimate: `compress --tol auto`.
  const std::string c = (dir / "auto.hjt").string();
  REQUIRE(run_command(cli() + " compress " + h + " -o " + c + " --tol auto --codec tiled").exit_code == 0);
  const auto r = run_command(cli() + " report " + h + " -o " + out + kReport);
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(dir / "rep" / "report.json");
  const json b = json::parse(in)["budget"]["situations"];
  const hjtab::TableSet raw = hjtab::formats::read_hjt(h);
  const std::vector<double> x = rep::random_points(raw.grid(), kStates, 1 + 3);
  // The exact table of situation 0: the refined solve, written with the set's spec.
  hjtab::TableSet fine(rep::refined_grid(raw.grid(), 2), raw.parameter_names());
  fine.add(raw.parameters(0), rep::solve_refined(raw, 0, 2));
  fine.metadata_json = raw.metadata_json;
  fine.outside_slope = raw.outside_slope;  // the out-of-box policy scores the cloud points off the grid
  const std::string f = (dir / "fine.hjt").string();
  hjtab::formats::write_hjt(f, fine);
  const json file = json::parse(hjtab::formats::read_metadata_text(c))["compression"]["situations"];
  REQUIRE(b.size() == 2);
  for (std::uint32_t k = 0; k < 2; ++k) {
    const json& d = b[k]["decision"];
    INFO("situation " << k << ": " << d.dump());
    CHECK(d["states_sampled"] == kStates);
    CHECK(d["tables"]["raw"] == "as stored in the file");
    CHECK(d["compressed_tolerance"] == file[k]["tolerance"]);
    const Steps sr = step_all(dir, h, k, x), sc = step_all(dir, c, k, x);
    if (k == 0) {
      const Steps se = step_all(dir, f, 0, x);
      const auto used = used_states(sr, {&sr, &sc, &se});
      CHECK(d["states_used"] == used.size());
      CHECK(used.size() > kStates / 2);
      check_pair(pair_of(d, "raw", "exact"), sr, se, used);
      check_pair(pair_of(d, "compressed", "exact"), sc, se, used);
      check_pair(pair_of(d, "compressed", "raw"), sc, sr, used);
      // The solve error moves decisions: the exact table picks other points on some states.
      CHECK(pair_of(d, "raw", "exact").value("changed", 0) > 0);
    } else {
      CHECK(d["tables"]["exact"].is_null());
      CHECK(d["pairs"].size() == 1);
      const auto used = used_states(sr, {&sr, &sc});
      CHECK(d["states_used"] == used.size());
      check_pair(pair_of(d, "compressed", "raw"), sc, sr, used);
    }
    const std::filesystem::path fig = dir / "rep" / ("fig_budget_s" + std::to_string(k) + ".png");
    CHECK(std::filesystem::exists(fig));
    if (std::filesystem::exists(fig)) CHECK(std::filesystem::file_size(fig) > 5000);
  }
  CHECK(!std::filesystem::exists(dir / "rep" / "budget_decision.hjt"));  // the scratch file is gone
  std::ifstream md(dir / "rep" / "report.md");
  const std::string text{std::istreambuf_iterator<char>(md), std::istreambuf_iterator<char>()};
  CHECK_THAT(text, Catch::Contains("argmin changes raw/exact") && Catch::Contains("fig_budget_s1.png"));
}

TEST_CASE("report: on a compressed file the budget's decisions compare its table with the raw re-solve",
          "[cli][report][budget]") {
  TempDir dir;
  const std::string h = build_unicycle(dir, 9, 21, 12), out = (dir / "rep").string();
  const std::string c = (dir / "c.hjt").string();
  REQUIRE(run_command(cli() + " compress " + h + " -o " + c + " --tol auto").exit_code == 0);
  const auto r = run_command(cli() + " report " + c + " -o " + out + kReport + " --refine 1");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(dir / "rep" / "report.json");
  const json b = json::parse(in)["budget"]["situations"];
  const std::vector<double> x = rep::random_points(hjtab::formats::read_hjt(h).grid(), kStates, 1 + 3);
  REQUIRE(b.size() == 2);
  for (std::uint32_t k = 0; k < 2; ++k) {
    const json& d = b[k]["decision"];
    INFO("situation " << k << ": " << d.dump());
    CHECK(d["tables"]["raw"] == "solved again from the stored spec on the table's grid");
    CHECK(d["tables"]["exact"].is_null());  // --refine 1: no refined solve
    // The raw re-solve is the table `hjtab build` wrote, so stepping h is the recomputation.
    const Steps sr = step_all(dir, h, k, x), sc = step_all(dir, c, k, x);
    const auto used = used_states(sr, {&sr, &sc});
    CHECK(d["states_used"] == used.size());
    check_pair(pair_of(d, "compressed", "raw"), sc, sr, used);
    CHECK(std::filesystem::exists(dir / "rep" / ("fig_budget_s" + std::to_string(k) + ".png")));
  }
  // --decision-states 0: no row (and no raw re-solve), said in "skipped".
  const auto none = run_command(cli() + " report " + h + " -o " + (dir / "none").string() + kStudy +
                                " --refine 1 --decision-states 0");
  REQUIRE(none.exit_code == 0);
  CHECK_THAT(none.out, Catch::Contains("skipped budget: AS-MPC decisions: --decision-states 0"));
  std::ifstream in0(dir / "none" / "report.json");
  CHECK(!json::parse(in0)["budget"]["situations"][0].contains("decision"));
}
