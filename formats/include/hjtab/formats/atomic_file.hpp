// AtomicFile: write to a temporary name beside the target, then rename, so a crash never leaves a
// torn file. Without commit() the destructor removes the temporary and the target is untouched.
#pragma once
#include <cstdio>
#include <filesystem>
#include <functional>
#include <span>
#include <string>

namespace hjtab::formats {

// Refuses, before any work, an output file that cannot be written: the path is a directory, its
// parent folder is missing or not a folder, or a file cannot be created there. Throws hjtab::Error
// (kIo) with one line that says what to do. Creates nothing (a probe file is removed at once).
void check_output_path(const std::filesystem::path& target);
// The same for an output folder that the command creates: it may exist (as a folder), else its
// nearest existing ancestor must be a folder in which we can create entries.
void check_output_dir(const std::filesystem::path& dir);

// Removes `target.tmp<pid>-<tag>` files that a killed writer of this target left (pid not alive).
// Returns how many were removed. AtomicFile calls it before it creates its own temporary.
std::size_t remove_stale_temporaries(const std::filesystem::path& target);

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
  // Flushes, fsyncs and renames onto the target. `verify`, when given, runs on the synced
  // temporary before the rename and throws to refuse it (the target then stays as it was).
  void commit(const std::function<void(const std::filesystem::path&)>& verify = {});

 private:
  std::filesystem::path target_, temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

}  // namespace hjtab::formats
