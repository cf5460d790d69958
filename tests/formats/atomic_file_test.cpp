// A write either lands whole under the target name or leaves nothing (no torn or stray files).
#include <catch2/catch.hpp>

#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hjt.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {
std::size_t entries(const std::filesystem::path& d) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(d), {}));
}
}  // namespace

TEST_CASE("an uncommitted file leaves the target untouched and no temporary", "[formats][atomic]") {
  test::TempDir dir;
  test::write_bytes(dir / "t.bin", {1, 2, 3});
  {
    formats::AtomicFile f(dir / "t.bin");
    const unsigned char data[4] = {9, 9, 9, 9};
    f.write(data);
  }  // destroyed without commit, as after an exception
  CHECK(test::read_bytes(dir / "t.bin") == std::vector<unsigned char>{1, 2, 3});
  CHECK(entries(dir.path()) == 1);
}

TEST_CASE("a committed file replaces the target", "[formats][atomic]") {
  test::TempDir dir;
  test::write_bytes(dir / "t.bin", {1, 2, 3});
  formats::AtomicFile f(dir / "t.bin");
  const unsigned char data[2] = {7, 8};
  f.write(data);
  f.commit();
  CHECK(test::read_bytes(dir / "t.bin") == std::vector<unsigned char>{7, 8});
  CHECK(entries(dir.path()) == 1);
}

TEST_CASE("a failed table write leaves nothing behind", "[formats][atomic]") {
  test::TempDir dir;
  CHECK_THROWS_WITH(formats::write_hjt(dir / "no" / "such" / "dir.hjt", Table(Grid({{"x", 0, 1, 2}}), {0, 1})),
                    Catch::Contains("dir.hjt"));
  TableSet empty(Grid({{"x", 0, 1, 2}}), {});
  CHECK_THROWS_AS(formats::write_hjt(dir / "e.hjt", empty), Error);
  CHECK(entries(dir.path()) == 0);
}
