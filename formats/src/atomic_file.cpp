// Temporary-then-rename file writing with fsync, shared by every writer in formats/.
#include "hjtab/formats/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <random>

#include "hjtab/error.hpp"

namespace hjtab::formats {

namespace fs = std::filesystem;

namespace {
[[noreturn]] void io_error(const fs::path& p, const std::string& what) {
  throw Error(ErrorCode::kIo, p.string() + ": " + what + ": " + std::strerror(errno));
}

fs::path parent_of(const fs::path& p) {
  const fs::path parent = p.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

// Creates and removes a probe file in `dir`; errno is kept on failure. The name is unique per
// process and try, so ranks of one job on a shared folder cannot collide.
bool can_create_in(const fs::path& dir) {
  std::random_device rd;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const fs::path probe = dir / (".hjtab-probe-" + std::to_string(::getpid()) + "-" +
                                  std::to_string(rd() % 1000000000u));
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd >= 0) {
      ::close(fd);
      ::unlink(probe.c_str());
      return true;
    }
    if (errno != EEXIST) return false;
  }
  return false;
}

[[noreturn]] void refuse(const fs::path& p, const std::string& what) {
  throw Error(ErrorCode::kIo, p.string() + ": " + what);
}
}  // namespace

void check_output_path(const fs::path& target) {
  std::error_code ec;
  if (target.empty()) refuse(target, "empty output path");
  if (fs::is_directory(target, ec))
    refuse(target, "is a directory; give a file name, e.g. " + (target / "out").string() +
                       target.extension().string());
  const fs::path parent = parent_of(target);
  const auto st = fs::status(parent, ec);
  if (!fs::exists(st))
    refuse(target, "the folder " + parent.string() + " does not exist; create it first (mkdir -p " +
                       parent.string() + ")");
  if (!fs::is_directory(st)) refuse(target, parent.string() + " is not a folder");
  if (!can_create_in(parent))
    refuse(target, "cannot create files in " + parent.string() + " (" + std::strerror(errno) +
                       "); choose a writable folder");
}

void check_output_dir(const fs::path& dir) {
  std::error_code ec;
  if (dir.empty()) refuse(dir, "empty output folder");
  const auto st = fs::status(dir, ec);
  fs::path base = dir;
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) refuse(dir, "exists and is not a folder; give a folder name");
  } else {
    base = fs::absolute(dir, ec);
    while (base.has_relative_path() && !fs::exists(base, ec)) base = base.parent_path();
    if (!fs::is_directory(base, ec))
      refuse(dir, base.string() + " is not a folder, so the output folder cannot be created there");
  }
  if (!can_create_in(base))
    refuse(dir, "cannot create files in " + base.string() + " (" + std::strerror(errno) +
                    "); choose a writable folder");
}

std::size_t remove_stale_temporaries(const fs::path& target) {
  const std::string prefix = target.filename().string() + ".tmp";
  std::error_code ec;
  std::size_t removed = 0;
  for (fs::directory_iterator it(parent_of(target), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    // The rest must be <pid>-<digits>, the pattern AtomicFile makes, optionally followed by
    // libzip's own temporary suffix (.XXXXXX, mkstemp) of an npz being closed; else not ours.
    std::string rest = name.substr(prefix.size());
    if (const auto dot = rest.find('.'); dot != std::string::npos) {
      const std::string tail = rest.substr(dot + 1);
      if (tail.size() != 6 || !std::all_of(tail.begin(), tail.end(),
                                           [](unsigned char c) { return std::isalnum(c) != 0; }))
        continue;
      rest.resize(dot);
    }
    const auto dash = rest.find('-');
    if (dash == 0 || dash == std::string::npos || dash + 1 == rest.size() ||
        rest.find_first_not_of("0123456789-") != std::string::npos ||
        rest.find('-', dash + 1) != std::string::npos)
      continue;
    const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours
    std::error_code rm;
    if (fs::is_regular_file(it->symlink_status(rm)) && fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  remove_stale_temporaries(target_);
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
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    io_error(target_, "write failed");
}

void AtomicFile::write_at(std::uint64_t offset, std::span<const unsigned char> bytes) {
  if (std::fseek(file_, static_cast<long>(offset), SEEK_SET) != 0) io_error(target_, "seek failed");
  write(bytes);
}

void AtomicFile::commit(const std::function<void(const fs::path&)>& verify) {
  if (committed_) return;
  if (file_) {
    // fsync on our descriptor also flushes what a library wrote to the same inode by its path.
    if (std::fflush(file_) != 0 || ::fsync(fileno(file_)) != 0) io_error(target_, "flush failed");
    if (std::fclose(file_) != 0) {
      file_ = nullptr;
      io_error(target_, "close failed");
    }
    file_ = nullptr;
  }
  if (verify) verify(temp_);
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    io_error(target_, "cannot rename " + temp_.string());
  committed_ = true;
}

}  // namespace hjtab::formats
