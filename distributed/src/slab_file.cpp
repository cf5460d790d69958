// MPI-IO SlabFile: every rank writes its slabs of one temporary file, rank 0 renames it onto the
// target once all ranks have synced and closed it.
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <unistd.h>

#include "hjtab/distributed/mpi.hpp"
#include "hjtab/error.hpp"

namespace hjtab::distributed {
namespace {

constexpr std::size_t kMaxCall = std::size_t{1} << 30;  // bytes per MPI-IO call (int counts)

class MpiSlabFile final : public formats::SlabFile {
 public:
  explicit MpiSlabFile(const std::string& target) : target_(target) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    std::vector<char> name;
    if (rank_ == 0) {
      std::random_device rd;
      const std::string t = target + ".tmp" + std::to_string(::getpid()) + "-" +
                            std::to_string(rd() % 1000000u);
      name.assign(t.begin(), t.end());
    }
    int n = static_cast<int>(name.size());
    MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
    name.resize(static_cast<std::size_t>(n));
    MPI_Bcast(name.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD);
    temp_.assign(name.begin(), name.end());
    check(MPI_File_open(MPI_COMM_WORLD, temp_.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY,
                        MPI_INFO_NULL, &fh_),
          "cannot create the temporary file");
    open_ = true;
  }

  ~MpiSlabFile() override {
    if (open_) MPI_File_close(&fh_);
    if (!committed_ && rank_ == 0) std::remove(temp_.c_str());
  }

  void write_all(std::uint64_t offset, const unsigned char* data, std::size_t n) override {
    // Every rank makes the same number of collective calls: the largest rank's count.
    unsigned long long calls = (n + kMaxCall - 1) / kMaxCall, most = 0;
    MPI_Allreduce(&calls, &most, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
    for (unsigned long long c = 0; c < most; ++c) {
      const std::size_t at = std::min(n, static_cast<std::size_t>(c) * kMaxCall);
      const std::size_t len = std::min(kMaxCall, n - at);
      check(MPI_File_write_at_all(fh_, static_cast<MPI_Offset>(offset + at), data + at,
                                  static_cast<int>(len), MPI_BYTE, MPI_STATUS_IGNORE),
            "write failed");
    }
  }

  void write(std::uint64_t offset, const unsigned char* data, std::size_t n) override {
    for (std::size_t at = 0; at < n; at += kMaxCall)
      check(MPI_File_write_at(fh_, static_cast<MPI_Offset>(offset + at), data + at,
                              static_cast<int>(std::min(kMaxCall, n - at)), MPI_BYTE,
                              MPI_STATUS_IGNORE),
            "write failed");
  }

  void commit() override {
    check(MPI_File_sync(fh_), "flush failed");
    open_ = false;
    check(MPI_File_close(&fh_), "close failed");
    int ok = 1;
    if (rank_ == 0) ok = std::rename(temp_.c_str(), target_.c_str()) == 0;
    MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (!ok) throw RankError(ErrorCode::kIo, target_ + ": cannot rename " + temp_ + " onto it");
    committed_ = true;
  }

 private:
  void check(int rc, const char* what) const {
    if (rc == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, text, &len);
    throw RankError(ErrorCode::kIo, target_ + ": rank " + std::to_string(rank_) + ": " + what +
                                        " (" + temp_ + "): " +
                                        std::string(text, static_cast<std::size_t>(len)));
  }

  std::string target_, temp_;
  MPI_File fh_{};
  int rank_ = 0;
  bool open_ = false, committed_ = false;
};

}  // namespace

std::unique_ptr<formats::SlabFile> open_slab_file(const std::string& target) {
  return std::make_unique<MpiSlabFile>(target);
}

}  // namespace hjtab::distributed
