// Output paths are refused before any work (directory, missing or unwritable folder), and the
// temporaries of killed writers are removed on the next write to the same target.
#include <sys/wait.h>
#include <unistd.h>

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
Table small_table() { return Table(Grid({{"x", 0, 1, 2}}), {0, 1}); }
}  // namespace

TEST_CASE("check_output_path refuses a directory, a missing folder and a file as folder",
          "[formats][output_path]") {
  test::TempDir dir;
  std::filesystem::create_directory(dir / "out.hjt");
  CHECK_THROWS_WITH(formats::check_output_path(dir / "out.hjt"),
                    Catch::Contains("out.hjt: is a directory; give a file name"));
  CHECK_THROWS_WITH(formats::check_output_path(dir / "no" / "t.hjt"),
                    Catch::Contains("does not exist; create it first (mkdir -p"));
  test::write_bytes(dir / "f", {1});
  CHECK_THROWS_WITH(formats::check_output_path(dir / "f" / "t.hjt"),
                    Catch::Contains("f is not a folder"));
  CHECK_NOTHROW(formats::check_output_path(dir / "t.hjt"));
  CHECK_NOTHROW(formats::check_output_path(dir / "f"));  // an existing file may be replaced
  CHECK(entries(dir.path()) == 2);                       // the probe file is gone
}

TEST_CASE("check_output_path refuses a folder where no file can be created",
          "[formats][output_path]") {
  // /proc refuses new files even to root; a mode-0500 folder refuses them to other users.
  CHECK_THROWS_WITH(formats::check_output_path("/proc/hjtab-out.hjt"),
                    Catch::Contains("cannot create files in /proc") &&
                        Catch::Contains("choose a writable folder"));
  if (::geteuid() != 0) {
    test::TempDir dir;
    std::filesystem::create_directory(dir / "ro");
    std::filesystem::permissions(
        dir / "ro", std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    CHECK_THROWS_WITH(formats::check_output_path(dir / "ro" / "t.hjt"),
                      Catch::Contains("cannot create files in"));
    std::filesystem::permissions(dir / "ro", std::filesystem::perms::owner_all);
  }
}

TEST_CASE("check_output_dir accepts a folder to be created and refuses a file",
          "[formats][output_path]") {
  test::TempDir dir;
  CHECK_NOTHROW(formats::check_output_dir(dir / "a" / "b"));
  CHECK_FALSE(std::filesystem::exists(dir / "a"));  // nothing created
  test::write_bytes(dir / "f", {1});
  CHECK_THROWS_WITH(formats::check_output_dir(dir / "f"),
                    Catch::Contains("exists and is not a folder"));
  CHECK_THROWS_WITH(formats::check_output_dir(dir / "f" / "sub"),
                    Catch::Contains("is not a folder, so the output folder cannot be created"));
  CHECK_THROWS_WITH(formats::check_output_dir("/proc/hjtab-out"),
                    Catch::Contains("cannot create files in /proc"));
}

TEST_CASE("a write removes the temporaries that killed writers of the same target left",
          "[formats][output_path]") {
  test::TempDir dir;
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  REQUIRE(child > 0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);  // reaped: its pid is free (dead)
  const std::string dead = "t.hjt.tmp" + std::to_string(child) + "-123456";
  const std::string alive = "t.hjt.tmp" + std::to_string(::getppid()) + "-42";
  const std::string other_target = "u.hjt.tmp" + std::to_string(child) + "-7";
  const std::string not_ours = "t.hjt.tmp" + std::to_string(child) + "-x";
  const std::string libzip = dead + ".Ab12cD";  // libzip's temporary beside ours (npz)
  const std::string odd_tail = dead + ".toolong7";
  for (const auto& n : {dead, alive, other_target, not_ours, libzip, odd_tail})
    test::write_bytes(dir / n, {1, 2});
  formats::write_hjt(dir / "t.hjt", small_table());
  CHECK_FALSE(std::filesystem::exists(dir / dead));
  CHECK_FALSE(std::filesystem::exists(dir / libzip));
  CHECK(std::filesystem::exists(dir / odd_tail));
  CHECK(std::filesystem::exists(dir / alive));         // its writer may still be running
  CHECK(std::filesystem::exists(dir / other_target));  // another target's
  CHECK(std::filesystem::exists(dir / not_ours));      // not the pattern AtomicFile makes
  CHECK(std::filesystem::exists(dir / "t.hjt"));
  CHECK(entries(dir.path()) == 5);
}
