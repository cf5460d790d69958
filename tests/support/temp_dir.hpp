// A temporary directory removed at the end of a test, and small file helpers.
#pragma once
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace hjtab::test {

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "hjtab-test-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) std::abort();
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::vector<unsigned char> read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

inline void write_bytes(const std::filesystem::path& p, const std::vector<unsigned char>& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// Bytes copied into 64-byte aligned storage, as hjt_open_buffer requires (8-byte at least).
struct AlignedBytes {
  explicit AlignedBytes(const std::vector<unsigned char>& b) : words((b.size() + 7) / 8 + 1) {
    std::copy(b.begin(), b.end(), reinterpret_cast<unsigned char*>(words.data()));
    size = b.size();
  }
  unsigned char* data() { return reinterpret_cast<unsigned char*>(words.data()); }
  std::vector<double> words;
  std::size_t size;
};

}  // namespace hjtab::test
