// `hjtab report`'s error budget (section 5): the solve-error estimate equals Richardson's recomputed
// from tables `hjtab build` solved on the coarser grids, and the other columns are the numbers
// of the sections that measured them (report_cmd_test recomputes those) and of the file's record.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hjtab/formats/hjt.hpp"
#include "richardson.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;
using nlohmann::json;

TEST_CASE("report: the error budget's numbers equal an independent recomputation", "[cli][report][budget]") {
  TempDir dir;
  const std::string h = build_unicycle(dir, 9, 21, 12), h2 = build_unicycle(dir, 5, 11, 6), h4 = build_unicycle(dir, 3, 6, 3);
  const std::string c = (dir / "c.hjt").string(), out = (dir / "rep").string();
  REQUIRE(run_command(cli() + " compress " + h + " -o " + c + " --tol auto").exit_code == 0);
  const auto r = run_command(cli() + " report " + c + " -o " + out +
                             " -q --horizons 0.5,1 --levels 2,3,5 --reference-levels 9 --reference-sequences 1500"
                             " --reference-switches 2 --points 400 --max-refined-nodes 20000");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(dir / "rep" / "report.json");
  const json rep = json::parse(in);
  const json& b = rep["budget"]["situations"];
  // The report reads the decoded values: the estimate is recomputed from those.
  const hjtab::TableSet dec = hjtab::formats::read_hjt(c), s2 = hjtab::formats::read_hjt(h2), s4 = hjtab::formats::read_hjt(h4);
  const json file = json::parse(hjtab::formats::read_metadata_text(c))["compression"]["situations"];
  REQUIRE(b.size() == dec.size());
  for (std::size_t k = 0; k < dec.size(); ++k) {
    const Richardson rich = richardson(dec.table(k), s2.table(k), s4.table(k));
    CHECK(b[k]["solve"]["estimate"].get<double>() == Approx(rich.estimate).epsilon(1e-12));
    CHECK(b[k]["solve"]["order"].get<double>() == Approx(rich.order).epsilon(1e-12));
    CHECK(b[k]["compression_file"]["tolerance"] == file[k]["tolerance"]);
    CHECK(b[k]["compression_file"]["measured_max_error"] == file[k]["measured_max_error"]);
    CHECK(b[k]["compression_file"]["tol_argument"] == "auto");
    CHECK(b[k]["compression_study"]["node_max"] == rep["compression"]["situations"][k]["node_max"]);
  }
  // The interpolation study ran for situation 0 only (--refine-situations 1), the attainable set
  // for situation 0's parameters: the longest horizon, the largest alphabet.
  CHECK(b[0]["interpolation"]["multilinear_max"] == rep["interpolation"]["situations"][0]["multilinear"]["max"]);
  CHECK(b[0]["interpolation"]["simplex_max"] == rep["interpolation"]["situations"][0]["simplex"]["max"]);
  CHECK(b[1]["interpolation"].is_null());
  const json& last = rep["attainable"]["rows"].back();
  CHECK(last["horizon"].get<double>() == 1.0);
  CHECK(last["alphabet_size"] == b[0]["attainable"]["alphabet_size"]);
  CHECK(b[0]["attainable"]["hausdorff"] == last["hausdorff"]);
  CHECK(b[0]["attainable"]["bound"] == last["bound"]);
  CHECK(b[0]["attainable"]["hausdorff"].get<double>() <= b[0]["attainable"]["bound"].get<double>());
  CHECK(b[1]["attainable"].is_null());
  std::ifstream md(dir / "rep" / "report.md");
  const std::string text{std::istreambuf_iterator<char>(md), std::istreambuf_iterator<char>()};
  CHECK_THAT(text, Catch::Contains("## 5. Error budget") && Catch::Contains("solve error (est.)"));
}
