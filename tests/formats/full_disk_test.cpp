// Every writer on a full disk: a forked child writes under RLIMIT_FSIZE with SIGXFSZ ignored (its
// writes then fail with EFBIG, as on a full disk); the write must throw, the old file must stay
// byte for byte, and no temporary may be left.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>

#include "hjtab/error.hpp"
#include "hjtab/formats/convert.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {

TableSet big_set() {  // 2 x 160 x 100 float64 = 256 KB of values, over the 64 KiB limit
  Grid g({{"x", 0, 1, 160, false, "m"}, {"y", 0, 1, 100, false, "m"}});
  TableSet set(g, {"t"});
  for (int k = 0; k < 2; ++k) {
    std::vector<double> v(g.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = 1.0 + static_cast<double>(i * (k + 1)) / 7.0;
    set.add({static_cast<double>(k)}, Table(g, std::move(v)));
  }
  return set;
}

struct ChildResult {
  int code = -1;  // 0: threw hjtab::Error, 1: returned normally, 2: another exception
  std::string message;
};

// Runs write_table_set in a child whose files may not grow past `limit` bytes.
ChildResult write_with_file_limit(const std::filesystem::path& path, const TableSet& set,
                                  const formats::ConvertOptions& o, rlim_t limit) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit rl{limit, limit};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    int code = 1;
    std::string msg;
    try {
      formats::write_table_set(path, set, o);
    } catch (const Error& e) {
      code = 0;
      msg = e.what();
    } catch (...) {
      code = 2;
    }
    [[maybe_unused]] const auto n = ::write(fds[1], msg.data(), msg.size());
    ::_exit(code);
  }
  ::close(fds[1]);
  ChildResult r;
  char buf[512];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0)
    r.message.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace

TEST_CASE("every writer on a full disk throws and keeps the old file", "[formats][full_disk]") {
  const TableSet set = big_set();
  struct Case {
    const char* name;
    formats::ConvertOptions o;
  };
  formats::ConvertOptions v5, v73, one;
  v73.mat_version = formats::MatVersion::kV73;
  one.situation = 0;
  const std::vector<Case> cases = {{"out.mat", v5}, {"out73.mat", v73}, {"out.npy", one},
                                   {"out.npz", v5}, {"out.h5", v5},     {"out.hjt", v5},
                                   {"out.xml", v5}, {"out.bin", v5}};
  for (const auto& c : cases) {
    test::TempDir dir;
    const std::vector<unsigned char> old = {'o', 'l', 'd', '\n'};
    test::write_bytes(dir / c.name, old);
    const ChildResult r = write_with_file_limit(dir / c.name, set, c.o, 64 * 1024);
    INFO(c.name << ": " << r.message);
    CHECK(r.code == 0);
    CHECK_THAT(r.message, Catch::Contains(c.name));
    CHECK(test::read_bytes(dir / c.name) == old);
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
      INFO("left: " << e.path());
      ++n;
    }
    CHECK(n == 1);
  }
}

TEST_CASE("a .mat written without a limit reads back whole", "[formats][full_disk]") {
  test::TempDir dir;
  const TableSet set = big_set();
  const ChildResult r = write_with_file_limit(dir / "ok.mat", set, {}, RLIM_INFINITY);
  INFO(r.message);
  REQUIRE(r.code == 1);
  const TableSet back = formats::read_table_set(dir / "ok.mat");
  REQUIRE(back.size() == 2);
  CHECK(back.table(1).values == set.table(1).values);
}
