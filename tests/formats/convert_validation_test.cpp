// convert refuses, before writing, inputs the runtime or the data contradict: a sidecar's
// outside_slope outside the runtime's rule, a grid_n that is not the data's shape, an extra npz
// member, and arrays that declare more memory than the limit.
#include <catch2/catch.hpp>

#include "hjtab/error.hpp"
#include "hjtab/formats/convert.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/memory_budget.hpp"
#include "sample_set.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {
const std::string kPython = "/usr/bin/python3";
std::string text_of(const std::filesystem::path& p) {
  const auto b = test::read_bytes(p);
  return {b.begin(), b.end()};
}
void python(const std::string& code) {
  const auto r = test::run_command(kPython + " -c \"" + code + "\"");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
}
}  // namespace

TEST_CASE("a sidecar with outside_slope = -1 is refused, no .hjt is written",
          "[formats][convert_validation]") {
  test::TempDir dir;
  formats::ConvertOptions o;
  o.situation = 0;
  formats::write_table_set(dir / "a.npy", test::sample_set(5, 1), o);
  std::string side = text_of(dir / "a.npy.json");
  const auto at = side.find("\"outside_slope\": 3.25");
  REQUIRE(at != std::string::npos);
  side.replace(at, 21, "\"outside_slope\": -1");
  test::write_bytes(dir / "a.npy.json", {side.begin(), side.end()});
  CHECK_THROWS_WITH(formats::read_table_set(dir / "a.npy"),
                    Catch::Contains("a.npy.json: field 'outside_slope' = -1, expected a finite "
                                    "number >= 0"));
}

TEST_CASE("write_hjt refuses a set the runtime would refuse and keeps the old file",
          "[formats][convert_validation]") {
  test::TempDir dir;
  test::write_bytes(dir / "t.hjt", {'o', 'l', 'd'});
  TableSet set = test::sample_set(5, 1);
  set.outside_slope = -1;
  CHECK_THROWS_WITH(formats::write_hjt(dir / "t.hjt", set),
                    Catch::Contains("t.hjt: not written, the runtime would refuse it") &&
                        Catch::Contains("outside_slope = -1"));
  CHECK(test::read_bytes(dir / "t.hjt") == std::vector<unsigned char>{'o', 'l', 'd'});
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), {}) == 1);
}

TEST_CASE("grid_n that contradicts the data is refused showing both",
          "[formats][convert_validation]") {
  test::TempDir dir;
  const auto d = dir.path().string();
  python("import numpy as np; np.savez('" + d +
         "/g.npz', v=np.zeros((3,4)), grid_min=[0.,0.], grid_max=[1.,1.], grid_n=np.array([5,4]))");
  CHECK_THROWS_WITH(formats::read_table_set(dir / "g.npz"),
                    Catch::Contains("g.npz: grid_n = [5, 4] contradicts the values' shape [3, 4]"));
  python("import h5py, numpy as np; f=h5py.File('" + d +
         "/g.h5','w'); f['v']=np.zeros((3,4)); f.attrs['grid_n']=np.array([3,9])");
  CHECK_THROWS_WITH(formats::read_table_set(dir / "g.h5"),
                    Catch::Contains("g.h5: attribute grid_n = [3, 9] contradicts the shape [3, 4] "
                                    "of dataset 'v'"));
  // Ours, with a grid_n member rewritten.
  formats::write_table_set(dir / "ours.npz", test::sample_set(5, 2));
  python("import numpy as np; z=dict(np.load('" + d +
         "/ours.npz')); z['grid_n']=np.array([5,4,7]);"
         " np.savez('" +
         d + "/ours2.npz', **z)");
  CHECK_THROWS_WITH(formats::read_table_set(dir / "ours2.npz"),
                    Catch::Contains("grid_n = [5, 4, 7] contradicts the values' shape [5, 4, 6]"));
}

TEST_CASE("an extra npz member is refused by name", "[formats][convert_validation]") {
  test::TempDir dir;
  const auto d = dir.path().string();
  formats::write_table_set(dir / "ours.npz", test::sample_set(5, 2));
  python("import numpy as np; z=dict(np.load('" + d +
         "/ours.npz')); z['notes']=np.zeros(3);"
         " np.savez('" +
         d + "/extra.npz', **z)");
  CHECK_THROWS_WITH(formats::read_table_set(dir / "extra.npz"),
                    Catch::Contains("extra.npz: member 'notes.npy' is neither a value array nor "
                                    "grid data and would be dropped"));
  formats::ConvertOptions pick;
  pick.variable = "value_1";  // --var picks one array: the others are not read
  CHECK(formats::read_table_set(dir / "extra.npz", pick).size() == 1);
  python("import numpy as np; z=dict(np.load('" + d +
         "/ours.npz')); z['value_5']=z['value_0'];"
         " np.savez('" +
         d + "/gap.npz', **z)");
  CHECK_THROWS_WITH(formats::read_table_set(dir / "gap.npz"),
                    Catch::Contains("member 'value_5.npy' is neither"));
}

TEST_CASE("an .h5 that declares 1e6 x 1e6 values is refused with the numbers",
          "[formats][convert_validation]") {
  test::TempDir dir;
  const auto d = dir.path().string();
  python("import h5py; f=h5py.File('" + d +
         "/huge.h5','w'); f.create_dataset('v', shape=(1000000,1000000), dtype='f8', "
         "chunks=(16,16))");
  CHECK(std::filesystem::file_size(dir / "huge.h5") < 10000);
  CHECK_THROWS_WITH(formats::read_table_set(dir / "huge.h5"),
                    Catch::Contains("huge.h5: dataset 'v' (1000000 x 1000000 values) needs about "
                                    "21.8 TiB, more than the memory limit of") &&
                        Catch::Contains("(--max-memory)"));
  python("import h5py; f=h5py.File('" + d +
         "/mid.h5','w'); f.create_dataset('v', shape=(2000,2000), dtype='f8', chunks=(16,16))");
  formats::ConvertOptions o;
  o.max_memory = 64 << 20;
  CHECK_THROWS_WITH(formats::read_table_set(dir / "mid.h5", o),
                    Catch::Contains("needs about 91.6 MiB, more than the memory limit of 64 MiB"));
  o.max_memory = 128 << 20;
  o.grid = formats::parse_foreign_grid("x:0:1:2000,y:0:1:2000", "");
  CHECK(formats::read_table_set(dir / "mid.h5", o).grid().size() == 4000000);
}

TEST_CASE("npz and mat declared sizes are checked against the limit",
          "[formats][convert_validation]") {
  test::TempDir dir;
  formats::write_table_set(dir / "a.npz", test::sample_set(5, 2));
  formats::write_table_set(dir / "a.mat", test::sample_set(5, 2));
  formats::ConvertOptions o;
  o.max_memory = 1000;
  CHECK_THROWS_WITH(formats::read_table_set(dir / "a.npz", o),
                    Catch::Contains("a.npz: entry '") &&
                        Catch::Contains("more than the memory limit of 1000 bytes"));
  CHECK_THROWS_WITH(formats::read_table_set(dir / "a.mat", o),
                    Catch::Contains("a.mat: variable 'data' (5 x 4 x 6 x 2 values) needs about "
                                    "7.5 KiB, more than the memory limit of 1000 bytes"));
  CHECK(formats::parse_bytes("4G", "--max-memory") == (std::uint64_t{4} << 30));
  CHECK(formats::parse_bytes("512M", "--max-memory") == (std::uint64_t{512} << 20));
  CHECK_THROWS_WITH(formats::parse_bytes("lots", "--max-memory"),
                    "--max-memory 'lots': expected a size such as 4G, 512M or 1000000 (bytes)");
}

TEST_CASE(".hjt values are checked against the limit before they are decoded",
          "[formats][convert_validation]") {
  test::TempDir dir;
  formats::write_table_set(dir / "a.hjt", test::sample_set(5, 2));
  formats::ConvertOptions o;
  o.max_memory = 1000;
  CHECK_THROWS_WITH(formats::read_table_set(dir / "a.hjt", o),
                    Catch::Contains("a.hjt: decoding 2 situations of 120 nodes needs about 3.75 "
                                    "KiB, more than the memory limit of 1000 bytes"));
  o.max_memory = 4000;
  CHECK(formats::read_table_set(dir / "a.hjt", o).size() == 2);
}
