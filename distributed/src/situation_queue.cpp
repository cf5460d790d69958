// The situation work queue: rank 0 answers each worker's request with the next pending index,
// so ranks that drew cheap situations take more, and solves situations itself on a thread.
#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <thread>

#include "hjtab/distributed/mpi.hpp"
#include "hjtab/error.hpp"

namespace hjtab::distributed {
namespace {

enum Tag : int { kReport = 201, kText = 202, kValues = 203, kTask = 204 };
enum Kind : std::int64_t { kReady = 0, kDone = 1, kFailed = 2 };
constexpr std::size_t kChunk = std::size_t{1} << 26;  // doubles per message (512 MiB)

struct Report {
  std::int64_t kind = kReady, k = -1, text_length = 0, values = 0;
};

void send_report(const Report& r, const std::string& text, const std::vector<double>& values) {
  MPI_Send(&r, 4, MPI_INT64_T, 0, kReport, MPI_COMM_WORLD);
  if (r.text_length)
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kText, MPI_COMM_WORLD);
  for (std::size_t at = 0; at < values.size(); at += kChunk) {
    const std::size_t n = std::min(kChunk, values.size() - at);
    MPI_Send(values.data() + at, static_cast<int>(n), MPI_DOUBLE, 0, kValues, MPI_COMM_WORLD);
  }
}

void worker(const QueueCallbacks& cb) {
  Report r;
  std::string text;
  std::vector<double> values;
  for (;;) {
    send_report(r, text, values);
    std::int64_t k = -1;
    MPI_Recv(&k, 1, MPI_INT64_T, 0, kTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (k < 0) return;
    r = Report{};
    r.k = k;
    try {
      Table t = cb.solve(static_cast<std::size_t>(k));
      r.kind = kDone;
      text = std::move(t.metadata_json);
      values = std::move(t.values);
    } catch (const std::exception& e) {
      r.kind = kFailed;
      text = e.what();
      values.clear();
    }
    r.text_length = static_cast<std::int64_t>(text.size());
    r.values = static_cast<std::int64_t>(values.size());
  }
}

// Rank 0's own worker: one situation at a time on a thread beside the main thread, which alone
// calls MPI (MPI_THREAD_FUNNELED) and polls for it between the other ranks' messages.
class LocalWorker {
 public:
  explicit LocalWorker(const QueueCallbacks& cb) : cb_(cb) {}
  ~LocalWorker() { wait(); }
  bool busy() const { return thread_.joinable(); }
  bool finished() const { return done_.load(std::memory_order_acquire); }
  void start(std::size_t k) {
    k_ = k;
    done_.store(false, std::memory_order_relaxed);
    thread_ = std::thread([this] {
      try {
        table_ = cb_.solve(k_);
        failed_ = false;
      } catch (const std::exception& e) {
        failed_ = true;
        why_ = e.what();
      } catch (...) {
        failed_ = true;
        why_ = "an exception that is not a std::exception";
      }
      done_.store(true, std::memory_order_release);
    });
  }
  void wait() {
    if (thread_.joinable()) thread_.join();
  }
  // Joins the finished solve and hands its result to store or failed.
  void report() {
    wait();
    if (failed_)
      cb_.failed(k_, 0, why_);
    else
      cb_.store(k_, std::move(table_), 0);
  }

 private:
  const QueueCallbacks& cb_;
  std::thread thread_;
  std::atomic<bool> done_{false};
  std::size_t k_ = 0;
  Table table_;
  bool failed_ = false;
  std::string why_;
};

void master(const Session& session, const std::vector<std::size_t>& pending, const Grid& grid,
            const QueueCallbacks& cb) {
  std::deque<std::size_t> queue(pending.begin(), pending.end());
  auto take = [&]() -> std::int64_t {
    if (queue.empty()) return -1;
    const auto k = static_cast<std::int64_t>(queue.front());
    queue.pop_front();
    return k;
  };
  LocalWorker local(cb);
  if (const std::int64_t k = take(); k >= 0) local.start(static_cast<std::size_t>(k));
  int active = session.size() - 1;
  while (active > 0 || local.busy()) {
    bool idle = true;
    if (local.busy() && local.finished()) {
      idle = false;
      local.report();
      if (const std::int64_t k = take(); k >= 0) local.start(static_cast<std::size_t>(k));
    }
    int waiting = 0;
    MPI_Status st;
    if (active > 0) MPI_Iprobe(MPI_ANY_SOURCE, kReport, MPI_COMM_WORLD, &waiting, &st);
    if (!waiting) {
      if (idle) std::this_thread::sleep_for(std::chrono::microseconds(500));
      continue;
    }
    Report r;
    const int from = st.MPI_SOURCE;
    MPI_Recv(&r, 4, MPI_INT64_T, from, kReport, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::string text(static_cast<std::size_t>(r.text_length), '\0');
    if (r.text_length)
      MPI_Recv(text.data(), static_cast<int>(text.size()), MPI_CHAR, from, kText, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
    std::vector<double> values(static_cast<std::size_t>(r.values));
    for (std::size_t at = 0; at < values.size(); at += kChunk) {
      const std::size_t n = std::min(kChunk, values.size() - at);
      MPI_Recv(values.data() + at, static_cast<int>(n), MPI_DOUBLE, from, kValues,
               MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    // Hand out the next index before storing, so the worker does not wait on our disk.
    const std::int64_t next = take();
    if (next < 0) --active;
    MPI_Send(&next, 1, MPI_INT64_T, from, kTask, MPI_COMM_WORLD);
    const std::size_t k = static_cast<std::size_t>(r.k);
    if (r.kind == kDone) cb.store(k, Table(grid, std::move(values), std::move(text)), from);
    if (r.kind == kFailed) cb.failed(k, from, text);
  }
}

}  // namespace

void run_situation_queue(const Session& session, const std::vector<std::size_t>& pending,
                         const Grid& grid, const QueueCallbacks& callbacks) {
  if (session.rank() == 0)
    master(session, pending, grid, callbacks);
  else
    worker(callbacks);
}

}  // namespace hjtab::distributed
