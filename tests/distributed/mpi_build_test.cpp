// `mpiexec -n N hjtab build`: situations over ranks (rank 0 solving too) give a one-process
// build's sections byte for byte, a failing situation is reported and --resume finishes it, and
// --decompose (each rank writing its slabs with MPI-IO) gives the one-process file's sections.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;

namespace {

// x' = vmax u + current on a box periodic in x; the target sits next to the seam at x = 1.
const char* kSlSpec = R"(
[model]
name = "integrator3d"
vmax = 1.0
current = [0.3, 0.1, 0.0]
[grid]
axes = [ { name = "x", lo = -1.0, hi = 1.0, n = 12, periodic = true },
         { name = "y", lo = -1.0, hi = 1.0, n = 9 }, { name = "z", lo = -1.0, hi = 1.0, n = 9 } ]
[problem]
kind = "minimum_time"
target = { center = [0.8, 0.0, 0.0], radius = 0.4 }
[solver_options]
scheme = "value_iteration"
sweeps = "jacobi"   # --decompose reproduces Jacobi sweeps only
controls = [2, 6, 3]
tolerance = 1e-8
[[sweep]]
key = "model.vmax"
name = "speed"
values = [0.8, 1.0, 1.2, 1.5, 2.0]
)";

// A Dubins car: the first axis (x) is not periodic, the heading (last) is.
const char* kDubinsSpec = R"(
[model]
name = "dubins"
v = 1.0
wmax = 1.5
[grid]
axes = [ { name = "x", lo = -2.0, hi = 2.0, n = 12 }, { name = "y", lo = -2.0, hi = 2.0, n = 11 },
         { name = "psi", lo = 0.0, hi = 6.283185307179586, n = 12, periodic = true } ]
[problem]
kind = "minimum_time"
target = { center = [0.5, 0.0], radius = 0.5 }
out_of_domain = "exit_cost"
[solver_options]
scheme = "value_iteration"
sweeps = "jacobi"   # --decompose reproduces Jacobi sweeps only
controls = [5]
tolerance = 1e-8
)";

// air3D with a periodic first axis (x wraps), WENO5 and RK3: the 3-slab halo crosses ranks.
const char* kLevelSetSpec = R"(
solver = "levelset"
[grid]
axes = [ { name = "x", lo = -6.0, hi = 6.0, n = 15, periodic = true },
         { name = "y", lo = -6.0, hi = 6.0, n = 12 },
         { name = "psi", lo = 0.0, hi = 6.283185307179586, n = 10, periodic = true } ]
[levelset]
model = "air3d"
scheme = "weno5"
integrator = "rk3"
dissipation = "local"
final_time = 0.5
target = { shape = "cylinder", center = [1.0, 0.0, 0.0], radius = 2.0, ignore = ["psi"] }
)";

std::string write_spec(const TempDir& dir, const std::string& text, const std::string& name) {
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string mpi(int ranks) {
  return std::string(HJTAB_MPIEXEC) + " -n " + std::to_string(ranks) +
         " --oversubscribe --allow-run-as-root -x OMP_NUM_THREADS=1 " + cli();
}

double max_difference(const TableSet& a, const TableSet& b) {
  REQUIRE(a.size() == b.size());
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    REQUIRE(a.parameters(k) == b.parameters(k));
    REQUIRE(a.table(k).values.size() == b.table(k).values.size());
    for (std::size_t i = 0; i < a.table(k).values.size(); ++i)
      d = std::max(d, std::abs(a.table(k).values[i] - b.table(k).values[i]));
  }
  return d;
}

// A .hjt file's bytes and its sections (entries as stored).
struct RawFile {
  std::string bytes;
  std::vector<hjt_section_entry> entries;
  std::string payload(std::size_t i) const {
    return bytes.substr(entries[i].offset, entries[i].length);
  }
};

RawFile read_raw(const std::string& path) {
  RawFile f;
  std::ifstream in(path, std::ios::binary);
  f.bytes.assign(std::istreambuf_iterator<char>(in), {});
  REQUIRE(f.bytes.size() >= sizeof(hjt_file_header));
  hjt_file_header h;
  std::memcpy(&h, f.bytes.data(), sizeof h);
  REQUIRE(h.file_size == f.bytes.size());
  f.entries.resize(h.section_count);
  std::memcpy(f.entries.data(), f.bytes.data() + h.section_table_offset,
              f.entries.size() * sizeof(hjt_section_entry));
  return f;
}

// What differs between two builds of one spec however they ran: when, how (command, ranks,
// threads, distribution) and how long (times, rates).
void drop_run_details(nlohmann::json& j) {
  if (!j.is_object()) return;
  for (const char* key : {"created", "command", "ranks", "threads", "distribution",
                          "decomposition", "wall_seconds", "cpu_seconds", "node_steps_per_second"})
    j.erase(key);
  for (auto& [key, value] : j.items()) {
    drop_run_details(value);
    if (value.is_array())
      for (auto& e : value) drop_run_details(e);
  }
}

// Every section but METADATA byte for byte (payload and checksum), and the METADATA JSON equal
// once the run details are dropped: the whole-grid numbers (outside slope, Lipschitz constant,
// minimum, residuals) included.
void check_same_file(const std::string& a_path, const std::string& b_path) {
  const RawFile a = read_raw(a_path), b = read_raw(b_path);
  REQUIRE(a.entries.size() == b.entries.size());
  for (std::size_t i = 0; i < a.entries.size(); ++i) {
    INFO("section " << i << " of type " << a.entries[i].type);
    CHECK(a.entries[i].type == b.entries[i].type);
    CHECK(a.entries[i].codec == b.entries[i].codec);
    CHECK(a.entries[i].situation == b.entries[i].situation);
    if (a.entries[i].type == HJT_SECTION_METADATA) {
      auto ma = nlohmann::json::parse(a.payload(i)), mb = nlohmann::json::parse(b.payload(i));
      drop_run_details(ma);
      drop_run_details(mb);
      CHECK(ma == mb);
      continue;
    }
    CHECK(a.entries[i].hash == b.entries[i].hash);
    CHECK(a.payload(i) == b.payload(i));
  }
}

bool identical_values(const TableSet& a, const TableSet& b) {
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a.table(k).values != b.table(k).values) return false;
  return a.size() == b.size();
}

TableSet build_single(const TempDir& dir, const std::string& spec, const std::string& name) {
  const auto out = (dir / name).string();
  const auto r = run_command(cli() + " build -q " + spec + " -o " + out);
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  return formats::read_hjt(out);
}

}  // namespace

TEST_CASE("mpi build: 5 situations on 3 ranks, rank 0 solving too, equal a one-process build",
          "[distributed][queue]") {
  TempDir dir;
  const auto spec = write_spec(dir, kSlSpec, "sl.toml");
  const TableSet single = build_single(dir, spec, "single.hjt");
  const auto out = (dir / "mpi.hjt").string();
  const auto r = run_command(mpi(3) + " build " + spec + " -o " + out);
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("5 situations to solve on 3 ranks"));
  CHECK_THAT(r.out, Catch::Contains("on rank 0") && Catch::Contains("on rank 1") &&
                        Catch::Contains("on rank 2"));
  check_same_file((dir / "single.hjt").string(), out);
  const TableSet set = formats::read_hjt(out);
  CHECK(identical_values(set, single));
  CHECK(max_difference(set, single) == 0.0);
  const auto meta = nlohmann::json::parse(set.metadata_json);
  CHECK(meta.at("ranks") == 3);
  CHECK(meta.at("distribution") == "situations");
}

TEST_CASE("mpi build: a failing situation is named, the others are kept, --resume finishes",
          "[distributed][queue]") {
  TempDir dir;
  const auto spec = write_spec(dir, kSlSpec, "sl.toml");
  const TableSet single = build_single(dir, spec, "single.hjt");
  const auto out = (dir / "mpi.hjt").string();
  auto r = run_command("HJTAB_TEST_FAIL_SITUATION=2 " + mpi(3) + " build " + spec + " -o " + out);
  INFO(r.out);
  CHECK(r.exit_code == 6);  // numerical (docs/cli.md)
  CHECK_THAT(r.out, Catch::Contains("situation 3/5 failed on rank"));
  CHECK_THAT(r.out, Catch::Contains("1 of 5 situations failed") &&
                        Catch::Contains("HJTAB_TEST_FAIL_SITUATION") &&
                        Catch::Contains("--resume"));
  CHECK_FALSE(std::filesystem::exists(out));
  std::size_t parts = 0;
  for (const auto& e : std::filesystem::directory_iterator(out + ".parts")) parts += e.is_regular_file();
  CHECK(parts == 4);
  CHECK_FALSE(std::filesystem::exists(out + ".parts/situation-00002.hjt"));

  r = run_command(mpi(2) + " build " + spec + " -o " + out + " --resume");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("1 situations to solve on 2 ranks (4 resumed)"));
  CHECK_THAT(r.out, Catch::Contains("(4 resumed)"));
  CHECK(identical_values(formats::read_hjt(out), single));
  check_same_file((dir / "single.hjt").string(), out);
  CHECK_FALSE(std::filesystem::exists(out + ".parts"));
}

TEST_CASE("mpi build --decompose: SL with a periodic first axis on 2 and 3 ranks",
          "[distributed][decompose]") {
  TempDir dir;
  std::string text = kSlSpec;  // two situations are enough here
  text.replace(text.find("[0.8, 1.0, 1.2, 1.5, 2.0]"), 25, "[0.8, 2.0]");
  const auto spec = write_spec(dir, text, "sl.toml");
  const TableSet single = build_single(dir, spec, "single.hjt");
  // The slab driver's arithmetic in one process (the plain solver's foot table sums corners in
  // another order, a few ulps apart): the reference the ranks must equal byte for byte.
  const auto one = (dir / "d1.hjt").string();
  REQUIRE(run_command(cli() + " build -q " + spec + " -o " + one + " --decompose").exit_code == 0);
  for (int ranks : {2, 3}) {
    const auto out = (dir / ("d" + std::to_string(ranks) + ".hjt")).string();
    const auto r = run_command(mpi(ranks) + " build " + spec + " -o " + out + " --decompose");
    INFO(r.out);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains(std::to_string(ranks) + " ranks, slabs of 81 nodes, halo 1"));
    CHECK_THAT(r.out, Catch::Contains("rank " + std::to_string(ranks - 1) + ": ") &&
                          Catch::Contains("peak memory"));
    check_same_file(one, out);
    const TableSet set = formats::read_hjt(out);
    CHECK(max_difference(set, single) <= 1e-12);
    const auto meta = nlohmann::json::parse(set.metadata_json);
    CHECK(meta.at("ranks") == ranks);
    CHECK(meta.at("distribution") == "decompose");
  }
}

TEST_CASE("mpi build --decompose: SL with a bounded first axis and exit cost on 3 ranks",
          "[distributed][decompose]") {
  TempDir dir;
  const auto spec = write_spec(dir, kDubinsSpec, "dubins.toml");
  const TableSet single = build_single(dir, spec, "single.hjt");
  const auto out = (dir / "d3.hjt").string();
  const auto r = run_command(mpi(3) + " build " + spec + " -o " + out + " --decompose");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK(max_difference(formats::read_hjt(out), single) <= 1e-12);
  const auto one = (dir / "d1.hjt").string();
  REQUIRE(run_command(cli() + " build -q " + spec + " -o " + one + " --decompose").exit_code == 0);
  check_same_file(one, out);
}

TEST_CASE("mpi build --decompose: WENO5 level set with a periodic first axis on 2 and 3 ranks",
          "[distributed][decompose]") {
  TempDir dir;
  const auto spec = write_spec(dir, kLevelSetSpec, "ls.toml");
  const TableSet single = build_single(dir, spec, "single.hjt");
  const auto& v = single.table(0).values;
  REQUIRE(*std::min_element(v.begin(), v.end()) < 0.0);  // the tube is not empty
  for (int ranks : {2, 3}) {
    const auto out = (dir / ("d" + std::to_string(ranks) + ".hjt")).string();
    const auto r = run_command(mpi(ranks) + " build " + spec + " -o " + out + " --decompose");
    INFO(r.out);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("halo 3"));
    CHECK(max_difference(formats::read_hjt(out), single) == 0.0);
    check_same_file((dir / "single.hjt").string(), out);
  }
}

TEST_CASE("mpi build --decompose: policy iteration and too many ranks are refused by name",
          "[distributed][decompose]") {
  TempDir dir;
  std::string text = kDubinsSpec;
  text.replace(text.find("value_iteration"), 15, "policy_iteration");
  const auto spec = write_spec(dir, text, "pi.toml");
  auto r = run_command(mpi(2) + " build " + spec + " -o " + (dir / "o.hjt").string() + " --decompose");
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("policy iteration") && Catch::Contains("value_iteration"));
  // 15 x-nodes over 6 ranks leave 2 slabs a rank, fewer than the WENO5 halo of 3.
  const auto ls = write_spec(dir, kLevelSetSpec, "ls.toml");
  r = run_command(mpi(6) + " build " + ls + " -o " + (dir / "l.hjt").string() + " --decompose");
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.out, Catch::Contains("the halo needs 3 slabs") && Catch::Contains("owns only 2"));
}

TEST_CASE("mpi slab writer: 2 and 3 ranks write the bytes of write_container (float64, float32)",
          "[distributed][writer]") {
  for (const char* type : {"float64", "float32"})
    for (int ranks : {2, 3}) {
      TempDir dir;
      const auto r = run_command(std::string(HJTAB_MPIEXEC) + " -n " + std::to_string(ranks) +
                                 " --oversubscribe --allow-run-as-root " + HJTAB_SLAB_PROBE + " " +
                                 dir.path().string() + " " + type);
      INFO(r.out);
      REQUIRE(r.exit_code == 0);
      const RawFile ref = read_raw((dir / "reference.hjt").string());
      const RawFile got = read_raw((dir / "slabs.hjt").string());
      CHECK(got.bytes.size() == ref.bytes.size());
      CHECK(got.bytes == ref.bytes);  // cmp
      CHECK(formats::read_hjt(dir / "slabs.hjt").table(2).values.size() == 7 * 5 * 4);
      std::size_t others = 0;  // nothing left beside them (the temporary was renamed)
      for (const auto& e : std::filesystem::directory_iterator(dir.path())) others += 1;
      CHECK(others == 2);
    }
}

TEST_CASE("mpi build --decompose: a failing situation leaves no output, --resume finishes",
          "[distributed][decompose]") {
  TempDir dir;
  std::string text = kSlSpec;
  text.replace(text.find("[0.8, 1.0, 1.2, 1.5, 2.0]"), 25, "[0.8, 2.0, 1.5]");
  const auto sl = write_spec(dir, text, "sl.toml");
  const auto one = (dir / "d1.hjt").string();
  REQUIRE(run_command(cli() + " build -q " + sl + " -o " + one + " --decompose --float32")
              .exit_code == 0);
  const auto out = (dir / "d.hjt").string();
  auto r = run_command("HJTAB_TEST_FAIL_SITUATION=1 " + mpi(2) + " build " + sl + " -o " + out +
                       " --decompose --float32");
  INFO(r.out);
  CHECK(r.exit_code == 6);
  CHECK_THAT(r.out, Catch::Contains("HJTAB_TEST_FAIL_SITUATION"));
  CHECK_FALSE(std::filesystem::exists(out));
  std::size_t stray = 0;  // no temporary beside the output
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    stray += e.path().filename().string().find(".tmp") != std::string::npos;
  CHECK(stray == 0);
  CHECK(std::filesystem::exists(out + ".parts/situation-00000.hjt"));
  r = run_command(mpi(3) + " build " + sl + " -o " + out + " --decompose --float32 --resume");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("(1 resumed)"));
  check_same_file(one, out);
  CHECK_FALSE(std::filesystem::exists(out + ".parts"));
}

TEST_CASE("mpi build --decompose: a cost table's Lipschitz constant across every slab boundary",
          "[distributed][decompose]") {
  // 6 ranks of one x-slab each: every axis-0 difference crosses ranks (shift_right), and the
  // stored outside slope (the Lipschitz constant of a cost table) must still be the grid's.
  TempDir dir;
  std::string text = kDubinsSpec;
  auto swap = [&](const std::string& from, const std::string& to) {
    REQUIRE(text.find(from) != std::string::npos);
    text.replace(text.find(from), from.size(), to);
  };
  swap("n = 12 }, { name = \"y\"", "n = 6 }, { name = \"y\"");
  swap("kind = \"minimum_time\"", "kind = \"finite_horizon\"\nhorizon = 0.5");
  swap("target = { center = [0.5, 0.0], radius = 0.5 }",
       "q_terminal = [1.0, 2.0, 0.0]\nx_ref = [0.3, 0.0, 0.0]");
  const auto spec = write_spec(dir, text, "fh.toml");
  const auto one = (dir / "d1.hjt").string();
  auto r = run_command(cli() + " build -q " + spec + " -o " + one + " --decompose");
  INFO(text << r.out);
  REQUIRE(r.exit_code == 0);
  const auto out = (dir / "d6.hjt").string();
  r = run_command(mpi(6) + " build " + spec + " -o " + out + " --decompose");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("6 ranks, slabs of 132 nodes, halo 1"));
  check_same_file(one, out);
  // The constant from the values, as lipschitz_estimate defines it (non-periodic axes x, y).
  const TableSet set = formats::read_hjt(out);
  const auto& v = set.table(0).values;
  const Grid& g = set.grid();
  double sum = 0.0;
  for (std::size_t k : {0u, 1u}) {
    const std::size_t st = g.stride(k), n = g.axis(k).n;
    double lk = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if ((i / st) % n + 1 < n) lk = std::max(lk, std::abs(v[i + st] - v[i]));
    lk /= g.axis(k).spacing();
    sum += lk * lk;
  }
  CHECK(set.outside_slope == Approx(std::sqrt(sum)).epsilon(1e-15));
  CHECK(set.outside_slope > 1.0);
}
