// hjtab::pipeline without the CLI: plan -> solve situation -> store part -> assemble, a resume
// after a removed part (in memory and streamed from the parts), and what a resume refuses.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/pipeline/build.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;
namespace fs = std::filesystem;

namespace {

// Minimum time to a disk for x' = u, |u| <= vmax, two speeds.
const char* kSpec = R"(
title = "disk"
[model]
name = "integrator2d"
vmax = 1.0
[grid]
axes = [ { name = "x", lo = -1.0, hi = 1.0, n = 21 }, { name = "y", lo = -1.0, hi = 1.0, n = 21 } ]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.25 }
[solver_options]
controls = [2, 24]
tolerance = 1e-8
[[sweep]]
key = "model.vmax"
name = "speed"
values = [0.5, 2.0]
)";

hjb::BuildPlan plan_of(const TempDir& dir, const std::vector<std::string>& overrides = {}) {
  const std::string spec = (dir / "s.toml").string();
  std::ofstream(spec) << kSpec;
  return pipeline::plan_file(spec, overrides, 0);
}

pipeline::BuildOptions options_of(const TempDir& dir, bool resume) {
  return {dir / "out.hjt", resume, false, 1, "pipeline_test"};
}

std::string spec_hash(const Table& t) {
  return nlohmann::json::parse(t.metadata_json).value("spec_hash", std::string());
}

}  // namespace

TEST_CASE("pipeline: plan, solve, store, assemble, then resume after a removed part", "[pipeline]") {
  TempDir dir;
  const hjb::BuildPlan plan = plan_of(dir);
  REQUIRE(plan.situations.size() == 2);
  std::vector<Table> solved;
  {
    pipeline::Build build(plan, options_of(dir, false));
    std::vector<Table> tables;
    CHECK(build.checkpointed(&tables) == std::vector<bool>{false, false});
    REQUIRE(fs::is_directory(build.parts_dir()));
    for (std::size_t k = 0; k < 2; ++k) {
      tables[k] = build.solve(k);
      CHECK(spec_hash(tables[k]) == std::to_string(plan.situations[k].hash));
      build.store(k, tables[k]);
      REQUIRE(fs::exists(build.part_path(k)));
      CHECK(formats::read_hjt(build.part_path(k)).table(0).values == tables[k].values);
    }
    solved = tables;
    build.write(build.assemble(std::move(tables)));
    CHECK(!fs::exists(build.parts_dir()));  // the checkpoints go once the output is in place
    CHECK(build.summary(0) == "wrote " + (dir / "out.hjt").string() +
                                  ": 2 situations (0 resumed) on 441 nodes");
  }
  const TableSet full = formats::read_hjt(dir / "out.hjt");
  REQUIRE(full.size() == 2);
  CHECK(full.parameter_names() == std::vector<std::string>{"speed"});
  // The faster vehicle reaches the disk sooner: the two situations are not the same table.
  CHECK(full.table(1).values[0] < full.table(0).values[0]);
  for (std::size_t k = 0; k < 2; ++k) CHECK(full.table(k).values == solved[k].values);

  // An interrupted run: both parts stored, then the second one lost.
  {
    pipeline::Build build(plan, options_of(dir, false));
    build.checkpointed();
    for (std::size_t k = 0; k < 2; ++k) build.store(k, solved[k]);
    fs::remove(build.part_path(1));
  }
  SECTION("resumed in memory: the kept part is read whole, the removed one solved again") {
    pipeline::Build build(plan, options_of(dir, true));
    std::vector<Table> tables;
    REQUIRE(build.checkpointed(&tables) == std::vector<bool>{true, false});
    CHECK(tables[0].values == solved[0].values);
    tables[1] = build.solve(1);
    build.store(1, tables[1]);
    build.write(build.assemble(std::move(tables)));
  }
  SECTION("resumed from the parts: heads only, then streamed by slabs (one process)") {
    pipeline::Build build(plan, options_of(dir, true));
    REQUIRE(build.checkpointed() == std::vector<bool>{true, false});
    build.store(1, build.solve(1));
    hjb::SerialSlabComm one;
    build.assemble_from_parts(one, formats::open_atomic_slab_file, 0, plan.grid.size(), "{}");
    CHECK(!fs::exists(build.parts_dir()));
  }
  const TableSet resumed = formats::read_hjt(dir / "out.hjt");
  REQUIRE(resumed.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) CHECK(resumed.table(k).values == full.table(k).values);
  CHECK(resumed.outside_slope == full.outside_slope);
}

TEST_CASE("pipeline: a resume refuses parts of another spec and damaged values", "[pipeline]") {
  TempDir dir;
  const hjb::BuildPlan plan = plan_of(dir);
  {
    pipeline::Build build(plan, options_of(dir, false));
    build.checkpointed();
    for (std::size_t k = 0; k < 2; ++k) build.store(k, build.solve(k));
  }
  // Another tolerance: another spec hash, so no part matches.
  const hjb::BuildPlan other = plan_of(dir, {"solver_options.tolerance=1e-7"});
  CHECK(pipeline::Build(other, options_of(dir, true)).checkpointed() ==
        std::vector<bool>{false, false});
  pipeline::Build build(plan, options_of(dir, true));
  // One flipped value byte: the head still matches, a whole read does not.
  const fs::path part = build.part_path(0);
  std::vector<unsigned char> bytes = read_bytes(part);
  bytes[bytes.size() - 100] ^= 0x40;
  write_bytes(part, bytes);
  std::vector<Table> tables;
  CHECK(build.checkpointed(&tables) == std::vector<bool>{false, true});
  REQUIRE(build.checkpointed() == std::vector<bool>{true, true});
  // Streamed from the parts, the checksum is checked on the way: nothing is written.
  hjb::SerialSlabComm one;
  try {
    build.assemble_from_parts(one, formats::open_atomic_slab_file, 0, plan.grid.size(), "{}");
    FAIL("a damaged part was assembled");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::kFormat);
    CHECK_THAT(e.what(), Catch::Contains("delete it and run again"));
  }
  CHECK(!fs::exists(dir / "out.hjt"));
  CHECK(fs::exists(part));  // the checkpoints stay for the next run
}

TEST_CASE("pipeline: a build that stored nothing leaves no parts folder", "[pipeline]") {
  TempDir dir;
  const hjb::BuildPlan plan = plan_of(dir);
  fs::path parts;
  {
    pipeline::Build build(plan, options_of(dir, false));
    build.checkpointed();
    parts = build.parts_dir();
    REQUIRE(fs::is_directory(parts));
  }
  CHECK(!fs::exists(parts));
  // Without an output (Python): no folder at all, the set assembled in memory.
  pipeline::Build memory(plan, {{}, false, false, 1, {}});
  CHECK(memory.checkpointed() == std::vector<bool>{false, false});
  std::vector<Table> tables{memory.solve(0), memory.solve(1)};
  const TableSet set = memory.assemble(std::move(tables), R"({"probe": 7})");
  const auto meta = nlohmann::json::parse(set.metadata_json);
  CHECK(meta.at("situations") == 2);
  CHECK(meta.at("threads") == 1);
  CHECK(meta.at("probe") == 7);
}
