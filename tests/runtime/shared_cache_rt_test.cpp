// The shared tile cache under real-time threads (issue 23, item 2): two SCHED_FIFO threads of
// different priority pinned to one core both finish. With the old spin lock the high-priority
// thread spun forever when it woke while the preempted low-priority one held the lock.
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cerrno>
#include <chrono>
#include <random>
#include <vector>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjtab.h"
#include "support/compressed_file.hpp"
#include "support/fields.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {

constexpr int kSkip = 77;     // the child may not raise its priority here
constexpr int kWatchdog = 6;  // seconds: a livelock ends in SIGALRM instead of a hung machine

struct Worker {
  const hjt_table* table;
  const std::vector<double>* points;
  int rounds, queries_per_round;
  long sleep_ns;  // > 0: sleep before each round (the high-priority thread wakes mid-decode)
  int failures = 0;
  int done = 0;
};

void* work(void* arg) {
  auto* w = static_cast<Worker*>(arg);
  const std::size_t n = w->points->size() / 3;
  std::size_t i = 0;
  for (int r = 0; r < w->rounds; ++r) {
    if (w->sleep_ns > 0) {
      const timespec ts{0, w->sleep_ns};
      nanosleep(&ts, nullptr);
    }
    for (int q = 0; q < w->queries_per_round; ++q, i = (i + 1) % n) {
      double v;
      if (hjt_value(w->table, 0, &(*w->points)[3 * i], &v) != HJT_OK) ++w->failures;
    }
  }
  w->done = 1;
  return nullptr;
}

// Starts `w` as a SCHED_FIFO thread of `priority` on `cpu`; returns pthread_create's error.
int start_fifo(pthread_t* th, Worker* w, int priority, int cpu) {
  pthread_attr_t a;
  pthread_attr_init(&a);
  pthread_attr_setinheritsched(&a, PTHREAD_EXPLICIT_SCHED);
  pthread_attr_setschedpolicy(&a, SCHED_FIFO);
  sched_param p{};
  p.sched_priority = priority;
  pthread_attr_setschedparam(&a, &p);
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_attr_setaffinity_np(&a, sizeof set, &set);
  const int e = pthread_create(th, &a, work, w);
  pthread_attr_destroy(&a);
  return e;
}

// The child: both threads on the first allowed CPU; exit 0 when both finished without a failed
// query, kSkip where SCHED_FIFO is refused.
[[noreturn]] void run_child(const hjt_table* t, const std::vector<double>& pts) {
  alarm(kWatchdog);
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) _exit(3);
  int cpu = 0;
  while (cpu < CPU_SETSIZE && !CPU_ISSET(cpu, &allowed)) ++cpu;
  Worker low{t, &pts, 1, 40000, 0};
  Worker high{t, &pts, 400, 25, 100000};
  pthread_t tl, th;
  const int el = start_fifo(&tl, &low, 10, cpu);
  if (el == EPERM) _exit(kSkip);
  if (el != 0) _exit(4);
  const int eh = start_fifo(&th, &high, 20, cpu);
  if (eh != 0) _exit(eh == EPERM ? kSkip : 5);
  pthread_join(th, nullptr);
  pthread_join(tl, nullptr);
  _exit(low.done && high.done && low.failures == 0 && high.failures == 0 ? 0 : 6);
}

}  // namespace

TEST_CASE("two SCHED_FIFO threads on one core both finish on the shared tile cache",
          "[runtime][shared_cache]") {
  const Table tab = test::min_time_field(41, 41, 16);
  compress::EncodeOptions o;
  o.codec = compress::Codec::kTiled;
  o.tolerance = 1e-3;
  o.tile = 8;
  test::TempDir dir;
  test::write_compressed(dir / "c.hjt", tab, compress::encode(tab.grid, tab.values, o));
  const auto h = formats::open_hjt(dir / "c.hjt");
  REQUIRE(hjt_shared_cache(h.get()) != nullptr);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> ux(-5.0, 5.0), uth(-3.1, 3.1);
  std::vector<double> pts;
  for (int i = 0; i < 4096; ++i) pts.insert(pts.end(), {ux(rng), ux(rng), uth(rng)});

  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) run_child(h.get(), pts);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (WIFEXITED(status) && WEXITSTATUS(status) == kSkip) {
    WARN("skipped: this process may not create SCHED_FIFO threads (EPERM)");
    return;
  }
  INFO("child status " << status << " after " << seconds << " s");
  CHECK_FALSE((WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM));  // livelock: watchdog fired
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(seconds < kWatchdog);
}
