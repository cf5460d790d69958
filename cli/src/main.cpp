// hjtab: the command-line front end. One clear line and a non-zero exit on any error.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "hjtab/error.hpp"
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
  hjtab::cli::Action action;
  hjtab::cli::register_all(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (action) action();
  } catch (const hjtab::cli::ExitStatus& e) {
    std::fprintf(stderr, "hjtab: %s\n", e.message.c_str());
    return e.code;
  } catch (const hjtab::Error& e) {
    std::fprintf(stderr, "hjtab: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hjtab: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
