// `hjtab build --decompose` in one process (no mpirun): the slab drivers with the periodic halo
// wrapping onto the rank itself give the one-process values; policy iteration is refused.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hjtab/formats/hjt.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;

TEST_CASE("build --decompose without MPI equals the plain build", "[cli][build][decompose]") {
  TempDir dir;
  const auto spec = (dir / "s.toml").string();
  std::ofstream(spec) << R"(
[model]
name = "integrator2d"
vmax = 1.0
current = [0.2, 0.0]
[grid]
axes = [ { name = "x", lo = -1.0, hi = 1.0, n = 16, periodic = true }, { name = "y", lo = -1.0, hi = 1.0, n = 15 } ]
[problem]
kind = "minimum_time"
target = { center = [0.9, 0.0], radius = 0.3 }
[solver_options]
scheme = "value_iteration"
sweeps = "jacobi"   # --decompose reproduces Jacobi sweeps only
controls = [2, 16]
tolerance = 1e-9
)";
  const auto a = (dir / "a.hjt").string(), b = (dir / "b.hjt").string();
  auto r = run_command(cli() + " build -q " + spec + " -o " + a);
  REQUIRE(r.exit_code == 0);
  r = run_command(cli() + " build " + spec + " -o " + b + " --decompose");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("1 ranks"));
  const TableSet x = formats::read_hjt(a), y = formats::read_hjt(b);
  double d = 0.0;
  for (std::size_t i = 0; i < x.table(0).values.size(); ++i)
    d = std::max(d, std::abs(x.table(0).values[i] - y.table(0).values[i]));
  CHECK(d <= 1e-12);
  CHECK(nlohmann::json::parse(y.metadata_json).at("distribution") == "decompose");
  // Across the seam x = -1 ~ +1 the target (centre 0.9, radius 0.3) is 0 away from x = -1 and
  // 0.6 away from x = 0: the periodic wrap must make x = -1 the quicker start.
  CHECK(y.table(0)(std::vector<double>{-1.0, 0.0}) < 0.05);
  CHECK(y.table(0)(std::vector<double>{0.0, 0.0}) > 0.3);
  r = run_command(cli() + " build " + spec + " -o " + b + " --decompose --set "
                  "solver_options.scheme=policy_iteration");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("policy iteration"));
}
