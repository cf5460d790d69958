// Dubins car (v = 1, |omega| <= 1) minimum-time tables to the disk r = 0.3 about the origin, built
// through `hjtab build` by both solvers, for the query --gradient/--control and trajectory tests.
#pragma once
#include <fstream>
#include <string>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace hjtab::test {

// Semi-Lagrangian (Heun feet), heading axis [-pi, pi): heading pi lies on the periodic seam.
inline const char* kDubinsSl = R"(solver = "semi_lagrangian"
[model]
name = "dubins"
v = 1.0
wmax = 1.0
[grid]
axes = [
  { name = "x", lo = -2.0, hi = 2.0, n = 41 },
  { name = "y", lo = -2.0, hi = 2.0, n = 41 },
  { name = "psi", lo = -3.141592653589793, hi = 3.141592653589793, n = 32, periodic = true },
]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.3 }
store = "time"
[solver_options]
foot = "heun"
controls = [5]
)";

// Level set, time to reach, heading axis [0, 2 pi).
inline const char* kDubinsLevelSet = R"(solver = "levelset"
[grid]
axes = [
  { name = "x", lo = -2.0, hi = 2.0, n = 41 },
  { name = "y", lo = -2.0, hi = 2.0, n = 41 },
  { name = "psi", lo = 0.0, hi = 6.283185307179586, n = 32, periodic = true },
]
[levelset]
model = "dubins"
model_params = { v = 1.0, w_max = 1.0 }
final_time = 5.0
time_to_reach = true
target = { shape = "cylinder", center = [0.0, 0.0, 0.0], radius = 0.3, ignore = ["psi"] }
)";

// Builds `spec` into DIR/NAME.hjt and returns the path ("" when the build failed).
inline std::string build_table(const TempDir& dir, const std::string& name, const char* spec) {
  const std::string toml = (dir / (name + ".toml")).string(),
                    out = (dir / (name + ".hjt")).string();
  std::ofstream(toml) << spec;
  // One thread: on a loaded shared machine OpenMP's spinning threads make this solve 6x slower.
  return run_command("OMP_NUM_THREADS=1 " + cli() + " build " + toml + " -o " + out).exit_code == 0
             ? out
             : "";
}

}  // namespace hjtab::test
