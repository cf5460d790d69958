// Temporary-then-rename file writing with fsync, shared by every writer in formats/.
#include "hjtab/formats/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

#include "hjtab/error.hpp"

namespace hjtab::formats {

namespace {
[[noreturn]] void io_error(const std::filesystem::path& p, const std::string& what) {
  throw Error(ErrorCode::kIo, p.string() + ": " + what + ": " + std::strerror(errno));
}
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  std::random_device rd;
  const auto tag = std::to_string(rd() % 1000000u);
  temp_ = target_;
  temp_ += ".tmp" + std::to_string(::getpid()) + "-" + tag;
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) io_error(target_, "cannot create temporary file " + temp_.string());
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::write(std::span<const unsigned char> bytes) {
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) io_error(target_, "write failed");
}

void AtomicFile::write_at(std::uint64_t offset, std::span<const unsigned char> bytes) {
  if (std::fseek(file_, static_cast<long>(offset), SEEK_SET) != 0) io_error(target_, "seek failed");
  write(bytes);
}

void AtomicFile::commit() {
  if (committed_) return;
  if (file_) {
    if (std::fflush(file_) != 0 || ::fsync(fileno(file_)) != 0) io_error(target_, "flush failed");
    if (std::fclose(file_) != 0) {
      file_ = nullptr;
      io_error(target_, "close failed");
    }
    file_ = nullptr;
  }
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) io_error(target_, "cannot rename " + temp_.string());
  committed_ = true;
}

}  // namespace hjtab::formats
