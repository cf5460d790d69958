// The exit codes of hjtab, one per error class: the only place that maps an error to a number
// (main, the MPI abort path and the commands that end with a result other than success use it).
// Documented in `hjtab --help` (kExitCodesHelp), README.md and docs/cli.md.
#pragma once
#include <string>

#include "hjtab/error.hpp"

namespace hjtab::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 2,         // the command line does not parse (CLI11): unknown flag, no argument
  kExitBadInput = 3,      // a value, spec, scenario or file refused: field, layout, checksum, limit
  kExitIo = 4,            // a file that cannot be opened, read, written or renamed (disk full)
  kExitGoalNotMet = 5,    // the job ran and wrote its outputs, but missed its goal
  kExitNumerical = 6,     // a solve, a NaN or an error bound that failed: nothing written
  kExitInternal = 70,     // a bug: an exception not of hjtab's classes (sysexits' EX_SOFTWARE)
  kExitOutOfMemory = 71,  // std::bad_alloc (sysexits' EX_OSERR)
};

// -Werror=switch here: a new ErrorCode without its exit code does not compile.
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic error "-Wswitch"
#endif
constexpr int exit_code(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:  // a refused value: on the command line or in a file
    case ErrorCode::kInvalidSpec:
    case ErrorCode::kFormat:
    case ErrorCode::kUnsupported:  // a valid request this build or --max-memory refuses
      return kExitBadInput;
    case ErrorCode::kIo:
      return kExitIo;
    case ErrorCode::kNumerical:
      return kExitNumerical;
  }
  return kExitInternal;  // not reached: an out-of-range ErrorCode value
}
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
static_assert(exit_code(ErrorCode::kInvalidSpec) == 3 && exit_code(ErrorCode::kIo) == 4 &&
              exit_code(ErrorCode::kNumerical) == 6);

// The exception in flight (call inside a catch block only): its exit code and what to print as
// "hjtab: KIND: MESSAGE" (KIND "error", or "internal error" for a bug).
struct Failure {
  int code;
  const char* kind;
  std::string message;
};
Failure current_failure();

// The footer of `hjtab --help`.
extern const char* const kExitCodesHelp;

}  // namespace hjtab::cli
