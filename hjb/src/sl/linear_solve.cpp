// Policy evaluation: UMFPACK LU where its memory estimate fits the limit, else BiCGSTAB (Eigen).
#include "hjtab/hjb/linear_solve.hpp"

#include <umfpack.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include "hjtab/error.hpp"

namespace hjtab::hjb {
namespace {

// Returns false when the factorisation's estimated peak memory exceeds the limit.
bool solve_umfpack(std::size_t n, const std::vector<int>& rows, const std::vector<int>& cols,
                   const std::vector<double>& vals, const std::vector<double>& rhs,
                   std::vector<double>& x, double memory_limit, double flop_limit, bool forced) {
  const int ni = static_cast<int>(n), nz = static_cast<int>(rows.size());
  std::vector<int> ap(n + 1), ai(rows.size());
  std::vector<double> ax(rows.size());
  if (umfpack_di_triplet_to_col(ni, ni, nz, rows.data(), cols.data(), vals.data(), ap.data(),
                                ai.data(), ax.data(), nullptr) != UMFPACK_OK)
    throw Error(ErrorCode::kNumerical, "UMFPACK: cannot assemble the policy matrix");
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  umfpack_di_defaults(control);
  void* symbolic = nullptr;
  if (umfpack_di_symbolic(ni, ni, ap.data(), ai.data(), ax.data(), &symbolic, control, info) !=
      UMFPACK_OK)
    throw Error(ErrorCode::kNumerical, "UMFPACK: symbolic analysis failed");
  const double bytes = info[UMFPACK_PEAK_MEMORY_ESTIMATE] * info[UMFPACK_SIZE_OF_UNIT];
  // The symbolic flop estimate catches 3-D grids, whose LU fill makes a factorisation take minutes.
  if (!forced && (bytes > memory_limit || info[UMFPACK_FLOPS_ESTIMATE] > flop_limit)) {
    umfpack_di_free_symbolic(&symbolic);
    return false;
  }
  void* numeric = nullptr;
  const int status =
      umfpack_di_numeric(ap.data(), ai.data(), ax.data(), symbolic, &numeric, control, info);
  umfpack_di_free_symbolic(&symbolic);
  if (status != UMFPACK_OK) {
    if (numeric) umfpack_di_free_numeric(&numeric);
    if (!forced && status == UMFPACK_ERROR_out_of_memory) return false;
    throw Error(ErrorCode::kNumerical, "UMFPACK: numeric factorisation failed, status " +
                                           std::to_string(status));
  }
  const int solved = umfpack_di_solve(UMFPACK_A, ap.data(), ai.data(), ax.data(), x.data(),
                                      rhs.data(), numeric, control, info);
  umfpack_di_free_numeric(&numeric);
  if (solved != UMFPACK_OK)
    throw Error(ErrorCode::kNumerical, "UMFPACK: solve failed, status " + std::to_string(solved));
  return true;
}

void solve_bicgstab(std::size_t n, const std::vector<int>& rows, const std::vector<int>& cols,
                    const std::vector<double>& vals, const std::vector<double>& rhs,
                    std::vector<double>& x, double tolerance) {
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
  std::vector<Eigen::Triplet<double, int>> triplets;
  triplets.reserve(rows.size());
  for (std::size_t e = 0; e < rows.size(); ++e) triplets.emplace_back(rows[e], cols[e], vals[e]);
  Matrix a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  a.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::BiCGSTAB<Matrix, Eigen::DiagonalPreconditioner<double>> solver;
  solver.setTolerance(tolerance);
  solver.setMaxIterations(static_cast<Eigen::Index>(std::max<std::size_t>(1000, n / 10)));
  solver.compute(a);
  const Eigen::Map<const Eigen::VectorXd> b(rhs.data(), static_cast<Eigen::Index>(n));
  Eigen::Map<Eigen::VectorXd> guess(x.data(), static_cast<Eigen::Index>(n));
  const Eigen::VectorXd sol = solver.solveWithGuess(b, guess);
  if (solver.info() != Eigen::Success && !(solver.error() < 1e3 * tolerance))
    throw Error(ErrorCode::kNumerical,
                "BiCGSTAB: policy evaluation did not converge (relative residual " +
                    std::to_string(solver.error()) + " after " +
                    std::to_string(solver.iterations()) + " iterations)");
  guess = sol;
}

}  // namespace

std::string solve_policy_system(std::size_t n, const std::vector<int>& rows,
                                const std::vector<int>& cols, const std::vector<double>& vals,
                                const std::vector<double>& rhs, std::vector<double>& x,
                                const SolverOptions& options) {
  if (options.linear_solver != LinearSolver::kBicgstab &&
      solve_umfpack(n, rows, cols, vals, rhs, x, options.direct_memory_limit, options.direct_flop_limit,
                    options.linear_solver == LinearSolver::kUmfpack))
    return "umfpack";
  solve_bicgstab(n, rows, cols, vals, rhs, x, options.linear_tolerance);
  return "bicgstab";
}

}  // namespace hjtab::hjb
