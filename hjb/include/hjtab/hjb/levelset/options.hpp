// Level-set solver settings (scheme, dissipation, time integrator, CFL, output times) and the
// Summary every solve returns; enum/string pairs serve spec files and the CLI alike.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace hjtab::hjb::levelset {

enum class Scheme { kUpwind1, kEno2, kEno3, kWeno5 };  // one-sided spatial derivatives
// Lax-Friedrichs alpha as ToolboxLS's artificialDissipation*: GLF (at each node, over the costate
// range of the whole grid), LLF (the range of p_i local to the node), LLLF (all of p local), and
// the grid maximum of alpha as one constant per axis (more dissipative than any of them).
enum class Dissipation { kGlobal, kLocal, kLocalLocal, kGlobalMax };
enum class Integrator { kEuler, kRk2, kRk3 };          // TVD Runge-Kutta
enum class Boundary { kPeriodic, kExtrapolate, kExtrapolateAway };  // ghost cells per axis
enum class SetKind { kReachSet, kReachTube };  // BRS, or BRT (value only decreases)
// How a BRT keeps V from rising: ToolboxLS termRestrictUpdate (the rate clipped at 0 in every
// stage, air3D.m) or helperOC HJIPDE_solve's minVOverTime (V = min(V, V before) after each step).
enum class TubeMethod { kRestrictUpdate, kMinOverTime };
enum class Precision { kDouble, kFloat };

std::string_view to_string(Scheme v);
std::string_view to_string(Dissipation v);
std::string_view to_string(Integrator v);
std::string_view to_string(Boundary v);
std::string_view to_string(SetKind v);
std::string_view to_string(TubeMethod v);
std::string_view to_string(Precision v);
// Parsers accept the names above ("weno5", "eno2", "upwind1"/"eno1", "global"/"local"/"local_local"/
// "global_max", "euler",
// "rk2", "rk3", "periodic", "extrapolate", "extrapolate_away", "brs", "brt", "restrict_update",
// "min_over_time", "double", "float")
// and throw hjtab::Error(kInvalidArgument) naming `field` and the accepted values otherwise.
Scheme parse_scheme(std::string_view s, std::string_view field = "scheme");
Dissipation parse_dissipation(std::string_view s, std::string_view field = "dissipation");
Integrator parse_integrator(std::string_view s, std::string_view field = "integrator");
Boundary parse_boundary(std::string_view s, std::string_view field = "boundary");
SetKind parse_set_kind(std::string_view s, std::string_view field = "set");
TubeMethod parse_tube_method(std::string_view s, std::string_view field = "brt_method");
Precision parse_precision(std::string_view s, std::string_view field = "precision");
// Every name the parser of that enum accepts, in its order (spec readers list them when refusing).
std::vector<std::string> spellings(Scheme);
std::vector<std::string> spellings(Dissipation);
std::vector<std::string> spellings(Integrator);
std::vector<std::string> spellings(Boundary);
std::vector<std::string> spellings(SetKind);
std::vector<std::string> spellings(TubeMethod);
std::vector<std::string> spellings(Precision);

struct LevelSetOptions {
  Scheme scheme = Scheme::kWeno5;
  Dissipation dissipation = Dissipation::kGlobal;
  Integrator integrator = Integrator::kRk3;
  SetKind set = SetKind::kReachTube;
  TubeMethod tube = TubeMethod::kRestrictUpdate;
  Precision precision = Precision::kDouble;
  double cfl = 0.75;                 // dt = cfl / sum_k max_x alpha_k(x) / dx_k (ToolboxLS)
  double final_time = 1.0;           // horizon T (time to go); the solve runs tau from 0 to T
  std::vector<double> output_times;  // times to go to keep, ascending in [0, T]; empty: only T
  bool time_to_reach = false;        // also record the first tau at which V(x) <= 0
  int threads = 0;                   // OpenMP threads; 0: the OpenMP default
  // Called after every step (tau, T, steps so far); not part of the solve's result.
  void* progress_context = nullptr;
  void (*progress)(void* context, double tau, double final_time, std::size_t steps) = nullptr;

  // Ceres-style check: false with a message naming the field, the value and what is expected.
  bool is_valid(std::string* why) const;
  void validate() const;  // throws hjtab::Error(kInvalidArgument) with is_valid's message
};

struct LevelSetSummary {
  std::string model;
  std::size_t nodes = 0;
  std::size_t steps = 0;  // time steps (each of `stages` stages)
  int stages = 0;
  int threads = 0;
  double dt = 0.0;            // the CFL step (the last step before an output may be shorter)
  double wall_seconds = 0.0;  // time loop only
  double cpu_seconds = 0.0;   // process CPU time of the time loop, all threads
  double node_steps_per_second = 0.0;  // nodes x steps / wall_seconds
  double min_value = 0.0;              // of the final value function
  std::size_t negative_nodes = 0;      // nodes with V < 0 at the final time
  std::vector<double> alpha;           // per-axis Lax-Friedrichs bound (global max over the grid)
  std::string to_json() const;         // for Table metadata
};

}  // namespace hjtab::hjb::levelset
