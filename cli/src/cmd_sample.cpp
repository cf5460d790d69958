// `hjtab sample -o OUT.hjt`: a closed-form table (minimum time to a disk for x' = u, |u| <= v),
// one situation per speed, so every tool can be tried before any solver runs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hjt.hpp"

namespace hjtab::cli {
namespace {

struct SampleArgs {
  std::string out;
  std::vector<double> target{2.0, 8.0};
  double radius = 0.3;
  std::vector<double> speeds{0.5, 1.0, 1.5};
  std::vector<std::size_t> n{81, 201};
  bool float32 = false;
};

void write_sample(const SampleArgs& a) {
  formats::check_output_path(a.out);
  if (a.target.size() != 2) throw Error(ErrorCode::kInvalidArgument, "--target needs 2 numbers (x,y)");
  if (a.n.size() != 2) throw Error(ErrorCode::kInvalidArgument, "--n needs 2 node counts (nx,ny)");
  if (!(a.radius >= 0)) throw Error(ErrorCode::kInvalidArgument, "--radius must be >= 0");
  for (double v : a.speeds)
    if (!(v > 0)) throw Error(ErrorCode::kInvalidArgument, "--speeds: every speed must be > 0");
  // The seed paper's 4 m x 10 m region.
  Grid grid({{"x", 0.0, 4.0, a.n[0], false, "m"}, {"y", 0.0, 10.0, a.n[1], false, "m"}});
  TableSet set(grid, {"speed"});
  set.outside_slope = 1.0 / *std::min_element(a.speeds.begin(), a.speeds.end());
  set.metadata_json = nlohmann::json{{"model", "integrator2d"}, {"problem", "minimum_time"},
                                     {"solution", "closed form T = max(|p - c| - r, 0) / speed"},
                                     {"target", {{"center", a.target}, {"radius", a.radius}}}}.dump();
  std::vector<double> x(2);
  for (double speed : a.speeds) {
    std::vector<double> v(grid.size());
    for (std::size_t i = 0; i < grid.size(); ++i) {
      grid.node_coordinates(i, x);
      v[i] = std::max(std::hypot(x[0] - a.target[0], x[1] - a.target[1]) - a.radius, 0.0) / speed;
    }
    set.add({speed}, Table(grid, std::move(v), nlohmann::json{{"units", "s"}}.dump()));
  }
  formats::write_hjt(a.out, set, {a.float32 ? formats::ValueType::kFloat32 : formats::ValueType::kFloat64, command_line()});
  std::printf("wrote %s: %zu situations on a %zux%zu grid\n", a.out.c_str(), set.size(), a.n[0], a.n[1]);
}

}  // namespace

namespace {
void register_sample(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("sample", "Write a closed-form sample table (minimum time to a disk, one situation per speed)");
  auto a = std::make_shared<SampleArgs>();
  cmd->add_option("-o,--output", a->out, "output .hjt file")->required();
  cmd->add_option("--target", a->target, "target centre x,y [m]")->delimiter(',')->expected(2);
  cmd->add_option("--radius", a->radius, "target radius [m]");
  cmd->add_option("--speeds", a->speeds, "vehicle speeds [m/s], one situation each")->delimiter(',');
  cmd->add_option("--n", a->n, "nodes along x,y")->delimiter(',')->expected(2);
  cmd->add_flag("--float32", a->float32, "store float32 values");
  cmd->callback([&action, a] { action = [a] { write_sample(*a); }; });
}

const CommandRegistrar registrar{"sample", register_sample};
}  // namespace

}  // namespace hjtab::cli
