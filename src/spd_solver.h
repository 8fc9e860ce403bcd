// The one sparse SPD solver layer of the library (private header): every method that solves
// A X = B with a sparse symmetric positive definite A and a few right-hand-side columns goes
// through SpdSolver, so CG, CHOLMOD and the fallback between them exist once.
//
// CG: Jacobi-preconditioned, warm-started, one serial Eigen CG per column with the columns in
// parallel (the library builds with EIGEN_DONT_PARALLELIZE): the threads synchronise once per
// solve; row-parallel products inside CG synchronise every iteration and stalled by an order of
// magnitude whenever another process held a core.
// Fallback policy: a CG solve that misses its tolerance within its cap, or returns non-finite
// values, is redone by Cholesky.
// Cholesky: CHOLMOD's simplicial LDL^T; the symbolic analysis is done once per solver object,
// since callers keep the pattern fixed.
#pragma once

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <string>

#include "meshdenoise/errors.h"
#include "meshdenoise/linear_solver.h"

namespace meshdenoise::detail {

struct SpdSolverOptions {
  LinearSolver method = LinearSolver::ConjugateGradient;
  double cg_tolerance = 1e-6;  ///< per column: |b - A x| <= tolerance |b|
  int cg_max_iterations = 2000;
  const char* who = "linear solve";  ///< names the system in errors
};

struct SpdSolveReport {
  int cg_iterations = 0;  ///< summed over the columns (0 if CG was not used)
  bool factorised = false;  ///< solved by Cholesky (chosen, or as the fallback)
};

class SpdSolver {
 public:
  explicit SpdSolver(SpdSolverOptions options) : options_(options) {}

  /// Solves A X = B; A symmetric with both triangles stored, its pattern the same on every call.
  /// X holds the warm start on entry (same shape as B) and the solution on return.
  template <class Mat, class Rhs, class Sol>
  SpdSolveReport solve(const Mat& A, const Rhs& B, Sol& X) {
    SpdSolveReport report;
    if (options_.method == LinearSolver::ConjugateGradient) {
      bool converged = true;
      report.cg_iterations = solve_columns_cg(A, B, X, converged);
      if (converged && X.allFinite()) return report;
    }
    factorize(A);
    X = ldlt_.solve(Eigen::MatrixXd(B));
    report.factorised = true;
    return report;
  }

  /// Factorises A (for solve_factored), reusing the symbolic analysis of earlier calls.
  /// Throws InvalidMeshError naming the system if A is not positive definite.
  template <class Mat>
  void factorize(const Mat& A) {
    colmajor_ = A;
    if (!analysed_) {
      ldlt_.analyzePattern(colmajor_);
      analysed_ = true;
    }
    ldlt_.factorize(colmajor_);
    if (ldlt_.info() != Eigen::Success)
      throw InvalidMeshError(std::string(options_.who) + ": the system could not be factorised");
  }

  /// A^-1 B with the factorisation of the last factorize().
  Eigen::MatrixXd solve_factored(const Eigen::MatrixXd& B) const { return ldlt_.solve(B); }

 private:
  template <class Mat, class Rhs, class Sol>
  int solve_columns_cg(const Mat& A, const Rhs& B, Sol& X, bool& all_converged) const {
    const int cols = static_cast<int>(B.cols());
    int iterations[3] = {0, 0, 0};
    bool converged[3] = {true, true, true};
#pragma omp parallel for schedule(dynamic, 1)
    for (int c = 0; c < cols; ++c) {
      Eigen::ConjugateGradient<Mat, Eigen::Lower | Eigen::Upper> cg;
      cg.setTolerance(options_.cg_tolerance);
      cg.setMaxIterations(options_.cg_max_iterations);
      cg.compute(A);
      const Eigen::VectorXd b = B.col(c), guess = X.col(c);
      X.col(c) = cg.solveWithGuess(b, guess);
      iterations[c] = static_cast<int>(cg.iterations());
      converged[c] = cg.info() == Eigen::Success;
    }
    int total = 0;
    all_converged = true;
    for (int c = 0; c < cols; ++c) {
      total += iterations[c];
      all_converged = all_converged && converged[c];
    }
    return total;
  }

  SpdSolverOptions options_;
  Eigen::SparseMatrix<double> colmajor_;
  Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  bool analysed_ = false;
};

}  // namespace meshdenoise::detail
