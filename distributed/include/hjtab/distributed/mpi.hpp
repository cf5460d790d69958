// MPI for hjtab build: the process's MPI session, the slab communicator of --decompose, and the
// dynamic work queue that hands situations to ranks (docs/cluster.md).
#pragma once
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hjtab/formats/hjt_slabs.hpp"
#include "hjtab/hjb/distributed/slab.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::distributed {

// True when a process launcher (mpirun/mpiexec of OpenMPI or MPICH, srun with PMI/PMIx) started
// this process, so MPI_Init would join a job rather than make a singleton.
bool launched_by_mpirun();

// MPI_Init_thread (funneled: OpenMP threads do not call MPI) and MPI_Finalize.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  void barrier() const;
  // Rank 0's bytes on every rank (resized).
  void broadcast(std::vector<unsigned char>& bytes) const;
  // Ends every rank of the job (a rank that cannot go on while others wait in a collective).
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0, size_ = 1;
};

// SlabComm over MPI_COMM_WORLD: halo exchange with the neighbour ranks, allreduce, broadcast,
// neighbour shift and the rank-order relay (no gather: no rank ever holds the whole grid).
class MpiSlabComm final : public hjb::SlabComm {
 public:
  explicit MpiSlabComm(const Session& session) : rank_(session.rank()), size_(session.size()) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  double max(double value) override;
  double sum(double value) override;
  void exchange(double* window, const hjb::SlabLayout& layout) override;
  void broadcast(std::vector<unsigned char>& bytes, int root) override;
  std::vector<unsigned char> shift_right(const std::vector<unsigned char>& bytes) override;
  void receive_left(std::vector<unsigned char>& bytes) override;
  void send_right(const std::vector<unsigned char>& bytes) override;
  double bytes_exchanged() const { return bytes_; }        // halo bytes this rank sent
  double seconds_exchanging() const { return seconds_; }   // wall time in exchange()
  std::size_t exchanges() const { return exchanges_; }

 private:
  int rank_, size_;
  double bytes_ = 0.0, seconds_ = 0.0;
  std::size_t exchanges_ = 0;
};

// A formats::SlabFile over MPI-IO on MPI_COMM_WORLD (collective open of `target`.tmp<pid>-<tag>,
// writes with MPI_File_write_at_all, sync and close, rank 0 renames). A failed call throws
// hjtab::RankError (kIo), not a plain Error: one rank's disk error must end the job, not hang it.
// Without commit() the temporary is deleted and the target is untouched.
std::unique_ptr<formats::SlabFile> open_slab_file(const std::string& target);

// Callbacks of the situation queue. solve runs on every rank (on rank 0 in a thread beside the
// main one, so it must not call MPI; it throws to report a failed situation); store and failed
// run on rank 0's main thread as results arrive.
struct QueueCallbacks {
  std::function<Table(std::size_t k)> solve;
  std::function<void(std::size_t k, Table table, int rank)> store;
  std::function<void(std::size_t k, int rank, const std::string& why)> failed;
};

// Dynamic work queue: rank 0 hands the indices in `pending` (read on rank 0 only) one at a time
// to whichever rank asks next, itself included (a worker thread that takes from the same queue),
// receives each solved table (values and metadata on `grid`) or the reason it failed, and
// returns once every rank has been told to stop and its own last solve is stored.
void run_situation_queue(const Session& session, const std::vector<std::size_t>& pending,
                         const Grid& grid, const QueueCallbacks& callbacks);

}  // namespace hjtab::distributed
