// Build specs (docs/spec.md): a TOML file with a model, a grid, a problem, solver settings and
// parameter sweeps, expanded into typified situations that any registered solver can solve.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "hjtab/hjb/problem.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::hjb {

// The most situations a set may hold: the .hjt reader's HJT_MAX_SITUATIONS (hjb does not include
// the runtime; cli/src/cmd_build.cpp asserts the two agree).
inline constexpr std::size_t kMaxSituations = std::size_t{1} << 24;

// One typified situation: its sweep parameters and its complete spec (TOML text, sweeps applied).
struct SituationSpec {
  std::vector<double> parameters;
  std::string toml;
  std::uint64_t hash = 0;  // FNV-1a of `toml`, so a resumed build only reuses identical work
};

struct BuildPlan {
  std::string source;  // file name, for messages
  std::string solver;  // "semi_lagrangian" (default) or another registered solver
  Grid grid;
  std::vector<std::string> parameter_names;  // sweep keys, in sweep order
  std::vector<SituationSpec> situations;     // the product of the sweeps, first sweep slowest
  std::string metadata_json;                 // model, problem, solver, sweeps (for the TableSet)
  double outside_slope = 0.0;
};

// Parses `text` (from `source`), applies overrides "key.path=value" (a TOML value; bare words are
// strings; `a.b[1]` indexes an array), expands the sweeps, and validates every situation with
// its solver. Throws hjtab::Error (kInvalidSpec) naming the source, the field, the value found
// and what is allowed.
// max_memory_bytes > 0: every situation's estimated peak memory (its solve plus the tables the
// set keeps) is checked against it before anything is solved or allocated (kInvalidArgument).
BuildPlan plan_build(const std::string& text, const std::string& source,
                     const std::vector<std::string>& overrides = {}, double max_memory_bytes = 0);

// "8.0 TiB", "23.4 GiB", "512 B": a byte count for messages.
std::string format_bytes(double bytes);

// Solves situation k of the plan. The Table's metadata_json holds the solve summary.
Table solve_situation(const BuildPlan& plan, std::size_t k, const SolveObserver& observer = {});

// The slope the built set declares beyond its grid: the plan's, raised to the steepest that a
// situation's solver stored in its metadata ("outside_slope"; 1/K for times, the Lipschitz
// constant for costs).
double set_outside_slope(const BuildPlan& plan, const TableSet& set);
// The same from the situations' metadata JSON alone (a set written by slabs).
double set_outside_slope(const BuildPlan& plan, const std::vector<std::string>& situation_metadata);

// Adds to a solved situation's metadata what every builder records: the spec hash (for --resume)
// and the situation's parameters by name.
void stamp_situation(const BuildPlan& plan, std::size_t k, Table& table);

// A solve's estimated peak memory and what it is made of, e.g. "grid 1e+12 nodes x 97 B".
struct MemoryEstimate {
  double bytes = 0.0;
  std::string detail;
};

// Solver registry for `solver = "NAME"`. A solver validates and solves one situation's TOML text,
// and estimates its memory from the text and the grid alone (no allocation proportional to it).
// The built-in list (src/spec/solvers.cpp) is the hook a new solver adds its line to.
struct SolverEntry {
  const char* name;
  void (*validate)(const std::string& situation_toml, const std::string& source);
  Table (*solve)(const std::string& situation_toml, const std::string& source, const Grid& grid,
                 const SolveObserver& observer);
  MemoryEstimate (*memory)(const std::string& situation_toml, const std::string& source,
                           const Grid& grid);
};
const SolverEntry& find_solver(const std::string& name, const std::string& source);

std::uint64_t fnv1a64(const std::string& text);

}  // namespace hjtab::hjb
