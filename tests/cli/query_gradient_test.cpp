// `hjtab query --gradient --control` against closed forms: the expanding circle's level-set
// value (gradient = the radial unit vector), Dubins minimum time along a ray to the target (both
// solvers): dT/dx = 1/v, dT/dy = dT/dpsi = 0, and the turn towards the target off the ray.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "dubins_tables.hpp"
#include "hjb/levelset_test_models.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/levelset/solver.hpp"

using namespace hjtab;
using namespace hjtab::test;

namespace {

std::vector<std::vector<double>> csv_rows(const std::string& text, std::string* header) {
  std::vector<std::vector<double>> rows;
  std::stringstream ss(text);
  std::string line;
  std::getline(ss, *header);
  while (std::getline(ss, line)) {
    std::vector<double> r;
    std::stringstream ls(line);
    std::string item;
    while (std::getline(ls, item, ',')) r.push_back(std::stod(item));
    rows.push_back(r);
  }
  return rows;
}

std::vector<std::vector<double>> query(const std::string& file, const std::string& points,
                                       const std::string& flags, std::string* header) {
  std::ofstream(file + ".points.csv") << points;
  const auto r =
      run_command(cli() + " query " + file + " --points " + file + ".points.csv " + flags, false);
  REQUIRE(r.exit_code == 0);
  return csv_rows(r.out, header);
}

}  // namespace

TEST_CASE("query --gradient: the expanding circle's gradient is the radial unit vector",
          "[cli][query]") {
  // phi_t - |grad phi| = 0 from phi_0 = |x| - 0.5: phi(x, t) = |x| - 0.5 - t, grad = x / |x|.
  hjb::levelset::LevelSetProblem prob;
  prob.grid = Grid({Axis{"x", -2, 2, 81, false, ""}, Axis{"y", -2, 2, 81, false, ""}});
  std::vector<double> x(2);
  for (std::size_t f = 0; f < prob.grid.size(); ++f) {
    prob.grid.node_coordinates(f, x);
    prob.target.push_back(std::hypot(x[0], x[1]) - 0.5);
  }
  hjb::levelset::LevelSetOptions opt;
  opt.set = hjb::levelset::SetKind::kReachSet;
  opt.final_time = 0.4;
  opt.threads = 1;
  const auto res = hjb::levelset::solve_levelset(Expansion2D{}, prob, opt);
  TempDir dir;
  const auto file = (dir / "circle.hjt").string();
  formats::write_hjt(file, Table(prob.grid, res.values.back(), "{}"));

  std::string header;
  std::string pts;
  const double angles[] = {0.3, 1.1, 2.0, 3.0, 4.4, 5.5};
  for (double a : angles)
    for (double r : {1.0, 1.3}) {
      char b[64];
      std::snprintf(b, sizeof b, "%.12g,%.12g\n", r * std::cos(a), r * std::sin(a));
      pts += b;
    }
  const auto rows = query(file, pts, "--gradient", &header);
  CHECK(header == "value,dV/dx,dV/dy");
  REQUIRE(rows.size() == 12);
  double worst = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double a = angles[i / 2], r = i % 2 ? 1.3 : 1.0;
    CHECK(rows[i][0] == Approx(r - 0.5 - 0.4).margin(0.01));
    worst =
        std::max({worst, std::abs(rows[i][1] - std::cos(a)), std::abs(rows[i][2] - std::sin(a))});
  }
  std::printf("expanding circle: max |grad - x/|x|| = %.3g at 12 points\n", worst);
  CHECK(worst < 0.01);
  // On the box edge x = 2 the step outwards would leave the box: one-sided, still radial.
  const auto edge = query(file, "2,0\n", "--gradient", &header);
  CHECK(edge[0][1] == Approx(1.0).margin(0.03));
  CHECK(edge[0][2] == Approx(0.0).margin(1e-9));
  // Its metadata names no model: --control says why.
  const auto r =
      run_command(cli() + " query " + file + " --points " + file + ".points.csv --control");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("no [model] or [levelset] spec"));
}

TEST_CASE("query --gradient --control on Dubins minimum-time tables of both solvers",
          "[cli][query]") {
  TempDir dir;
  for (const bool sl : {true, false}) {
    INFO((sl ? "semi-Lagrangian" : "level set"));
    const auto file = build_table(dir, sl ? "sl" : "ls", sl ? kDubinsSl : kDubinsLevelSet);
    REQUIRE(!file.empty());
    std::string header;
    // Heading pi: the seam of the SL table's [-pi, pi) axis, the middle of the level set's.
    const auto ray =
        query(file, "0.8,0,3.141592653589793\n1.2,0,3.141592653589793\n1.6,0,3.141592653589793\n",
              "--gradient --control", &header);
    CHECK(header == "value,dV/dx,dV/dy,dV/dpsi,u_omega");
    REQUIRE(ray.size() == 3);
    for (const auto& row : ray) {
      std::printf("%s ray: V %.4f grad (%.4f, %.4f, %.4f)\n", sl ? "SL" : "LS", row[0], row[1],
                  row[2], row[3]);
      CHECK(row[1] == Approx(1.0).margin(0.05));  // dT/dx = 1 / v
      CHECK(row[2] == Approx(0.0).margin(1e-6));  // symmetric about the ray
      CHECK(row[3] == Approx(0.0).margin(0.05));  // heading at the target: a minimum over psi
    }
    // Heading north-west at (1.5, 0): the target disk lies outside both turning circles and 45
    // degrees to the left, so the car turns left; heading south-west (mirrored): right.
    const auto off =
        query(file, "1.5,0,2.356194490192345\n1.5,0,3.9269908169872414\n", "--control", &header);
    CHECK(header == "value,u_omega");
    REQUIRE(off.size() == 2);
    CHECK(off[0][1] == 1.0);
    CHECK(off[1][1] == -1.0);
  }
}

TEST_CASE("query --control on a game: air3D's control and disturbance from the gradient",
          "[cli][query]") {
  TempDir dir;
  const char* spec = R"(solver = "levelset"
[grid]
axes = [
  { name = "x", lo = -6.0, hi = 20.0, n = 31 },
  { name = "y", lo = -10.0, hi = 10.0, n = 25 },
  { name = "psi", lo = 0.0, hi = 6.283185307179586, n = 24, periodic = true },
]
[levelset]
model = "air3d"
final_time = 1.0
target = { shape = "cylinder", center = [0.0, 0.0, 0.0], radius = 5.0, ignore = ["psi"] }
)";
  const auto file = build_table(dir, "air3d", spec);
  REQUIRE(!file.empty());
  std::string header;
  const auto rows = query(file, "8,2,3\n7,-3,1\n", "--gradient --control", &header);
  CHECK(header == "value,dV/dx,dV/dy,dV/dpsi,u_b,d_a");
  REQUIRE(rows.size() == 2);
  const double xs[2][2] = {{8, 2}, {7, -3}};
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& r = rows[i];
    // Control minimises p . f: b = -b_max sgn(p_psi); the evader's a maximises a sigma with
    // sigma = p_x y - p_y x - p_psi (air3D.m's Hamiltonian), a_max = b_max = 1.
    const double sigma = r[1] * xs[i][1] - r[2] * xs[i][0] - r[3];
    CHECK(r[4] == (r[3] > 0 ? -1.0 : 1.0));
    CHECK(r[5] == (sigma > 0 ? 1.0 : -1.0));
  }
}
