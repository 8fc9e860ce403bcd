// The one sparse SPD solver layer of the library (private header): every method that solves
// A X = B with a sparse symmetric positive definite A and a few right-hand-side columns goes
// through SpdSolver, so CG, CHOLMOD and the fallback between them exist once.
//
// CG: warm-started, preconditioned by the diagonal (Jacobi) or by an incomplete Cholesky factor
// (SpdSolverOptions::preconditioner). With Jacobi, per column it is exactly Eigen's
// ConjugateGradient: the same start, recurrences, stopping test |r|^2 < max(tol^2 |b|^2, DBL_MIN)
// and iteration count; a converged column stops moving while others go on. The columns of a
// group advance together, so each iteration reads A once for all of them. Systems of
// kRowParallelRows rows or more: one group whose passes are split over the threads, which then
// share each read of A (twice the bandwidth of one core here). Smaller ones: the columns split
// over the threads ({0, 1} and {2} on two), which meet once per solve. At 13K rows (fandisk) the
// two paths take the same time, at 17-29K (block, sharp_sphere, nicolo) and 69K (bunny-0.2:
// cad 2.0 -> 1.5 s) the row split wins on two idle threads, so the bound lies between. Sums are
// taken over fixed blocks of rows in order, so results depend neither on the number of threads
// nor on the path.
// Fallback policy: a CG solve that misses its tolerance within its cap, or returns non-finite
// values, is redone by Cholesky (for a fixed matrix, that factorisation then serves every later
// solve).
// Cholesky: CholmodFactor (supernodal factor where it pays, simplicial solves); the symbolic
// analysis is done once per solver object, since callers keep the pattern fixed.
#pragma once

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <omp.h>
#include <algorithm>
#include <array>
#include <stdexcept>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "incomplete_cholesky.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/linear_solver.h"
#include "cholmod_factor.h"
#include "huge_pages.h"

namespace meshdenoise::detail {

struct SpdSolverOptions {
  LinearSolver method = LinearSolver::ConjugateGradient;
  double cg_tolerance = 1e-6;  ///< per column: |b - A x| <= tolerance |b|
  int cg_max_iterations = 2000;
  const char* who = "linear solve";  ///< names the system in errors
  /// Incomplete Cholesky (refactorised on every solve) needs A as Eigen::SparseMatrix<double,
  /// RowMajor, int>; Automatic chooses it from kIncompleteCholeskyRows rows on.
  CgPreconditioner preconditioner = CgPreconditioner::Jacobi;
  /// The matrix is the same on every solve: the incomplete Cholesky factor is computed once, and
  /// after a CG that falls back to Cholesky every later solve uses that one factorisation.
  bool fixed_matrix = false;
};

struct SpdSolveReport {
  int cg_iterations = 0;  ///< summed over the columns (0 if CG was not used)
  bool factorised = false;  ///< solved by Cholesky (chosen, or as the fallback)
};

class SpdSolver {
 public:
  /// From this many rows one group of columns with its passes split over the threads, below
  /// the columns split over the threads (see the header comment; tests check both paths).
  static constexpr Eigen::Index kRowParallelRows = 20000;

  explicit SpdSolver(SpdSolverOptions options) : options_(options), factor_(options.who) {}

  /// For solvers whose accuracy follows an outer iteration (ASO's N-step).
  void set_cg_tolerance(double tolerance) { options_.cg_tolerance = tolerance; }

  /// Solves A X = B; A symmetric with both triangles stored, its pattern the same on every call.
  /// X holds the warm start on entry (same shape as B) and the solution on return. A is an
  /// Eigen compressed sparse matrix (either storage order: it is symmetric), B at most 3 columns.
  template <class Mat, class Rhs, class Sol>
  SpdSolveReport solve(const Mat& A, const Rhs& B, Sol& X) {
    SpdSolveReport report;
    // A fixed matrix whose CG fell back once keeps that factorisation for every later solve.
    if (options_.method == LinearSolver::ConjugateGradient && B.cols() <= 3 && !fixed_factor_) {
      bool converged = true;
      report.cg_iterations = solve_cg(A, B, X, converged);
      if (converged && X.allFinite()) return report;
    }
    if (!fixed_factor_) factorize(A);
    fixed_factor_ = options_.fixed_matrix;
    X = factor_.solve(Eigen::MatrixXd(B));
    report.factorised = true;
    return report;
  }

  /// Factorises A (for solve_factored), reusing the symbolic analysis of earlier calls.
  /// Throws InvalidMeshError naming the system if A is not positive definite.
  template <class Mat>
  void factorize(const Mat& A) {
    colmajor_ = A;
    factor_.factorize(colmajor_);
  }

  /// A^-1 B with the factorisation of the last factorize().
  Eigen::MatrixXd solve_factored(const Eigen::MatrixXd& B) const { return factor_.solve(B); }
  /// The same for B n x 3, into X (n x 3 row-major, sized), without a temporary.
  void solve_factored(
      const Eigen::MatrixXd& B,
      Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> X) const {
    factor_.solve(B, X);
  }

 private:
  static constexpr Eigen::Index kBlock = 2048;  // rows per block of the sums
  // One group of columns solved together by one thread: its own n x NC row-major arrays.
  struct Group {
    int first = 0, count = 0;  // columns first .. first + count of B
    const double* b = nullptr;  // n x count row-major: B and X themselves when they have that
    double* x = nullptr;        // layout, else b_copy and x_copy
    std::vector<double> b_copy, x_copy, r, p, q, partial;
    int iterations[3] = {0, 0, 0};
    bool converged[3] = {true, true, true};
  };

  template <class Mat, class Rhs, class Sol>
  int solve_cg(const Mat& A, const Rhs& B, Sol& X, bool& all_converged) {
    if (!A.isCompressed()) throw std::logic_error("SpdSolver: CG needs a compressed matrix");
    const Eigen::Index n = A.rows();
    const int cols = static_cast<int>(B.cols());
    constexpr bool ichol_type = std::is_same_v<Mat, IncompleteCholesky::Matrix>;
    const bool ichol = options_.preconditioner == CgPreconditioner::IncompleteCholesky ||
                       (ichol_type && options_.preconditioner == CgPreconditioner::Automatic &&
                        n >= kIncompleteCholeskyRows);
    if (ichol) {
      if constexpr (ichol_type) {
        if (!ichol_.analysed()) ichol_.analyse(A);
        if (!options_.fixed_matrix || !ichol_factorised_) ichol_.factorise(A);
        ichol_factorised_ = true;
      } else {
        throw std::logic_error("SpdSolver: incomplete Cholesky needs a row-major int matrix");
      }
    } else {
      // Inverse diagonal, 1 where it is zero (as Eigen's DiagonalPreconditioner).
      inv_diag_.resize(n);
#pragma omp parallel for schedule(static)
      for (Eigen::Index i = 0; i < n; ++i) {
        double d = 0;
        for (auto k = A.outerIndexPtr()[i]; k < A.outerIndexPtr()[i + 1]; ++k)
          if (A.innerIndexPtr()[k] == i) {  // a compressed row holds each column once
            d = A.valuePtr()[k];
            break;
          }
        inv_diag_(i) = d != 0 ? 1.0 / d : 1.0;
      }
    }
    // Large systems: one group, its passes over the rows in parallel (the threads then share
    // each read of A, which at this size comes from memory, and a pass is long enough that a
    // preempted thread costs little). Small ones: the columns split over the threads, one group
    // each, which meet once per solve. Results are the same either way (cg_group).
    const int threads = omp_in_parallel() ? 1 : std::max(1, omp_get_max_threads());
    const bool row_parallel = threads > 1 && n >= kRowParallelRows;
    std::vector<std::pair<int, int>> split;  // (first column, count) per group
    if (threads == 1 || cols <= 1 || row_parallel) split = {{0, cols}};
    else if (cols == 2) split = {{0, 1}, {1, 1}};
    else if (threads == 2) split = {{0, 2}, {2, 1}};
    else split = {{0, 1}, {1, 1}, {2, 1}};
    const int groups = static_cast<int>(split.size());
    groups_.resize(split.size());
    for (int g = 0; g < groups; ++g) {
      groups_[static_cast<size_t>(g)].first = split[static_cast<size_t>(g)].first;
      groups_[static_cast<size_t>(g)].count = split[static_cast<size_t>(g)].second;
    }
    // One group over all three columns of row-major B and X works on them in place.
    constexpr bool rows3 = Rhs::ColsAtCompileTime == 3 && Sol::ColsAtCompileTime == 3 &&
                           (Rhs::Flags & Eigen::RowMajorBit) && (Sol::Flags & Eigen::RowMajorBit) &&
                           std::is_same_v<typename Rhs::Scalar, double> &&
                           std::is_same_v<typename Sol::Scalar, double>;
    bool in_place = false;
    if constexpr (rows3) in_place = groups == 1;
    all_converged = true;
    int total = 0;
    auto run_group = [&](int g) {
      Group& G = groups_[static_cast<size_t>(g)];
      if (in_place) {
        if constexpr (rows3) {
          G.b = B.data();
          G.x = X.data();
        }
      } else {
        const size_t size = static_cast<size_t>(n) * static_cast<size_t>(G.count);
        G.b_copy.resize(size);
        G.x_copy.resize(size);
        for (Eigen::Index i = 0; i < n; ++i)
          for (int c = 0; c < G.count; ++c) {
            G.b_copy[static_cast<size_t>(i * G.count + c)] = B(i, G.first + c);
            G.x_copy[static_cast<size_t>(i * G.count + c)] = X(i, G.first + c);
          }
        G.b = G.b_copy.data();
        G.x = G.x_copy.data();
      }
      if (G.count == 1) cg_group<1>(A, G, row_parallel, ichol);
      else if (G.count == 2) cg_group<2>(A, G, row_parallel, ichol);
      else cg_group<3>(A, G, row_parallel, ichol);
    };
    if (groups == 1) {
      run_group(0);
    } else {
#pragma omp parallel for schedule(static, 1) num_threads(groups)
      for (int g = 0; g < groups; ++g) run_group(g);
    }
    for (const Group& G : groups_)
      for (int c = 0; c < G.count; ++c) total += G.iterations[c];
    for (const Group& G : groups_)
      for (int c = 0; c < G.count; ++c) {
        all_converged = all_converged && G.converged[c];
        if (!in_place)
          for (Eigen::Index i = 0; i < n; ++i)
            X(i, G.first + c) = G.x[static_cast<size_t>(i * G.count + c)];
      }
    return total;
  }

  // Runs f(begin, end, out) on the fixed blocks of kBlock rows, in parallel when `parallel`, each
  // block writing its 2 NC partial sums to out; returns the sums of the blocks taken in order.
  // The result depends on neither the threads nor `parallel`.
  template <int NC, class Fn>
  static std::array<double, 2 * NC> blocked(Eigen::Index n, bool parallel,
                                            std::vector<double>& partial, Fn&& f) {
    const Eigen::Index blocks = (n + kBlock - 1) / kBlock;
    partial.assign(static_cast<size_t>(blocks) * 2 * NC, 0.0);
    double* out = partial.data();
#pragma omp parallel for schedule(static) if (parallel)
    for (Eigen::Index k = 0; k < blocks; ++k)
      f(k * kBlock, std::min(n, (k + 1) * kBlock), out + 2 * NC * k);
    std::array<double, 2 * NC> sum{};
    for (Eigen::Index k = 0; k < blocks; ++k)
      for (int c = 0; c < 2 * NC; ++c) sum[static_cast<size_t>(c)] += out[2 * NC * k + c];
    return sum;
  }

  // Preconditioned CG (Jacobi or incomplete Cholesky) on the NC columns of one group, its
  // passes over the rows in parallel when `parallel`. Per column the operations and their order
  // are those of a single-column solve, and sums go block by block, so neither the grouping nor
  // the threads change a result.
  // With `ichol` the preconditioner is the incomplete Cholesky factor: z = (L L^T)^-1 r in its
  // own pass after the residual's, instead of the diagonal folded into the other passes.
  template <int NC, class Mat>
  void cg_group(const Mat& A, Group& G, bool parallel, bool ichol) const {
    using StorageIndex = typename Mat::StorageIndex;
    const Eigen::Index n = A.rows();
    const StorageIndex* __restrict outer = A.outerIndexPtr();
    const StorageIndex* __restrict inner = A.innerIndexPtr();
    const double* __restrict val = A.valuePtr();
    const size_t size = static_cast<size_t>(n) * NC;
    resize_with_huge_pages(G.r, size);
    resize_with_huge_pages(G.p, size);
    resize_with_huge_pages(G.q, size);
    double* __restrict x = G.x;
    double* __restrict r = G.r.data();
    double* __restrict p = G.p.data();
    double* __restrict q = G.q.data();
    // z = M^-1 r (incomplete Cholesky) lives in q, which is dead from the residual update on
    double* z = q;
    const double* __restrict b = G.b;
    const double* __restrict dinv = inv_diag_.data();
    std::vector<double>& partial = G.partial;

    // r = b - A x; |b|^2, |r|^2.
    auto sums = blocked<NC>(n, parallel, partial, [&](Eigen::Index begin, Eigen::Index end, double* out) {
      double bb[NC] = {}, rr[NC] = {};
      for (Eigen::Index i = begin; i < end; ++i) {
        double a[NC] = {};
        for (StorageIndex k = outer[i]; k < outer[i + 1]; ++k) {
          const double* xj = x + NC * static_cast<Eigen::Index>(inner[k]);
          const double v = val[k];
          for (int c = 0; c < NC; ++c) a[c] += v * xj[c];
        }
        for (int c = 0; c < NC; ++c) {
          const double bi = b[NC * i + c], ri = bi - a[c];
          r[NC * i + c] = ri;
          bb[c] += bi * bi;
          rr[c] += ri * ri;
        }
      }
      for (int c = 0; c < NC; ++c) {
        out[c] = bb[c];
        out[NC + c] = rr[c];
      }
    });
    double threshold[NC] = {}, abs_new[NC] = {}, alpha[NC] = {}, beta[NC] = {}, on[NC] = {};
    bool active[NC] = {};
    for (int c = 0; c < NC; ++c) {
      G.iterations[c] = 0;
      G.converged[c] = true;
      const double bb = sums[static_cast<size_t>(c)], rr = sums[static_cast<size_t>(NC + c)];
      if (bb == 0) {
        for (Eigen::Index i = 0; i < n; ++i) x[NC * i + c] = 0;
        continue;
      }
      threshold[c] = std::max(options_.cg_tolerance * options_.cg_tolerance * bb,
                              std::numeric_limits<double>::min());
      active[c] = !(rr < threshold[c]);
      on[c] = active[c] ? 1.0 : 0.0;
    }
    // p = M^-1 r, abs_new = r . p; a column not active keeps p = 0 and alpha = 0.
    if (ichol) {
      const std::array<double, NC> rz = ichol_.solve<NC>(r, z, parallel);
      bool all_on = true;
      for (int c = 0; c < NC; ++c) all_on = all_on && on[c] == 1.0;
      if (all_on) {  // p = 1 z = z: take z's array as p's (q's old one is dead), no pass
        G.p.swap(G.q);
        p = G.p.data();
        q = z = G.q.data();
      } else {
#pragma omp parallel for schedule(static) if (parallel)
        for (Eigen::Index i = 0; i < n; ++i)
          for (int c = 0; c < NC; ++c) p[NC * i + c] = on[c] * z[NC * i + c];
      }
      for (int c = 0; c < NC; ++c) abs_new[c] = rz[static_cast<size_t>(c)];
    } else {
    sums = blocked<NC>(n, parallel, partial, [&](Eigen::Index begin, Eigen::Index end, double* out) {
      double rz[NC] = {};
      for (Eigen::Index i = begin; i < end; ++i)
        for (int c = 0; c < NC; ++c) {
          const double z = on[c] * (dinv[i] * r[NC * i + c]);
          p[NC * i + c] = z;
          rz[c] += r[NC * i + c] * z;
        }
      for (int c = 0; c < NC; ++c) out[c] = rz[c];
    });
    for (int c = 0; c < NC; ++c) abs_new[c] = sums[static_cast<size_t>(c)];
    }
    auto any_active = [&] {
      bool any = false;
      for (int c = 0; c < NC; ++c) any = any || active[c];
      return any;
    };
    int count = 0;
    while (count < options_.cg_max_iterations && any_active()) {
      // q = A p; p . q
      sums = blocked<NC>(n, parallel, partial, [&](Eigen::Index begin, Eigen::Index end, double* out) {
        double pq[NC] = {};
        for (Eigen::Index i = begin; i < end; ++i) {
          double a[NC] = {};
          for (StorageIndex k = outer[i]; k < outer[i + 1]; ++k) {
            const double* pj = p + NC * static_cast<Eigen::Index>(inner[k]);
            const double v = val[k];
            for (int c = 0; c < NC; ++c) a[c] += v * pj[c];
          }
          for (int c = 0; c < NC; ++c) {
            q[NC * i + c] = a[c];
            pq[c] += p[NC * i + c] * a[c];
          }
        }
        for (int c = 0; c < NC; ++c) out[c] = pq[c];
      });
      for (int c = 0; c < NC; ++c)
        alpha[c] = active[c] ? abs_new[c] / sums[static_cast<size_t>(c)] : 0.0;
      // r -= alpha q; |r|^2, r . M^-1 r (Jacobi; incomplete Cholesky takes it from its solve)
      sums = blocked<NC>(n, parallel, partial, [&](Eigen::Index begin, Eigen::Index end, double* out) {
        double rr[NC] = {}, rz[NC] = {};
        for (Eigen::Index i = begin; i < end; ++i) {
          const double d = ichol ? 0.0 : dinv[i];
          for (int c = 0; c < NC; ++c) {
            const double ri = r[NC * i + c] - alpha[c] * q[NC * i + c];
            r[NC * i + c] = ri;
            rr[c] += ri * ri;
            rz[c] += ri * (d * ri);
          }
        }
        for (int c = 0; c < NC; ++c) {
          out[c] = rr[c];
          out[NC + c] = rz[c];
        }
      });
      for (int c = 0; c < NC; ++c) {
        if (!active[c]) continue;
        if (sums[static_cast<size_t>(c)] < threshold[c]) {  // converged: x takes this last step
          active[c] = false;
          on[c] = 0;
          beta[c] = 0;
          G.iterations[c] = count;
        }
      }
      if (ichol && any_active()) {
        const std::array<double, NC> rz = ichol_.solve<NC>(r, z, parallel);
        for (int c = 0; c < NC; ++c) sums[static_cast<size_t>(NC + c)] = rz[static_cast<size_t>(c)];
      }
      for (int c = 0; c < NC; ++c) {
        if (!active[c]) continue;
        beta[c] = sums[static_cast<size_t>(NC + c)] / abs_new[c];
        abs_new[c] = sums[static_cast<size_t>(NC + c)];
      }
      // x += alpha p; p = M^-1 r + beta p (not needed when every column has converged)
      if (!any_active()) {
#pragma omp parallel for schedule(static) if (parallel)
        for (Eigen::Index i = 0; i < n; ++i)
          for (int c = 0; c < NC; ++c) x[NC * i + c] += alpha[c] * p[NC * i + c];
      } else if (ichol) {
#pragma omp parallel for schedule(static) if (parallel)
        for (Eigen::Index i = 0; i < n; ++i)
          for (int c = 0; c < NC; ++c) {
            const double pi = p[NC * i + c];
            x[NC * i + c] += alpha[c] * pi;
            p[NC * i + c] = on[c] * z[NC * i + c] + beta[c] * pi;
          }
      } else {
#pragma omp parallel for schedule(static) if (parallel)
        for (Eigen::Index i = 0; i < n; ++i) {
          const double d = dinv[i];
          for (int c = 0; c < NC; ++c) {
            const double pi = p[NC * i + c];
            x[NC * i + c] += alpha[c] * pi;
            p[NC * i + c] = on[c] * (d * r[NC * i + c]) + beta[c] * pi;
          }
        }
      }
      ++count;
    }
    for (int c = 0; c < NC; ++c)
      if (active[c]) {  // hit the cap
        G.iterations[c] = count;
        G.converged[c] = false;
      }
  }

  SpdSolverOptions options_;
  std::vector<Group> groups_;  // CG work arrays, kept across solves
  Eigen::VectorXd inv_diag_;
  IncompleteCholesky ichol_;
  bool ichol_factorised_ = false;
  bool fixed_factor_ = false;  // fixed_matrix: factorised by a fallback, CG no longer tried
  Eigen::SparseMatrix<double> colmajor_;
  CholmodFactor factor_;
};

}  // namespace meshdenoise::detail
