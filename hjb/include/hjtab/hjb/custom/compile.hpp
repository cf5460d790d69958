// Native code for custom models: the dynamics trees written as C, compiled by the system C
// compiler into a shared object cached by hash, and loaded with dlopen.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "hjtab/hjb/custom/compiled_model.hpp"
#include "hjtab/hjb/custom/expr.hpp"

namespace hjtab::hjb::custom {

// The C source defining
//   void hjtab_f(const double* x, const double* u, const double* d, const double* p, double* dx)
// with dx[i] = f[i], each tree written operation for operation (no reassociation, no folding).
std::string generate_c(const std::vector<ExprPtr>& f);

// Where compiled models are cached: $HJTAB_MODEL_CACHE, else $XDG_CACHE_HOME/hjtab/models, else
// $HOME/.cache/hjtab/models.
std::string model_cache_dir();

// The compiler: $HJTAB_CC when set, else `cc`, else `gcc`; its flags and its --version line.
struct Compiler {
  std::string command;  // e.g. "cc -O2 -fPIC -shared -ffp-contract=off -fno-math-errno"
  std::string version;
};
// Throws hjtab::Error (kUnsupported) naming what was tried and `apt-get install -y gcc`.
// find_compiler asks once per process (and $HJTAB_CC value); probe_compiler runs it each time.
Compiler find_compiler(const std::string& what);
Compiler probe_compiler(const std::string& what);

struct LoadedModel {
  CompiledDynamics f = nullptr;
  std::shared_ptr<void> library;
  std::string hash;        // XXH3-64 of source, compiler command and version, 16 hex digits
  std::string path;        // the shared object
  bool cache_hit = false;  // loaded without compiling
  double seconds = 0.0;    // lookup + compile + load
};
// Compiles `c_source` (or finds it in the cache) and loads hjtab_f. `what` prefixes messages.
LoadedModel compile_and_load(const std::string& c_source, const std::string& what);

}  // namespace hjtab::hjb::custom
