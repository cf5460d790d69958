// hjtab::Error: the one exception type of the offline code; the CLI turns it into one line and the
// exit code of its class (cli/src/exit_codes.hpp).
// Messages name the file, the field, the value found and what was expected.
#pragma once
#include <stdexcept>
#include <string>

namespace hjtab {

enum class ErrorCode {
  kInvalidArgument,  // a bad value passed in code or on the command line
  kInvalidSpec,      // a bad field in a spec or scenario file
  kIo,               // a file that cannot be read or written
  kFormat,           // a file whose contents are malformed or corrupted
  kUnsupported,      // a valid request this build cannot serve
  kNumerical,        // a solve or a bound check that failed
};

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

// An Error that one MPI rank meets alone (its disk, a checkpoint it cannot read): the job must
// abort, not leave the other ranks waiting in the next collective; `hjtab build` under mpirun
// aborts with the code of its class. Outside MPI it is an Error like any other.
class RankError : public Error {
 public:
  using Error::Error;
};

}  // namespace hjtab
