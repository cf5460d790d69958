// The situation work queue: rank 0 answers each worker's request with the next pending index,
// so ranks that drew cheap situations take more; results come back as values + metadata.
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <deque>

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

void master(const Session& session, const std::vector<std::size_t>& pending, const Grid& grid,
            const QueueCallbacks& cb) {
  std::deque<std::size_t> queue(pending.begin(), pending.end());
  int active = session.size() - 1;
  while (active > 0) {
    Report r;
    MPI_Status st;
    MPI_Recv(&r, 4, MPI_INT64_T, MPI_ANY_SOURCE, kReport, MPI_COMM_WORLD, &st);
    const int from = st.MPI_SOURCE;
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
    std::int64_t next = -1;
    if (!queue.empty()) {
      next = static_cast<std::int64_t>(queue.front());
      queue.pop_front();
    } else {
      --active;
    }
    MPI_Send(&next, 1, MPI_INT64_T, from, kTask, MPI_COMM_WORLD);
    const std::size_t k = static_cast<std::size_t>(r.k);
    if (r.kind == kDone) cb.store(k, Table(grid, std::move(values), std::move(text)), from);
    if (r.kind == kFailed) cb.failed(k, from, text);
  }
}

}  // namespace

void run_situation_queue(const Session& session, const std::vector<std::size_t>& pending,
                         const Grid& grid, const QueueCallbacks& callbacks) {
  if (session.size() < 2)
    throw Error(ErrorCode::kInvalidArgument, "the situation queue needs at least 2 MPI ranks");
  if (session.rank() == 0)
    master(session, pending, grid, callbacks);
  else
    worker(callbacks);
}

}  // namespace hjtab::distributed
