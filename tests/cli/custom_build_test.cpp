// `hjtab build` of a custom model (examples/dubins_custom.toml): the same table as the built-in
// Dubins car on the same grid and time step, its parameters settable, the model cache used.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hjtab/formats/hjt.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;

namespace {

// The example with its [model] table replaced by the built-in Dubins car's.
std::string builtin_dubins(const std::string& example) {
  const auto begin = example.find("\n[model]") + 1, end = example.find("\n[grid]") + 1;
  return example.substr(0, begin) + "[model]\nname = \"dubins\"\nv = 1.0\nwmax = 1.0\n\n" +
         example.substr(end);
}

}  // namespace

TEST_CASE("build: the custom Dubins example gives the built-in's table", "[cli][build][custom]") {
  TempDir dir;
  const std::string example = std::string(HJTAB_SOURCE_DIR) + "/examples/dubins_custom.toml";
  std::ifstream in(example);
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  std::ofstream(dir / "builtin.toml") << builtin_dubins(text);
  const std::string env = "HJTAB_MODEL_CACHE=" + (dir / "cache").string() + " ";
  const std::string dt = " --set solver_options.dt=0.05";
  auto r = run_command(env + cli() + " build " + example + dt + " -o " + (dir / "c.hjt").string());
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  r = run_command(cli() + " build " + (dir / "builtin.toml").string() + dt + " -o " +
                  (dir / "b.hjt").string());
  REQUIRE(r.exit_code == 0);
  const TableSet c = formats::read_hjt(dir / "c.hjt"), b = formats::read_hjt(dir / "b.hjt");
  REQUIRE(c.grid().size() == b.grid().size());
  double diff = 0.0;
  for (std::size_t i = 0; i < c.grid().size(); ++i)
    diff = std::max(diff, std::abs(c.table(0).values[i] - b.table(0).values[i]));
  WARN("hjtab build, custom vs built-in dubins: max |T difference| = " << diff);
  CHECK(diff <= 1e-12);
  const auto meta = nlohmann::json::parse(c.table(0).metadata_json);
  CHECK(meta["model"] == "custom");
  CHECK(meta["custom_model"]["spec"]["parameters"]["V"] == 1.0);
  CHECK(meta["custom_model"]["spec"]["se2"][2] == "psi");
  std::size_t cached = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "cache"))
    cached += e.path().extension() == ".so";
  CHECK(cached == 1);
  // A parameter set on the command line reaches the compiled model (no recompile: p is data).
  r = run_command(env + cli() + " build " + example + dt + " --set model.parameters.V=0.5 -o " +
                  (dir / "c2.hjt").string());
  REQUIRE(r.exit_code == 0);
  r = run_command(cli() + " build " + (dir / "builtin.toml").string() + dt +
                  " --set model.v=0.5 -o " + (dir / "b2.hjt").string());
  REQUIRE(r.exit_code == 0);
  const TableSet c2 = formats::read_hjt(dir / "c2.hjt"), b2 = formats::read_hjt(dir / "b2.hjt");
  diff = 0.0;
  for (std::size_t i = 0; i < c2.grid().size(); ++i)
    diff = std::max(diff, std::abs(c2.table(0).values[i] - b2.table(0).values[i]));
  CHECK(diff <= 1e-12);
  cached = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "cache"))
    cached += e.path().extension() == ".so";
  CHECK(cached == 1);
}

TEST_CASE("build: a custom model's bad dynamics fail with the field and a caret",
          "[cli][build][custom]") {
  TempDir dir;
  const std::string example = std::string(HJTAB_SOURCE_DIR) + "/examples/dubins_custom.toml";
  const auto r = run_command(cli() + " build " + example +
                             " --set 'model.dynamics.psi=\"omega +\"' -o " +
                             (dir / "c.hjt").string());
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.out, Catch::Contains("dubins_custom.toml: field 'model.dynamics.psi': syntax error "
                                    "at column 8: expected a number, a name or '(', found the "
                                    "end of the text\n  omega +\n         ^"));
  CHECK_FALSE(std::filesystem::exists(dir / "c.hjt"));
}
