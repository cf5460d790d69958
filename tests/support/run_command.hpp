// Runs a shell command and returns its exit code and output, for end-to-end tests of the CLI.
#pragma once
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace hjtab::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout, or stdout and stderr together with merge_stderr
};

inline CommandResult run_command(const std::string& command, bool merge_stderr = true) {
  CommandResult r;
  const std::string full = command + (merge_stderr ? " 2>&1" : "");
  std::FILE* p = popen(full.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string cli() { return HJTAB_CLI_PATH; }

}  // namespace hjtab::test
