// hjtab: the command-line front end. One clear line and an exit code by class on any error.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "hjtab/version.hpp"

#include <map>

namespace hjtab::cli {
namespace {
std::string g_command_line;
std::map<std::string, RegisterFn>& registry() {
  static std::map<std::string, RegisterFn> r;  // function-local: safe from static-init order
  return r;
}
}  // namespace
const std::string& command_line() { return g_command_line; }
CommandRegistrar::CommandRegistrar(const char* name, RegisterFn fn) { registry()[name] = fn; }
void register_all(CLI::App& app, Action& action) {
  for (const auto& [name, fn] : registry()) fn(app, action);
}
}  // namespace hjtab::cli

int main(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) {
    if (i) hjtab::cli::g_command_line += ' ';
    hjtab::cli::g_command_line += argv[i];
  }
  CLI::App app{"hjtab: value-function tables for attainable-set MPC (build, compress, convert, query)"};
  app.set_version_flag("--version", std::string("hjtab ") + hjtab::kVersion);
  app.require_subcommand(1);
  app.footer(hjtab::cli::kExitCodesHelp);
  // A parse error is one line too, and exit 2 (CLI11's own codes are 100 and up).
  app.failure_message([](const CLI::App* top, const CLI::Error& e) {
    std::string help = "hjtab";  // the subcommand typed, for its own --help
    for (const CLI::App* s = top; s && !s->get_subcommands().empty();
         s = s->get_subcommands().front())
      help += " " + s->get_subcommands().front()->get_name();
    return std::string("hjtab: usage: ") + e.what() + " (" + help + " --help)\n";
  });
  hjtab::cli::Action action;
  hjtab::cli::register_all(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, the version or the usage line
    return code == 0 ? hjtab::cli::kExitOk : hjtab::cli::kExitUsage;
  }
  try {
    if (action) action();
  } catch (const hjtab::cli::ExitStatus& e) {
    if (!e.message.empty()) std::fprintf(stderr, "hjtab: %s\n", e.message.c_str());
    return e.code;
  } catch (...) {
    const hjtab::cli::Failure f = hjtab::cli::current_failure();
    std::fprintf(stderr, "hjtab: %s: %s\n", f.kind, f.message.c_str());
    return f.code;
  }
  return hjtab::cli::kExitOk;
}
