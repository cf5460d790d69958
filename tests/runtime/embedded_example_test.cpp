// The embedded example users copy (examples/embedded/main.c, issue 23 item 4), built against
// this tree's runtime: a closed loop on a good table, and a true message, exit 1 and the
// controller destroyed (LeakSanitizer in sanitizer builds) on every unusable cloud.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjt_layout.h"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {

// Time to the disk of radius 0.3 around (2, 8) at speed 1 (the install test's sample table).
TableSet disk_table() {
  Grid g({{"x", -2.0, 10.0, 61, false, "m"}, {"y", -2.0, 10.0, 61, false, "m"}});
  std::vector<double> v(g.size());
  double x[2];
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    v[i] = std::max(std::hypot(x[0] - 2.0, x[1] - 8.0) - 0.3, 0.0);
  }
  TableSet set(g, {});
  set.add({}, Table(g, std::move(v)));
  set.outside_slope = 1.0;
  return set;
}

// The table plus a CLOUD section holding `cloud` (none when empty).
void write_table(const std::filesystem::path& path, const std::vector<unsigned char>& cloud) {
  auto sections = formats::table_set_sections(disk_table());
  if (!cloud.empty()) {
    formats::HjtSection s;
    s.type = HJT_SECTION_CLOUD;
    s.codec = HJT_CODEC_NONE;
    s.payload = cloud;
    sections.push_back(std::move(s));
  }
  formats::write_container(path, sections);
}

test::CommandResult run_example(const std::filesystem::path& table) {
  return test::run_command(std::string(HJTAB_EMBEDDED_EXAMPLE) + " " + table.string() + " 0.5 1.0");
}

}  // namespace

TEST_CASE("the embedded example flies a good table to the target", "[runtime][embedded]") {
  test::TempDir dir;
  hjb::CloudOptions o;
  o.horizon = 0.1;
  o.levels = {2, 32};
  write_table(dir / "good.hjt", hjb::make_cloud_section(hjb::Integrator2{}, o));
  const auto r = run_example(dir / "good.hjt");
  INFO(r.out);
  CHECK(r.exit_code == 0);
  REQUIRE(r.out.rfind("reached 1 steps ", 0) == 0);
  // Minimum time d - 0.3 from (0.5, 1) at speed 1; the 32 headings cost at most a few percent.
  const double t = std::stod(r.out.substr(r.out.find(" time ") + 6));
  const double d = std::hypot(1.5, 7.0) - 0.3;
  CHECK(t >= d - 1e-9);
  CHECK(t <= d / std::cos(M_PI / 31) + 0.1 + 0.05 * std::log(std::hypot(1.5, 7.0) / 0.3));
}

TEST_CASE("the embedded example refuses unusable clouds with a true message",
          "[runtime][embedded]") {
  test::TempDir dir;
  SECTION("a 3-state cloud: the controller is made, then refused (used to print 'ok')") {
    hjb::CloudOptions o;
    o.horizon = 0.1;
    o.levels = {3, 5};
    write_table(dir / "t.hjt", hjb::make_cloud_section(hjb::Unicycle{}, o));
    const auto r = run_example(dir / "t.hjt");
    CHECK(r.exit_code == 1);
    CHECK(r.out == (dir / "t.hjt").string() +
                       ": the cloud has 3 states, this example flies the 2-state integrator\n");
  }
  SECTION("no CLOUD section") {
    write_table(dir / "t.hjt", {});
    const auto r = run_example(dir / "t.hjt");
    CHECK(r.exit_code == 1);
    CHECK(r.out == (dir / "t.hjt").string() +
                       ": no usable cloud: " + hjt_status_message(HJT_ERR_MISSING) + "\n");
  }
  SECTION("a CLOUD section of garbage (valid checksum)") {
    write_table(dir / "t.hjt", std::vector<unsigned char>(40, 0x5a));
    const auto r = run_example(dir / "t.hjt");
    CHECK(r.exit_code == 1);
    CHECK(r.out == (dir / "t.hjt").string() +
                       ": no usable cloud: " + hjt_status_message(HJT_ERR_LAYOUT) + "\n");
  }
}
