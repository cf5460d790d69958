// `hjtab compress` end to end: every situation encoded within its bound, the measured error in
// the metadata, queries on the output within eps of the raw table, clear errors.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hjtab/formats/hjt.hpp"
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
// (A compressed file's METADATA is a zstd frame: formats::metadata_text decompresses it.)
nlohmann::json metadata_of(const std::string& file) {
  return nlohmann::json::parse(hjtab::formats::read_metadata_text(file));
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
  REQUIRE(metadata_of(out).contains("compression"));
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
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("unknown codec 'nope'"));
  r = run_command(cli() + " compress " + raw + " -o " + (dir / "c.hjt").string() + " --codec tiled");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("--tol must be > 0"));
  CHECK(run_command("test -e " + (dir / "c.hjt").string()).exit_code != 0);
}

TEST_CASE("numpy -> .hjt -> compress (each codec) -> decompress -> numpy within the bound",
          "[cli][compress][decompress]") {
  TempDir dir;
  const std::string d = dir.path().string(), py = "/usr/bin/python3 -c ";
  // A smooth 33 x 29 x 16 table with a periodic angle, as a numpy user has it.
  REQUIRE(run_command(py + "\"import numpy as np; x=np.linspace(-1,1,33); y=np.linspace(0,2,29); "
                           "t=np.arange(16)*2*np.pi/16; X,Y,T=np.meshgrid(x,y,t,indexing='ij'); "
                           "np.save('" + d + "/a.npy', np.hypot(X,Y-1)+0.2*np.cos(T)*X)\"")
              .exit_code == 0);
  auto r = run_command(cli() + " convert " + d + "/a.npy " + d +
                       "/a.hjt --grid 'x:-1:1:33,y:0:2:29,th:0:6.283185307179586:16' --periodic th");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const double tol = 1e-4;
  for (const char* codec : {"tiled", "blockq", "tt", "zfp", "lossless"}) {
    INFO(codec);
    const std::string c = d + "/c-" + codec + ".hjt", back = d + "/d-" + codec + ".npy",
                      via_convert = d + "/e-" + codec + ".npz";
    r = run_command(cli() + " compress " + d + "/a.hjt -o " + c + " --tol 1e-4 --codec " + codec);
    INFO(r.out);
    REQUIRE(r.exit_code == 0);
    r = run_command(cli() + " decompress " + c + " " + back);
    INFO(r.out);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains(std::string("situation 0: ") + codec + ", tolerance"));
    // convert reads every codec too, and gives the same decoded values
    r = run_command(cli() + " convert " + c + " " + via_convert);
    INFO(r.out);
    REQUIRE(r.exit_code == 0);
    r = run_command(py + "\"import numpy as np; a=np.load('" + d + "/a.npy'); b=np.load('" + back +
                    "'); e=np.load('" + via_convert + "')['value_0']; "
                    "print(b.shape == a.shape, np.array_equal(b, e), repr(float(np.abs(a-b).max())))\"");
    INFO(r.out);
    REQUIRE(r.exit_code == 0);
    std::istringstream in(r.out);
    std::string same_shape, same_values;
    double err = -1;
    in >> same_shape >> same_values >> err;
    CHECK(same_shape == "True");
    CHECK(same_values == "True");
    if (std::string(codec) == "lossless")
      CHECK(err == 0.0);
    else
      CHECK((err >= 0 && err <= tol));
    // The raw table's metadata keeps the record of the codec the values went through.
    const auto side = nlohmann::json::parse(std::ifstream(back + ".json"));
    CHECK(side["metadata"]["decompressed_from"]["situations"][0]["codec"] == codec);
    CHECK(side["axes"][2]["periodic"] == true);
  }
  r = run_command(cli() + " decompress " + d + "/a.npy " + d + "/x.npz");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("decompress reads a .hjt") && Catch::Contains("hjtab convert"));
}
