// The solver registry behind `solver = "NAME"` in a spec. A new solver (the level-set solver of
// issue 4) adds one line to kSolvers with its validate and solve functions.
#include "hjtab/error.hpp"
#include "hjtab/hjb/spec.hpp"

namespace hjtab::hjb {

namespace detail {
void validate_semi_lagrangian(const std::string& toml, const std::string& source);
Table solve_semi_lagrangian_spec(const std::string& toml, const std::string& source,
                                 const Grid& grid, const SolveObserver& observer);
MemoryEstimate memory_semi_lagrangian(const std::string& toml, const std::string& source,
                                      const Grid& grid);
MemoryEstimate memory_levelset(const std::string& toml, const std::string& source,
                               const Grid& grid);
void validate_levelset(const std::string& toml, const std::string& source);
Table solve_levelset_spec(const std::string& toml, const std::string& source, const Grid& grid,
                          const SolveObserver& observer);
}  // namespace detail

namespace {
const SolverEntry kSolvers[] = {
    {"semi_lagrangian", &detail::validate_semi_lagrangian, &detail::solve_semi_lagrangian_spec,
     &detail::memory_semi_lagrangian},
    {"levelset", &detail::validate_levelset, &detail::solve_levelset_spec,
     &detail::memory_levelset},
};
}  // namespace

const SolverEntry& find_solver(const std::string& name, const std::string& source) {
  std::string known;
  for (const auto& s : kSolvers) {
    if (name == s.name) return s;
    known += (known.empty() ? "\"" : ", \"") + std::string(s.name) + "\"";
  }
  throw Error(ErrorCode::kInvalidSpec,
              source + ": field 'solver': found \"" + name + "\", expected one of " + known);
}

}  // namespace hjtab::hjb
