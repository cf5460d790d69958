// AtomicFile: write to a temporary name beside the target, then rename, so a crash never leaves a torn file.
// Without commit() the destructor removes the temporary and the target is untouched.
#pragma once
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>

namespace hjtab::formats {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);  // throws hjtab::Error (kIo)
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Path of the temporary file, for libraries that want to open it themselves (HDF5, matio).
  const std::filesystem::path& temporary_path() const { return temp_; }
  void write(std::span<const unsigned char> bytes);  // appends; throws on a short write
  void write_at(std::uint64_t offset, std::span<const unsigned char> bytes);
  // Flushes, fsyncs and renames onto the target.
  void commit();

 private:
  std::filesystem::path target_, temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

}  // namespace hjtab::formats
