// MPI session and the slab communicator: neighbour halo exchange (periodic wrap from the last
// rank to the first), allreduce, broadcast and the neighbour messages of the slab writer.
#include <mpi.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "hjtab/distributed/mpi.hpp"
#include "hjtab/error.hpp"

namespace hjtab::distributed {

bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

Session::Session() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() { MPI_Finalize(); }

void Session::barrier() const { MPI_Barrier(MPI_COMM_WORLD); }

namespace {
void bcast_bytes(std::vector<unsigned char>& bytes, int root) {
  unsigned long long n = bytes.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, MPI_COMM_WORLD);
  bytes.resize(n);
  if (n) MPI_Bcast(bytes.data(), static_cast<int>(n), MPI_UNSIGNED_CHAR, root, MPI_COMM_WORLD);
}
constexpr int kShift = 103, kRelay = 104;
// A byte message whose length the receiver learns by probing.
std::vector<unsigned char> receive_bytes(int from, int tag) {
  MPI_Status st;
  MPI_Probe(from, tag, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_UNSIGNED_CHAR, &n);
  std::vector<unsigned char> out(static_cast<std::size_t>(n));
  MPI_Recv(out.data(), n, MPI_UNSIGNED_CHAR, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return out;
}
}  // namespace

void Session::broadcast(std::vector<unsigned char>& bytes) const { bcast_bytes(bytes, 0); }

void Session::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();
}

double MpiSlabComm::max(double value) {
  double out = value;
  MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

double MpiSlabComm::sum(double value) {
  double out = value;
  MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return out;
}

namespace {
// One slab of `nodes` doubles as an MPI type, so counts stay small for any grid size.
struct SlabType {
  MPI_Datatype type{};
  explicit SlabType(std::size_t nodes) {
    MPI_Type_contiguous(static_cast<int>(nodes), MPI_DOUBLE, &type);
    MPI_Type_commit(&type);
  }
  ~SlabType() { MPI_Type_free(&type); }
};
constexpr int kToLeft = 101, kToRight = 102;
}  // namespace

void MpiSlabComm::exchange(double* window, const hjb::SlabLayout& l) {
  if (l.halo == 0) return;
  const double t0 = MPI_Wtime();
  if (l.slab > static_cast<std::size_t>(INT32_MAX))
    throw Error(ErrorCode::kUnsupported, "--decompose: a slab of " + std::to_string(l.slab) +
                                             " nodes exceeds one MPI message");
  const int p = size_, r = rank_;
  const bool wrap = l.periodic;
  const int left = r > 0 ? r - 1 : (wrap ? p - 1 : MPI_PROC_NULL);
  const int right = r + 1 < p ? r + 1 : (wrap ? 0 : MPI_PROC_NULL);
  const int h = static_cast<int>(l.halo);
  const std::size_t s = l.slab, own = l.owned();
  SlabType t(s * l.halo);
  // My first h owned slabs go left (its right halo); my left halo comes from the left's last h.
  MPI_Sendrecv(window + l.halo * s, 1, t.type, left, kToLeft, window + (l.halo + own) * s, 1,
               t.type, right, kToLeft, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  MPI_Sendrecv(window + own * s, 1, t.type, right, kToRight, window, 1, t.type, left, kToRight,
               MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  bytes_ += static_cast<double>((left != MPI_PROC_NULL) + (right != MPI_PROC_NULL)) * h *
            static_cast<double>(s) * sizeof(double);
  seconds_ += MPI_Wtime() - t0;
  ++exchanges_;
}

void MpiSlabComm::broadcast(std::vector<unsigned char>& bytes, int root) {
  bcast_bytes(bytes, root);
}

std::vector<unsigned char> MpiSlabComm::shift_right(const std::vector<unsigned char>& bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT32_MAX))
    throw Error(ErrorCode::kUnsupported, "--decompose: a slab of " + std::to_string(bytes.size()) +
                                             " bytes exceeds one MPI message");
  MPI_Request req = MPI_REQUEST_NULL;
  if (rank_ + 1 < size_)
    MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_UNSIGNED_CHAR, rank_ + 1, kShift,
              MPI_COMM_WORLD, &req);
  std::vector<unsigned char> out;
  if (rank_ > 0) out = receive_bytes(rank_ - 1, kShift);
  MPI_Wait(&req, MPI_STATUS_IGNORE);
  return out;
}

void MpiSlabComm::receive_left(std::vector<unsigned char>& bytes) {
  if (rank_ > 0) bytes = receive_bytes(rank_ - 1, kRelay);
}

void MpiSlabComm::send_right(const std::vector<unsigned char>& bytes) {
  if (rank_ + 1 < size_)
    MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_UNSIGNED_CHAR, rank_ + 1, kRelay,
             MPI_COMM_WORLD);
}

}  // namespace hjtab::distributed
