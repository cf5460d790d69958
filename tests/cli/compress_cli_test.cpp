// `hjtab compress` end to end: every situation encoded within its bound, the measured error in
// the metadata, queries on the output within eps of the raw table, clear errors.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hjtab/hjtab.h"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab::test;

namespace {
std::vector<double> query(const std::string& file, const std::string& points, int situation) {
  const auto r = run_command(cli() + " query " + file + " --points " + points + " --situation " + std::to_string(situation), false);
  REQUIRE(r.exit_code == 0);
  std::istringstream in(r.out);
  return {std::istream_iterator<double>(in), {}};
}

// The file's METADATA JSON, read through the runtime (not searched for in the bytes: a
// compressed payload may hold any byte pattern).
nlohmann::json metadata_of(const std::string& file) {
  hjt_status st = HJT_OK;
  hjt_table* t = hjt_open(file.c_str(), &st);
  REQUIRE(t != nullptr);
  std::size_t length = 0;
  const char* text = hjt_metadata(t, &length);
  const std::string json(text ? text : "", text ? length : 0);
  hjt_close(t);
  return nlohmann::json::parse(json);
}
}  // namespace

TEST_CASE("compress: every situation within its bound, recorded in the metadata", "[cli][compress]") {
  TempDir dir;
  const auto raw = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + raw + " --speeds 0.5,2").exit_code == 0);
  const std::string codec = GENERATE("tiled", "blockq", "auto");
  const auto out = (dir / ("c-" + codec + ".hjt")).string();
  auto r = run_command(cli() + " compress " + raw + " -o " + out + " --tol 1e-3 --relative --codec " + codec, false);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("ratio") && Catch::Contains("max_error") && Catch::Contains("total:"));

  r = run_command(cli() + " info " + out + " --json", false);
  REQUIRE(r.exit_code == 0);
  REQUIRE(run_command("test -s " + out).exit_code == 0);
  std::ifstream f(out, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(f), {}};
  const auto at = bytes.find("\"compression\"");
  REQUIRE(at != std::string::npos);
  // Both situations: the same points queried raw and compressed differ by at most eps = 1e-3 range.
  std::ofstream(dir / "p.csv") << "0.1,0.2\n1.03,4.567\n3.9,9.9\n2,8\n0.77,6.1\n";
  for (int s = 0; s < 2; ++s) {
    const double speed = s == 0 ? 0.5 : 2.0;
    const double range = (std::hypot(2.0, 8.0) - 0.3) / speed;  // the far corner (0, 0)
    const auto a = query(raw, (dir / "p.csv").string(), s), b = query(out, (dir / "p.csv").string(), s);
    REQUIRE(a.size() == 5);
    REQUIRE(b.size() == 5);
    for (std::size_t i = 0; i < a.size(); ++i) CHECK(std::fabs(a[i] - b[i]) <= 1e-3 * range * 1.0000001);
  }
}

TEST_CASE("compress: measured errors and tolerances are in the metadata", "[cli][compress]") {
  TempDir dir;
  const auto raw = (dir / "s.hjt").string(), out = (dir / "c.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + raw + " --speeds 1").exit_code == 0);
  REQUIRE(run_command(cli() + " compress " + raw + " -o " + out + " --tol 0.002 --codec tiled").exit_code == 0);
  const auto meta = metadata_of(out);
  const auto& c = meta["compression"]["situations"][0];
  CHECK(c["codec"] == "tiled");
  CHECK(c["tolerance"].get<double>() == 0.002);
  CHECK(c["measured_max_error"].get<double>() <= 0.002);
  CHECK(c["measured_max_error"].get<double>() > 0.0);
  CHECK(c["parameters"]["tile"] == nlohmann::json::array({8, 8}));  // the default bricks, per axis
  CHECK(c["parameters"]["layout"] == "layered");
  REQUIRE(run_command(cli() + " compress " + raw + " -o " + out + " --tol 0.002 --codec tiled --tile 8,16").exit_code == 0);
  const auto meta2 = metadata_of(out);
  CHECK(meta2["compression"]["situations"][0]["parameters"]["tile"] == nlohmann::json::array({8, 16}));
}

TEST_CASE("compress: bad arguments are one clear line", "[cli][compress]") {
  TempDir dir;
  const auto raw = (dir / "s.hjt").string();
  REQUIRE(run_command(cli() + " sample -o " + raw + " --speeds 1").exit_code == 0);
  auto r = run_command(cli() + " compress " + raw + " -o " + (dir / "c.hjt").string() + " --tol 1e-3 --codec nope");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Catch::Contains("unknown codec 'nope'"));
  r = run_command(cli() + " compress " + raw + " -o " + (dir / "c.hjt").string() + " --codec tiled");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Catch::Contains("--tol must be > 0"));
  CHECK(run_command("test -e " + (dir / "c.hjt").string()).exit_code != 0);
}
