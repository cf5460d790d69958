// `hjtab report --closed-loop` (issue 20 item 3, Proposition 1) on the shipped unicycle example,
// situation target_x = 2 only: one row per Delta, every start reached, the ratio cost / V(x0)
// falling towards 1; a table without a build spec is skipped with its reason, bad starts refused.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;
using nlohmann::json;

namespace {

json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

const std::string kCheap = " -q --refine 1 --points 100 --horizons 1 --levels 2 --reference-levels 3"
                           " --reference-sequences 100";

}  // namespace

TEST_CASE("hjtab report --closed-loop: cost / V(x0) per Delta on the unicycle example",
          "[cli][report][closed_loop]") {
  TempDir dir;
  const std::string t = (dir / "u.hjt").string();
  const auto b = run_command(cli() + " build " + std::string(HJTAB_SOURCE_DIR) +
                             "/examples/unicycle_target.toml -o " + t +
                             " -q --threads 2 --set 'sweep[0].values=[2.0]'");
  INFO(b.out);
  REQUIRE(b.exit_code == 0);
  const std::string starts = "2,1,1.5707963267948966,0.5,2,0,3.5,3,3.141592653589793,1,5,-1.5707963267948966,3,1.5,-2.5";
  const auto r = run_command(cli() + " report " + t + " -o " + (dir / "rep").string() + kCheap +
                             " --closed-loop --closed-loop-starts " + starts);
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const json cl = read_json(dir / "rep/report.json")["closed_loop"];
  REQUIRE(cl["rows"].size() == 4);
  double previous = INFINITY;
  for (std::size_t k = 0; k < 4; ++k) {
    const json& q = cl["rows"][k];
    std::printf("report --closed-loop: Delta %g s: mean ratio %.4f (min %.4f, max %.4f), step gap %.4f\n",
                q["delta"].get<double>(), q["mean_ratio"].get<double>(), q["min_ratio"].get<double>(),
                q["max_ratio"].get<double>(), q["mean_step_gap"].get<double>());
    CHECK(q["delta"].get<double>() == std::vector<double>{1, 0.5, 0.25, 0.125}[k]);
    CHECK(q["reached"] == 5);
    // The row's mean is the mean of its runs' sum J_k / V(x0).
    double mean = 0;
    for (const auto& run : cl["runs"][k]["runs"]) {
      double sum = 0;
      for (double j : run["step_costs"]) sum += j;
      CHECK(std::abs(sum - run["cost"].get<double>()) < 1e-9);
      mean += sum / run["value0"].get<double>() / 5;
    }
    CHECK(std::abs(mean - q["mean_ratio"].get<double>()) < 1e-12);
    const double gap = std::abs(q["mean_ratio"].get<double>() - 1);
    CHECK(gap <= previous + 0.01);  // monotone towards 1 within the table's noise
    previous = gap;
  }
  CHECK(previous < 0.01);
  std::ifstream md(dir / "rep/report.md");
  const std::string text{std::istreambuf_iterator<char>(md), std::istreambuf_iterator<char>()};
  CHECK(text.find("## 6. Closed loop (Proposition 1)") != std::string::npos);
  CHECK(std::filesystem::file_size(dir / "rep/fig_closed_loop.png") > 5000);
  CHECK(!std::filesystem::exists(dir / "rep/closed_loop_cloud.hjt"));  // the scratch file is gone

  const auto bad = run_command(cli() + " report " + t + " -o " + (dir / "bad").string() + kCheap +
                               " --closed-loop --closed-loop-starts 1,2");
  CHECK(bad.exit_code == 3);
  CHECK(bad.out.find("--closed-loop-starts: 2 numbers are not whole states of 3") != std::string::npos);
}

TEST_CASE("hjtab report --closed-loop: a table without a build spec is skipped with the reason",
          "[cli][report][closed_loop]") {
  TempDir dir;
  const std::string t = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + t + " --n 11 11").exit_code == 0);
  const auto r = run_command(cli() + " report " + t + " -o " + (dir / "rep").string() + kCheap +
                             " --closed-loop");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("skipped closed loop (Proposition 1): the metadata holds no minimum-time build spec") !=
        std::string::npos);
  CHECK(read_json(dir / "rep/report.json")["closed_loop"]["rows"].empty());
}
