// One scratch file per fuzz process for the readers that need a path (libhdf5, matio): each input
// is written there, read back through the path, and the folder is removed at exit.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace hjtab::fuzz {

class ScratchFile {
 public:
  explicit ScratchFile(const char* name) {
    // /dev/shm keeps the per-input write in memory where it exists.
    std::string tmpl =
        access("/dev/shm", W_OK) == 0 ? "/dev/shm/hjtab-fuzz-XXXXXX" : "/tmp/hjtab-fuzz-XXXXXX";
    if (!mkdtemp(tmpl.data())) std::abort();
    dir_ = tmpl;
    path_ = dir_ + "/" + name;
  }
  ~ScratchFile() {
    std::remove(path_.c_str());
    rmdir(dir_.c_str());
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  const std::string& write(const std::uint8_t* data, std::size_t size) const {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (!f) std::abort();
    if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
    if (std::fclose(f) != 0) std::abort();
    return path_;
  }

 private:
  std::string dir_, path_;
};

}  // namespace hjtab::fuzz
