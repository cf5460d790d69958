// `hjtab report` on the shipped unicycle example (coarsened): every section is written, report.json
// holds the numbers the library recomputes, and report.html renders in headless Chromium.
#include <algorithm>
#include <cmath>
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/report/attainable.hpp"
#include "hjtab/hjb/report/errors.hpp"
#include "hjtab/hjb/report/refine.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;
using nlohmann::json;
namespace rep = hjtab::hjb::report;

namespace {

// examples/unicycle_target.toml on a 5 x 11 x 8 grid (its target centre stays a node).
std::string build_example(const TempDir& dir, const std::string& sweep) {
  const std::string t = (dir / "u.hjt").string();
  const auto r = run_command(cli() + " build " + std::string(HJTAB_SOURCE_DIR) +
                             "/examples/unicycle_target.toml -o " + t +
                             " -q --threads 2 --set 'grid.axes[0].n=5' --set 'grid.axes[1].n=11'"
                             " --set 'grid.axes[2].n=8' --set 'sweep[0].values=" +
                             sweep + "'");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  return t;
}

const std::string kStudy =
    " --horizons 0.5,1 --levels 2,3,5 --reference-levels 9 --reference-sequences 1500"
    " --reference-switches 2 --points 400";

// The library options that kStudy passes on the command line.
rep::AttainableOptions study_options() {
  rep::AttainableOptions o;
  o.horizons = {0.5, 1.0};
  o.levels = {2, 3, 5};
  o.reference_levels = 9;
  o.reference_sequences = 1500;
  o.reference_switches = 2;
  return o;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("hjtab report: every section, report.json equals recomputed numbers", "[cli][report]") {
  TempDir dir;
  const std::string t = build_example(dir, "[1.0, 3.0]");
  const auto r = run_command(cli() + " report " + t + " -o " + (dir / "rep").string() + kStudy);
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("report [") != std::string::npos);  // progress lines
  const std::string md = slurp(dir / "rep/report.md");
  for (const char* h : {"## 1. Attainable sets", "## 2. Interpolation", "## 3. Compression",
                        "## 4. Solver convergence"})
    CHECK(md.find(h) != std::string::npos);
  for (const char* f : {"fig_value_attainable.png", "fig_hausdorff.png", "fig_interpolation.png",
                        "fig_compression.png", "fig_convergence.png"}) {
    CHECK(std::filesystem::file_size(dir / "rep" / f) > 5000);
    CHECK(md.find(std::string("](") + f + ")") != std::string::npos);
  }
  const std::string html = slurp(dir / "rep/report.html");
  CHECK(count(html, "src=\"data:image/png;base64,") == 7);  // + fig_budget_s0, s1
  CHECK(count(html, "<img") == 7);

  const json j = json::parse(slurp(dir / "rep/report.json"));
  const hjtab::TableSet set = hjtab::formats::read_hjt(t);
  CHECK(j["model"] == "unicycle");
  CHECK(j["situations"] == 2);

  // 1. attainable sets: the same study through the library.
  const rep::AttainableOptions o = study_options();
  const rep::AttainableStudy s = rep::attainable_study("unicycle", o);
  CHECK_FALSE(j["attainable"].contains("note"));  // the example's model has the default parameters
  CHECK(j["attainable"]["lipschitz_bound"] == 1.0);
  const json& rows = j["attainable"]["rows"];
  REQUIRE(rows.size() == s.rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    CHECK(rows[i]["hausdorff"].get<double>() == s.rows[i].hausdorff);
    CHECK(rows[i]["bound"].get<double>() == s.rows[i].bound);
    CHECK(rows[i]["eps"].get<double>() == s.rows[i].eps);
    CHECK(rows[i]["drift_rate"].get<double>() == s.rows[i].drift_rate);  // unicycle: K_f K = sqrt 2
    CHECK(s.rows[i].drift_rate == Approx(std::sqrt(2.0)));
    CHECK(s.rows[i].hausdorff <= s.rows[i].bound);
  }

  // 2. interpolation: situation 0 against the 2x refined solve.
  REQUIRE(j["interpolation"]["situations"].size() == 1);
  const json& in = j["interpolation"]["situations"][0];
  const hjtab::Table fine = rep::solve_refined(set, 0, 2);
  const auto pts = rep::random_points(set.grid(), 400, 1);
  const auto is = rep::interpolation_study(
      set.grid(), set.table(0).values,
      [&](std::span<const double> x) { return fine.grid.interpolate(fine.values, x); }, pts);
  CHECK(in["multilinear"]["max"].get<double>() == is.multilinear.max);
  CHECK(in["simplex"]["rms"].get<double>() == is.simplex.rms);
  CHECK(in["c"].get<double>() == is.c);
  CHECK(in["bound_violations"].get<std::size_t>() == is.bound_violations);
  CHECK(is.multilinear.max > 0.0);
  CHECK(j["convergence"]["refinement"][0]["fine_nodes"] == 9 * 21 * 16);
  // The second refinement (x4 fits under --max-refined-nodes) and the observed order from the
  // successive differences at the coarse nodes, as recomputed here.
  REQUIRE(j["convergence"]["refinement"].size() == 2);
  const json& r4 = j["convergence"]["refinement"][1];
  CHECK(r4["factor"] == 4);
  CHECK(r4["fine_nodes"] == 17 * 41 * 32);  // the periodic heading axis: 8 -> 32 nodes
  const hjtab::Table finer = rep::solve_refined(set, 0, 4);
  double d12 = 0, d24 = 0;
  std::vector<double> xn(3);
  for (std::size_t i = 0; i < set.grid().size(); ++i) {
    set.grid().node_coordinates(i, xn);
    const double v2 = fine.grid.interpolate(fine.values, xn);
    const double v4 = finer.grid.interpolate(finer.values, xn);
    d12 = std::max(d12, std::abs(set.table(0).values[i] - v2));
    d24 = std::max(d24, std::abs(v2 - v4));
  }
  CHECK(r4["successive_difference"].get<double>() == d24);
  CHECK(r4["observed_order"].get<double>() == Approx(std::log2(d12 / d24)).epsilon(1e-12));
  // No sign is asserted: on this 5 x 11 x 8 grid the sequence is pre-asymptotic (order -0.14);
  // on 11 x 21 x 16 the same study gives +0.34 (docs/report.md).
  CHECK(md.find("observed order") != std::string::npos);

  // 3. compression: tiled at 1e-3 of the range, node max within the tolerance, as recomputed.
  REQUIRE(j["compression"]["situations"].size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    const json& c = j["compression"]["situations"][k];
    const auto& v = set.table(k).values;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    hjtab::compress::EncodeOptions eo;
    eo.codec = hjtab::compress::Codec::kTiled;
    eo.tolerance = 1e-3 * (*hi - *lo);
    const auto e = hjtab::compress::encode(set.grid(), v, eo);
    const auto d = hjtab::compress::decode(set.grid(), e.codec_id, e.payload);
    const auto cs =
        rep::compression_study(set.grid(), v, d, rep::random_points(set.grid(), 400, 2));
    CHECK(c["node_max"].get<double>() == cs.node_max);
    CHECK(c["random_points"]["max"].get<double>() == cs.points.max);
    CHECK(cs.node_max <= eo.tolerance);
    CHECK(cs.points.max <= eo.tolerance);
  }

  // 4. convergence: the residual history of the table metadata.
  for (std::size_t k = 0; k < 2; ++k) {
    const json m = json::parse(set.table(k).metadata_json);
    const json& c = j["convergence"]["situations"][k];
    CHECK(c["residuals"] == m["residuals"]);
    CHECK(c["iterations"] == m["iterations"]);
    CHECK(c["residuals"].back().get<double>() <= 1e-6);
  }
}

TEST_CASE("hjtab report: report.html renders in headless Chromium",
          "[.][slow][cli][report][browser]") {
  TempDir dir;
  const std::string t = build_example(dir, "[2.0]");
  const std::string out = (dir / "rep").string();
  REQUIRE(run_command(cli() + " report " + t + " -o " + out + " -q" + kStudy).exit_code == 0);
  const std::string shot = (dir / "shot.png").string(), profile = (dir / "profile").string();
  std::filesystem::create_directories(profile);
  const auto r = run_command(
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --enable-logging=stderr --v=0 --user-data-dir=" +
      profile + " --window-size=1000,2400 --screenshot=" + shot + " file://" + out +
      "/report.html");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  REQUIRE(std::filesystem::exists(shot));
  CHECK(r.out.find(":CONSOLE") == std::string::npos);  // no script error or console message
  // The embedded images are the figure files, byte for byte (base64 decoded by Python).
  const auto embedded = run_command(
      "/usr/bin/python3 -c \"import re, sys, base64, glob; d = sys.argv[1];"
      " h = open(d + '/report.html').read();"
      " e = [base64.b64decode(x) for x in re.findall('base64,([A-Za-z0-9+/=]+)', h)];"
      " f = [open(p, 'rb').read() for p in sorted(glob.glob(d + '/fig_*.png'))];"
      " print(len(e), len(f), sorted(e) == sorted(f))\" " +
          out,
      false);
  CHECK(embedded.out == "6 6 True\n");  // + fig_budget_s0
  // Non-trivial: many colours (plots, text), not a blank page.
  const auto colours = run_command(
      "/usr/bin/python3 -c \"import sys; import matplotlib.image as m; import numpy as n;"
      " a = m.imread(sys.argv[1]); print(a.shape[0], a.shape[1],"
      " len(n.unique((a[..., :3] * 255).astype(int).reshape(-1, 3), axis=0)))\" " +
          shot,
      false);
  INFO(colours.out);
  REQUIRE(colours.exit_code == 0);
  std::istringstream in(colours.out);
  int h = 0, w = 0, distinct = 0;
  in >> h >> w >> distinct;
  CHECK(h == 2400);
  CHECK(w == 1000);
  CHECK(distinct > 50);
}

TEST_CASE("hjtab report: the attainable study uses the model as built, sweeps included",
          "[cli][report]") {
  TempDir dir;
  const std::string t = (dir / "fast.hjt").string();
  // vmax swept to 2 (situation 0) on top of wmax = 0.5 set in the spec: K_f and the clouds change.
  const auto b = run_command(
      cli() + " build " + std::string(HJTAB_SOURCE_DIR) + "/examples/unicycle_target.toml -o " +
      t + " -q --threads 2 --set 'grid.axes[0].n=5' --set 'grid.axes[1].n=11'" +
      " --set 'grid.axes[2].n=8' --set 'model.wmax=0.5' --set 'sweep[0].key=\"model.vmax\"'" +
      " --set 'sweep[0].name=\"vmax\"' --set 'sweep[0].values=[2.0, 3.0]'");
  INFO(b.out);
  REQUIRE(b.exit_code == 0);
  const auto r = run_command(cli() + " report " + t + " -o " + (dir / "rep").string() + kStudy +
                             " --refine 1 -q");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(slurp(dir / "rep/report.json"));
  CHECK(j["attainable"]["parameters"] == "as built (situation 0)");
  CHECK_FALSE(j["attainable"].contains("note"));  // the study's K_f and K are the table's
  hjtab::hjb::Unicycle m;
  m.vmax = 2.0;
  m.wmax = 0.5;
  const rep::AttainableOptions o = study_options();
  const rep::AttainableStudy s = rep::attainable_study(m, o);
  CHECK(j["attainable"]["speed_bound"].get<double>() == s.speed_bound);
  CHECK(s.lipschitz_bound == Approx(2.0));
  CHECK(s.speed_bound == Approx(std::hypot(2.0, 0.5)));
  const json& rows = j["attainable"]["rows"];
  REQUIRE(rows.size() == s.rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    CHECK(rows[i]["hausdorff"].get<double>() == s.rows[i].hausdorff);
    CHECK(rows[i]["bound"].get<double>() == s.rows[i].bound);
  }
}
