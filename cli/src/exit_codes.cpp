// The exception in flight as an exit code and one line (exit_codes.hpp).
#include "exit_codes.hpp"

#include <exception>
#include <filesystem>
#include <ios>
#include <new>

namespace hjtab::cli {

Failure current_failure() {
  try {
    throw;
  } catch (const Error& e) {
    return {exit_code(e.code()), "error", e.what()};
  } catch (const std::bad_alloc&) {
    return {kExitOutOfMemory, "error", "out of memory (std::bad_alloc)"};
  } catch (const std::filesystem::filesystem_error& e) {  // the standard library's own I/O errors
    return {kExitIo, "error", e.what()};
  } catch (const std::ios_base::failure& e) {
    return {kExitIo, "error", e.what()};
  } catch (const std::exception& e) {
    return {kExitInternal, "internal error", e.what()};
  } catch (...) {
    return {kExitInternal, "internal error", "an exception that is not a std::exception"};
  }
}

const char* const kExitCodesHelp =
    "Exit codes (docs/cli.md):\n"
    "  0  success\n"
    "  2  usage: the command line does not parse (unknown subcommand or flag, missing argument,\n"
    "     a value of the wrong type)\n"
    "  3  bad input: a value, spec, scenario or file refused (a field, the layout, a checksum,\n"
    "     an unknown model, a limit such as --max-memory)\n"
    "  4  I/O: a file that cannot be opened, read, written or renamed (a full disk)\n"
    "  5  goal not met: the job ran and wrote its outputs, but a simulate mission failed (a\n"
    "     collision, a goal missed) or a trajectory stopped at --t-max before the target\n"
    "  6  numerical: a solve, a NaN or an error bound failed (nothing written)\n"
    " 70  internal error (a bug: please report it)\n"
    " 71  out of memory";

}  // namespace hjtab::cli
