// The compile cache of custom models: a shared object per XXH3 hash of (C source, compiler
// command, compiler version), built under a temporary name and renamed, so a crash or a
// concurrent build never leaves a torn file; loaded with dlopen.
#include <dlfcn.h>
#include <unistd.h>
#include <xxhash.h>

#include <atomic>
#include <map>
#include <mutex>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include "hjtab/error.hpp"
#include "hjtab/hjb/custom/compile.hpp"

namespace hjtab::hjb::custom {

namespace {

constexpr const char* kFlags = "-O2 -fPIC -shared -ffp-contract=off -fno-math-errno";

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs `cmd` in the shell; returns its exit status and its output (stdout and stderr).
int run(const std::string& cmd, std::string& output) {
  output.clear();
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) output.append(buf, n);
  const int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string hex(std::uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::shared_ptr<void> open_library(const std::string& path, std::string& error) {
  void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* e = ::dlerror();
    error = e ? e : "dlopen failed";
    return nullptr;
  }
  return std::shared_ptr<void>(h, [](void* p) { ::dlclose(p); });
}

}  // namespace

std::string model_cache_dir() {
  if (const char* d = std::getenv("HJTAB_MODEL_CACHE"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d)
    return (std::filesystem::path(d) / "hjtab" / "models").string();
  if (const char* d = std::getenv("HOME"); d && *d)
    return (std::filesystem::path(d) / ".cache" / "hjtab" / "models").string();
  return (std::filesystem::temp_directory_path() / "hjtab-models").string();
}

Compiler find_compiler(const std::string& what) {
  // Asked once per process and $HJTAB_CC value: a cache hit then costs only the dlopen.
  static std::mutex mutex;
  static std::map<std::string, Compiler> known;
  const char* env = std::getenv("HJTAB_CC");
  const std::string key = env ? env : "";
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = known.find(key); it != known.end()) return it->second;
  }
  const Compiler found = probe_compiler(what);
  std::lock_guard<std::mutex> lock(mutex);
  return known[key] = found;
}

Compiler probe_compiler(const std::string& what) {
  std::vector<std::string> tried;
  if (const char* cc = std::getenv("HJTAB_CC"); cc && *cc)
    tried.push_back(cc);
  else
    tried = {"cc", "gcc"};
  std::string out, shown;
  for (const auto& c : tried) {
    if (run(c + " --version", out) == 0 && !out.empty()) {
      return {c + " " + kFlags, out.substr(0, out.find('\n'))};
    }
    shown += (shown.empty() ? "" : ", ") + c;
  }
  throw Error(ErrorCode::kUnsupported,
              what + ": no working C compiler to compile the custom model (tried " + shown +
                  (std::getenv("HJTAB_CC") ? " from $HJTAB_CC" : "") +
                  "); install one with `apt-get install -y gcc`, or set HJTAB_CC");
}

LoadedModel compile_and_load(const std::string& c_source, const std::string& what) {
#ifdef HJTAB_NO_CUSTOM_SOLVERS  // the fuzz build: no compiler run per input
  throw Error(ErrorCode::kUnsupported,
              what + ": this build compiles no custom models (HJTAB_NO_CUSTOM_SOLVERS)");
#endif
  const auto start = std::chrono::steady_clock::now();
  const Compiler cc = find_compiler(what);
  const std::string key = c_source + '\0' + cc.command + '\0' + cc.version;
  LoadedModel m;
  m.hash = hex(XXH3_64bits(key.data(), key.size()));
  const std::filesystem::path dir = model_cache_dir();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw Error(ErrorCode::kIo, what + ": cannot create the model cache " + dir.string() + " (" +
                                    ec.message() +
                                    "); set HJTAB_MODEL_CACHE to a writable folder");
  const std::filesystem::path so = dir / ("hjtab_model_" + m.hash + ".so");
  m.path = so.string();
  std::string error;
  if (std::filesystem::exists(so, ec)) m.library = open_library(so.string(), error);
  m.cache_hit = m.library != nullptr;
  if (!m.library) {
    static std::atomic<unsigned> counter{0};
    const std::string tag = ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    const std::filesystem::path c = dir / ("hjtab_model_" + m.hash + tag + ".c");
    const std::filesystem::path tmp = dir / ("hjtab_model_" + m.hash + tag + ".so");
    {
      std::ofstream o(c, std::ios::binary);
      o << c_source;
      if (!o.flush())
        throw Error(ErrorCode::kIo, what + ": cannot write " + c.string() +
                                        "; set HJTAB_MODEL_CACHE to a writable folder");
    }
    std::string out;
    const int status =
        run(cc.command + " -o " + quote(tmp.string()) + " " + quote(c.string()) + " -lm", out);
    if (status != 0) {
      std::filesystem::remove(c, ec);
      std::filesystem::remove(tmp, ec);
      throw Error(ErrorCode::kUnsupported, what + ": the C compiler failed on the generated model (" +
                                               cc.command + ", exit " + std::to_string(status) +
                                               "): " + out.substr(0, 2000));
    }
    std::filesystem::rename(tmp, so, ec);  // atomic: a reader sees the old file or the whole new one
    if (ec) {
      std::filesystem::remove(tmp, ec);
      throw Error(ErrorCode::kIo, what + ": cannot place " + so.string() + " in the model cache");
    }
    std::filesystem::rename(c, dir / ("hjtab_model_" + m.hash + ".c"), ec);  // kept to read
    m.library = open_library(so.string(), error);
    if (!m.library)
      throw Error(ErrorCode::kUnsupported, what + ": cannot load the compiled model " +
                                               so.string() + ": " + error);
  }
  m.f = reinterpret_cast<CompiledDynamics>(::dlsym(m.library.get(), "hjtab_f"));
  if (!m.f)
    throw Error(ErrorCode::kFormat, what + ": " + so.string() +
                                        " has no hjtab_f (a foreign file in the model cache?)");
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return m;
}

}  // namespace hjtab::hjb::custom
