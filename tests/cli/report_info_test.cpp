// `hjtab report` and `hjtab info` on tables hjtab did not build (converted, compressed), and the
// errors that say what to do (issue 24 items 4 and 5): each case with its message.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/model_params.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;
using nlohmann::json;

namespace {

// A table as a conversion leaves it: values on a grid, no [model] spec, no solver summary.
std::string converted_table(const TempDir& dir) {
  Grid g({{"x", 0.0, 4.0, 9, false, "m"}, {"y", 0.0, 10.0, 11, false, "m"},
          {"psi", -M_PI, M_PI, 8, true, "rad"}});
  std::vector<double> v(g.size());
  std::vector<double> x(3);
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    v[i] = std::hypot(x[0] - 2.0, x[1] - 8.0) + 0.1 * std::cos(x[2]);
  }
  const std::string path = (dir / "conv.hjt").string();
  formats::write_hjt(path, Table(g, v));
  return path;
}

json report_json(const std::filesystem::path& dir) {
  std::ifstream in(dir / "report.json");
  return json::parse(in);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::string kQuick = " -q --points 200 --horizons 0.5 --levels 2,3 --reference-levels 5"
                           " --reference-sequences 200 --reference-switches 1";

}  // namespace

TEST_CASE("report on a converted table: the sections that need no model, the others named",
          "[cli][report]") {
  TempDir dir;
  const std::string t = converted_table(dir);
  const auto r = run_command(cli() + " report " + t + " -o " + (dir / "rep").string() + kQuick);
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("skipped attainable sets: no [model] spec in the metadata and "
                                    "no --model NAME [--set key=value ...]"));
  CHECK_THAT(r.out, Catch::Contains("skipped interpolation and grid refinement: the metadata holds "
                                    "no build spec"));
  CHECK_THAT(r.out, Catch::Contains("skipped solver convergence: the metadata holds no residual "
                                    "history"));
  const json j = report_json(dir / "rep");
  CHECK(j["model"] == "");
  CHECK(j["attainable"]["rows"].empty());
  CHECK(j["skipped"].size() == 5);  // + the budget's AS-MPC decisions (no model to make a cloud)
  CHECK_THAT(r.out, Catch::Contains("skipped budget: AS-MPC decisions: the metadata holds no [model] spec"));
  CHECK(j["compression"]["situations"].size() == 1);  // the study needs no model
  CHECK(j["compression"]["situations"][0]["node_max"].get<double>() <=
        j["compression"]["situations"][0]["tolerance"].get<double>());
  CHECK(!j["value_slice"]["values"].empty());
  CHECK(j["value_slice"]["cloud_eps"].empty());
  const std::string md = slurp(dir / "rep/report.md");
  CHECK_THAT(md, Catch::Contains("No model known (none in the metadata, no --model)"));
  CHECK_THAT(md, !Catch::Contains("Model ,"));
  CHECK_THAT(md, Catch::Contains("| attainable sets | no [model] spec"));
}

TEST_CASE("report --model NAME --set key=value: the study's model and its bounds",
          "[cli][report]") {
  TempDir dir;
  const std::string t = converted_table(dir);
  const auto r = run_command(cli() + " report " + t + " -o " + (dir / "rep").string() + kQuick +
                             " --model unicycle --set vmax=2 --refine 1");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const json j = report_json(dir / "rep");
  CHECK(j["model"] == "unicycle");
  CHECK(j["attainable"]["parameters"] == "--model unicycle with --set vmax=2");
  const auto model = hjb::model_from_json(json{{"name", "unicycle"}, {"vmax", 2}}, "test");
  std::visit([&](const auto& m) {
    CHECK(j["attainable"]["speed_bound"].get<double>() == m.speed_bound());
    CHECK(j["attainable"]["lipschitz_bound"].get<double>() == m.lipschitz_bound());
  }, model);
  const auto defaults = hjb::model_from_json(json{{"name", "unicycle"}}, "test");
  std::visit([&](const auto& m) { CHECK(j["attainable"]["speed_bound"].get<double>() != m.speed_bound()); },
             defaults);
  CHECK(j["attainable"]["rows"].size() == 2);  // 1 horizon x 2 alphabets
  for (const auto& row : j["attainable"]["rows"])
    CHECK(row["hausdorff"].get<double>() <= row["bound"].get<double>());
  CHECK(!j["value_slice"]["cloud_eps"].empty());
  const std::string md = slurp(dir / "rep/report.md");
  CHECK_THAT(md, Catch::Contains("Model unicycle, 792 grid nodes"));
  CHECK_THAT(md, Catch::Contains("--refine < 2: no reference solve"));

  const auto bad = run_command(cli() + " report " + t + " -o " + (dir / "rep2").string() +
                               " -q --set vmax=2");
  CHECK(bad.exit_code == 3);
  CHECK_THAT(bad.out, Catch::Contains("--set needs a model: the metadata holds no [model] spec, "
                                      "give --model NAME"));
  const auto unknown = run_command(cli() + " report " + t + " -o " + (dir / "rep3").string() +
                                   " -q --model unicycle --set nope=1");
  CHECK(unknown.exit_code == 3);
  CHECK_THAT(unknown.out, Catch::Contains("nope"));
}

TEST_CASE("report and info on a compressed file show the file's own compression record",
          "[cli][report][info]") {
  TempDir dir;
  const std::string t = converted_table(dir), c = (dir / "c.hjt").string();
  REQUIRE(run_command(cli() + " compress " + t + " -o " + c + " --tol 1e-3 --relative --codec tiled")
              .exit_code == 0);
  const json meta = json::parse(formats::read_metadata_text(c));
  const json& rec = meta["compression"]["situations"][0];
  REQUIRE(rec["measured_max_error"].get<double>() > 0);

  const auto r = run_command(cli() + " report " + c + " -o " + (dir / "rep").string() + kQuick);
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const json j = report_json(dir / "rep");
  REQUIRE(j["compression"]["file_compression"].is_object());
  const json& f = j["compression"]["file_compression"]["situations"][0];
  CHECK(f["measured_max_error"] == rec["measured_max_error"]);
  CHECK(f["tolerance"] == rec["tolerance"]);
  CHECK(f["codec"] == "tiled");
  CHECK_THAT(slurp(dir / "rep/report.md"), Catch::Contains("This file's own compression"));

  const auto info = run_command(cli() + " info " + c, false);
  REQUIRE(info.exit_code == 0);
  char want[200];
  std::snprintf(want, sizeof want, "tolerance %.6g, measured max error %.6g",
                rec["tolerance"].get<double>(), rec["measured_max_error"].get<double>());
  CHECK_THAT(info.out, Catch::Contains("#0 {}  tiled, ") && Catch::Contains(want));
  const auto ij = run_command(cli() + " info " + c + " --json", false);
  REQUIRE(ij.exit_code == 0);
  const json s = json::parse(ij.out)["situations"][0]["storage"];
  CHECK(s["codec"] == "tiled");
  CHECK(s["measured_max_error"] == rec["measured_max_error"]);
  CHECK(s["tolerance"] == rec["tolerance"]);
  CHECK(s["raw_bytes"].get<double>() == 8.0 * 792);
  const auto raw = run_command(cli() + " info " + t, false);
  CHECK_THAT(raw.out, Catch::Contains("#0 {}  raw-f64, 6336 bytes (ratio 1.00), uncompressed"));
}

TEST_CASE("info, query and compress on a foreign array say to convert it", "[cli][errors]") {
  TempDir dir;
  const std::string t = converted_table(dir);
  for (const std::string ext : {"npy", "npz", "h5", "mat"}) {
    const std::string f = (dir / ("a." + ext)).string();
    REQUIRE(run_command(cli() + " convert " + t + " " + f).exit_code == 0);
    const std::string want =
        f + " is a ." + ext + " file: use hjtab convert " + f + " " + (dir / "a.hjt").string();
    for (const std::string cmd : {" info " + f, " query " + f + " --points 1,1,0",
                                  " compress " + f + " -o " + (dir / "o.hjt").string() + " --tol 1"}) {
      const auto r = run_command(cli() + cmd);
      INFO(cmd);
      CHECK(r.exit_code == 3);
      CHECK_THAT(r.out, Catch::Contains(want));
    }
  }
  // Named otherwise: convert reads the format from the extension, so rename first.
  std::filesystem::copy_file(dir / "a.h5", dir / "table.dat");
  const auto r = run_command(cli() + " info " + (dir / "table.dat").string());
  CHECK_THAT(r.out, Catch::Contains("table.dat is a .h5 file: rename it to " +
                                    (dir / "table.h5").string()));
}

TEST_CASE("spec errors say what to do", "[cli][errors]") {
  TempDir dir;
  std::filesystem::create_directory(dir / "specs");
  auto r = run_command(cli() + " build " + (dir / "specs").string() + " -o " +
                       (dir / "o.hjt").string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains((dir / "specs").string() +
                                    " is a directory, not a spec file: give the .toml file"));

  std::ofstream(dir / "ls.toml")
      << "[grid]\naxes = [{name = \"x\", lo = 0.0, hi = 1.0, n = 5},"
         " {name = \"y\", lo = 0.0, hi = 1.0, n = 5}]\n[levelset]\nmodel = \"air3d\"\n";
  r = run_command(cli() + " build " + (dir / "ls.toml").string() + " -o " + (dir / "o.hjt").string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("field 'model': found nothing") &&
                        Catch::Contains("no solver = \"levelset\" line?"));

  // The shipped example with its target moved off the 4 m x 10 m region: refused before solving.
  r = run_command(cli() + " build " + std::string(HJTAB_SOURCE_DIR) +
                  "/examples/unicycle_target.toml -o " + (dir / "o.hjt").string() +
                  " -q --set 'problem.target.center=[9.0, 9.0]' --set 'sweep[0].values=[9.0]'");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("target center (9, 9) lies outside the grid box [0,4]x[0,10]"));
  CHECK(!std::filesystem::exists(dir / "o.hjt.parts"));
  // Still accepted: a disk whose centre is off the box but which reaches into it.
  r = run_command(cli() + " build " + std::string(HJTAB_SOURCE_DIR) +
                  "/examples/unicycle_target.toml -o " + (dir / "o.hjt").string() +
                  " -q --threads 1 --set 'grid.axes[0].n=5' --set 'grid.axes[1].n=11'"
                  " --set 'grid.axes[2].n=8' --set 'problem.target.radius=0.5'"
                  " --set 'sweep[0].values=[4.25]'");
  INFO(r.out);
  CHECK(r.exit_code == 0);
}

TEST_CASE("build and compress refuse a directory output before any work", "[cli][errors]") {
  TempDir dir;
  const std::string t = converted_table(dir);
  std::filesystem::create_directory(dir / "out");
  const std::string out = (dir / "out").string();
  auto r = run_command(cli() + " build " + std::string(HJTAB_SOURCE_DIR) +
                       "/examples/unicycle_target.toml -o " + out);
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Catch::Contains(out + ": is a directory; give a file name"));
  CHECK(!std::filesystem::exists(out + ".parts"));
  r = run_command(cli() + " compress " + t + " -o " + out + " --tol 1e-3");
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Catch::Contains(out + ": is a directory; give a file name"));
  CHECK_THAT(r.out, !Catch::Contains("situation codec"));  // no encoding table printed
}
