// The options of `hjtab build`, shared by the one-process build (cmd_build.cpp) and the MPI one
// (build_mpi.cpp); the build itself is hjtab::pipeline.
#pragma once
#include <string>
#include <vector>

#include "commands.hpp"
#include "hjtab/pipeline/build.hpp"

namespace hjtab::cli {

struct BuildArgs {
  std::string spec, out;
  std::vector<std::string> overrides;
  int threads = 0;
  bool resume = false;
  bool quiet = false;
  bool float32 = false;
  bool decompose = false;
  double max_memory = 0;  // bytes one situation's solve may need (--max-memory; 0: unchecked)
};

inline pipeline::BuildOptions build_options(const BuildArgs& a) {
  return {a.out, a.resume, a.float32, a.threads, command_line()};
}

#if HJTAB_HAVE_MPI
// `hjtab build` under mpirun with more than one rank; false when the job has one rank.
bool build_mpi(const BuildArgs& a);
#endif

}  // namespace hjtab::cli
