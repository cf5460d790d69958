// Policy evaluation for policy iteration: the sparse system (I - beta P) V = c of one policy,
// solved by UMFPACK, or by BiCGSTAB where the factorisation would not fit the memory limit.
#pragma once
#include <string>
#include <vector>

#include "hjtab/hjb/problem.hpp"

namespace hjtab::hjb {

// Triplets (row, col, value) of an n x n matrix; duplicates are summed. `x` holds the initial
// guess and receives the solution. Returns the solver used ("umfpack" or "bicgstab").
std::string solve_policy_system(std::size_t n, const std::vector<int>& rows,
                                const std::vector<int>& cols, const std::vector<double>& vals,
                                const std::vector<double>& rhs, std::vector<double>& x,
                                const SolverOptions& options);

}  // namespace hjtab::hjb
