// Registration of the hjtab subcommands; each lives in its own cmd_*.cpp.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace hjtab::cli {

// A subcommand's work, run after parsing; it throws hjtab::Error on failure.
using Action = std::function<void()>;

// Each cmd_*.cpp registers itself with a file-scope `const CommandRegistrar r{"name", fn};`, so a
// new subcommand is one new file (cli/CMakeLists.txt globs src/*.cpp). Subcommands are added to
// the app in the order of their names.
using RegisterFn = void (*)(CLI::App& app, Action& action);
struct CommandRegistrar {
  CommandRegistrar(const char* name, RegisterFn fn);
};
void register_all(CLI::App& app, Action& action);

// Thrown by a subcommand that ends with a result other than success, not an error (e.g.
// `trajectory` stopping at its time limit: kExitGoalNotMet of exit_codes.hpp); main prints
// "hjtab: MESSAGE" (nothing when empty: the command has said why) and returns code.
struct ExitStatus {
  int code;
  std::string message;
};

// The command line as typed, recorded in the provenance of files we write.
const std::string& command_line();

}  // namespace hjtab::cli
