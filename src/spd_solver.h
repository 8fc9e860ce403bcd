// The one sparse SPD solver layer of the library (private header): every method that solves
// A X = B with a sparse symmetric positive definite A and a few right-hand-side columns goes
// through SpdSolver, so CG, CHOLMOD and the fallback between them exist once.
//
// CG: Jacobi-preconditioned and warm-started, the (at most three) columns advanced together so
// that each iteration reads A once for all of them. Per column it is exactly Eigen's
// ConjugateGradient: the same start, recurrences, stopping test |r|^2 < max(tol^2 |b|^2, DBL_MIN)
// and iteration count; a converged column stops moving while the others go on. Rows are
// processed in fixed blocks, in parallel, and every sum is taken block by block in a fixed
// order, so the result does not depend on the number of threads. The threads meet three times
// per iteration, at passes that each stream the whole of A or of the vectors.
// Fallback policy: a CG solve that misses its tolerance within its cap, or returns non-finite
// values, is redone by Cholesky.
// Cholesky: CHOLMOD's simplicial LDL^T; the symbolic analysis is done once per solver object,
// since callers keep the pattern fixed.
#pragma once

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <stdexcept>
#include <limits>
#include <string>
#include <vector>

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
  /// X holds the warm start on entry (same shape as B) and the solution on return. A is an
  /// Eigen compressed sparse matrix (either storage order: it is symmetric), B at most 3 columns.
  template <class Mat, class Rhs, class Sol>
  SpdSolveReport solve(const Mat& A, const Rhs& B, Sol& X) {
    SpdSolveReport report;
    if (options_.method == LinearSolver::ConjugateGradient && B.cols() <= 3) {
      bool converged = true;
      report.cg_iterations = solve_cg(A, B, X, converged);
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
  static constexpr Eigen::Index kBlock = 2048;  // rows per block of the fixed-order sums
  using Rows3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

  template <class Mat, class Rhs, class Sol>
  int solve_cg(const Mat& A, const Rhs& B, Sol& X, bool& all_converged) {
    const Eigen::Index n = A.rows();
    const int cols = static_cast<int>(B.cols());
    b_.setZero(n, 3);
    x_.setZero(n, 3);
    b_.leftCols(cols) = B;
    x_.leftCols(cols) = X;
    const int total = cg3(A, cols, all_converged);
    X = x_.leftCols(cols);
    return total;
  }

  // Runs f(begin, end, sums) on fixed blocks of rows in parallel, each block adding into its own
  // six zeroed sums, then adds the blocks in order.
  template <class Fn>
  std::array<double, 6> blocked_sums(Eigen::Index n, Fn&& f) {
    const Eigen::Index blocks = (n + kBlock - 1) / kBlock;
    partial_.assign(static_cast<size_t>(blocks) * 6, 0.0);
#pragma omp parallel for schedule(static)
    for (Eigen::Index k = 0; k < blocks; ++k)
      f(k * kBlock, std::min(n, (k + 1) * kBlock), partial_.data() + 6 * k);
    std::array<double, 6> sum{};
    for (Eigen::Index k = 0; k < blocks; ++k)
      for (int c = 0; c < 6; ++c) sum[static_cast<size_t>(c)] += partial_[static_cast<size_t>(6 * k + c)];
    return sum;
  }

  // Jacobi-preconditioned CG on the first `cols` columns of b_, x_ (n x 3, row-major); the
  // other columns are zero and stay inactive.
  template <class Mat>
  int cg3(const Mat& A, int cols, bool& all_converged) {
    if (!A.isCompressed()) throw std::logic_error("SpdSolver: CG needs a compressed matrix");
    using StorageIndex = typename Mat::StorageIndex;
    const Eigen::Index n = A.rows();
    const StorageIndex* __restrict outer = A.outerIndexPtr();
    const StorageIndex* __restrict inner = A.innerIndexPtr();
    const double* __restrict val = A.valuePtr();
    r_.resize(n, 3);
    p_.resize(n, 3);
    q_.resize(n, 3);
    inv_diag_.resize(n);
    double* __restrict x = x_.data();
    double* __restrict r = r_.data();
    double* __restrict p = p_.data();
    double* __restrict q = q_.data();
    const double* __restrict b = b_.data();
    double* __restrict dinv = inv_diag_.data();

    // r = b - A x; |b|^2, |r|^2; the inverse diagonal, 1 where it is zero (as Eigen's
    // DiagonalPreconditioner).
    auto sums = blocked_sums(n, [&](Eigen::Index begin, Eigen::Index end, double* out) {
      double bb[3] = {0, 0, 0}, rr[3] = {0, 0, 0};
      for (Eigen::Index i = begin; i < end; ++i) {
        double a[3] = {0, 0, 0}, d = 0;
        for (StorageIndex k = outer[i]; k < outer[i + 1]; ++k) {
          const Eigen::Index j = inner[k];
          const double v = val[k];
          if (j == i) d = v;
          for (int c = 0; c < 3; ++c) a[c] += v * x[3 * j + c];
        }
        dinv[i] = d != 0 ? 1.0 / d : 1.0;
        for (int c = 0; c < 3; ++c) {
          const double bi = b[3 * i + c], ri = bi - a[c];
          r[3 * i + c] = ri;
          bb[c] += bi * bi;
          rr[c] += ri * ri;
        }
      }
      for (int c = 0; c < 3; ++c) {
        out[c] = bb[c];
        out[3 + c] = rr[c];
      }
    });
    double threshold[3] = {0, 0, 0}, abs_new[3] = {0, 0, 0};
    double alpha[3] = {0, 0, 0}, beta[3] = {0, 0, 0}, z_on[3] = {0, 0, 0};
    bool active[3] = {false, false, false};
    int iterations[3] = {0, 0, 0};
    for (int c = 0; c < cols; ++c) {
      const double rhs_norm2 = sums[static_cast<size_t>(c)];
      if (rhs_norm2 == 0) {
        for (Eigen::Index i = 0; i < n; ++i) x[3 * i + c] = 0;
        continue;
      }
      threshold[c] = std::max(options_.cg_tolerance * options_.cg_tolerance * rhs_norm2,
                              std::numeric_limits<double>::min());
      active[c] = !(sums[static_cast<size_t>(3 + c)] < threshold[c]);
      z_on[c] = active[c] ? 1.0 : 0.0;
    }
    // p = M^-1 r, abs_new = r . p; inactive columns keep p = 0 and alpha = 0 throughout.
    sums = blocked_sums(n, [&](Eigen::Index begin, Eigen::Index end, double* out) {
      double rz[3] = {0, 0, 0};
      for (Eigen::Index i = begin; i < end; ++i)
        for (int c = 0; c < 3; ++c) {
          const double z = z_on[c] * (dinv[i] * r[3 * i + c]);
          p[3 * i + c] = z;
          rz[c] += r[3 * i + c] * z;
        }
      for (int c = 0; c < 3; ++c) out[c] = rz[c];
    });
    for (int c = 0; c < 3; ++c) abs_new[c] = sums[static_cast<size_t>(c)];

    int count = 0;
    while (count < options_.cg_max_iterations && (active[0] || active[1] || active[2])) {
      // q = A p; p . q
      sums = blocked_sums(n, [&](Eigen::Index begin, Eigen::Index end, double* out) {
        double pq[3] = {0, 0, 0};
        for (Eigen::Index i = begin; i < end; ++i) {
          double a0 = 0, a1 = 0, a2 = 0;
          for (StorageIndex k = outer[i]; k < outer[i + 1]; ++k) {
            const double* pj = p + 3 * static_cast<Eigen::Index>(inner[k]);
            const double v = val[k];
            a0 += v * pj[0];
            a1 += v * pj[1];
            a2 += v * pj[2];
          }
          q[3 * i] = a0;
          q[3 * i + 1] = a1;
          q[3 * i + 2] = a2;
          pq[0] += p[3 * i] * a0;
          pq[1] += p[3 * i + 1] * a1;
          pq[2] += p[3 * i + 2] * a2;
        }
        for (int c = 0; c < 3; ++c) out[c] = pq[c];
      });
      for (int c = 0; c < 3; ++c) alpha[c] = active[c] ? abs_new[c] / sums[static_cast<size_t>(c)] : 0.0;
      // r -= alpha q; |r|^2, r . M^-1 r (an inactive column has alpha = 0 and is not read)
      sums = blocked_sums(n, [&](Eigen::Index begin, Eigen::Index end, double* out) {
        const double al0 = alpha[0], al1 = alpha[1], al2 = alpha[2];
        double rr0 = 0, rr1 = 0, rr2 = 0, rz0 = 0, rz1 = 0, rz2 = 0;
        for (Eigen::Index i = begin; i < end; ++i) {
          const double d = dinv[i];
          const double r0 = r[3 * i] - al0 * q[3 * i];
          const double r1 = r[3 * i + 1] - al1 * q[3 * i + 1];
          const double r2 = r[3 * i + 2] - al2 * q[3 * i + 2];
          r[3 * i] = r0;
          r[3 * i + 1] = r1;
          r[3 * i + 2] = r2;
          rr0 += r0 * r0;
          rr1 += r1 * r1;
          rr2 += r2 * r2;
          rz0 += r0 * (d * r0);
          rz1 += r1 * (d * r1);
          rz2 += r2 * (d * r2);
        }
        out[0] = rr0;
        out[1] = rr1;
        out[2] = rr2;
        out[3] = rz0;
        out[4] = rz1;
        out[5] = rz2;
      });
      for (int c = 0; c < 3; ++c) {
        if (!active[c]) continue;
        if (sums[static_cast<size_t>(c)] < threshold[c]) {
          active[c] = false;  // converged: x takes this last step, p stops
          z_on[c] = 0;
          beta[c] = 0;
          iterations[c] = count;
          continue;
        }
        beta[c] = sums[static_cast<size_t>(3 + c)] / abs_new[c];
        abs_new[c] = sums[static_cast<size_t>(3 + c)];
      }
      // x += alpha p; p = M^-1 r + beta p (a finished column: p = 0, so its x stops).
      {
        const double al0 = alpha[0], al1 = alpha[1], al2 = alpha[2];
        const double be0 = beta[0], be1 = beta[1], be2 = beta[2];
        const double on0 = z_on[0], on1 = z_on[1], on2 = z_on[2];
#pragma omp parallel for schedule(static)
        for (Eigen::Index i = 0; i < n; ++i) {
          const double d = dinv[i];
          const double p0 = p[3 * i], p1 = p[3 * i + 1], p2 = p[3 * i + 2];
          x[3 * i] += al0 * p0;
          x[3 * i + 1] += al1 * p1;
          x[3 * i + 2] += al2 * p2;
          p[3 * i] = on0 * (d * r[3 * i]) + be0 * p0;
          p[3 * i + 1] = on1 * (d * r[3 * i + 1]) + be1 * p1;
          p[3 * i + 2] = on2 * (d * r[3 * i + 2]) + be2 * p2;
        }
      }
      ++count;
    }
    all_converged = true;
    int total = 0;
    for (int c = 0; c < cols; ++c) {
      if (active[c]) {  // hit the cap
        iterations[c] = count;
        all_converged = false;
      }
      total += iterations[c];
    }
    return total;
  }

  SpdSolverOptions options_;
  Rows3 b_, x_, r_, p_, q_;  // CG work arrays, kept across solves
  Eigen::VectorXd inv_diag_;
  std::vector<double> partial_;
  Eigen::SparseMatrix<double> colmajor_;
  Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  bool analysed_ = false;
};

}  // namespace meshdenoise::detail
