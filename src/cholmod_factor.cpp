#include "cholmod_factor.h"

#include <cholmod.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <new>
#include <optional>
#include <stdexcept>

#include "ldl_solve.h"
#include "meshdenoise/errors.h"

namespace meshdenoise::detail {

struct CholmodFactor::State {
  cholmod_common common{};
  cholmod_factor* symbolic = nullptr;  // the analysis, kept for refactorisations
  cholmod_factor* numeric = nullptr;   // simplicial LDL^T of the last factorize()
  std::optional<SubtreeLdlSolve> subtrees;  // the solves' split for `subtree_threads` threads
  int subtree_threads = 0;
  int last_parts = 0;

  State() {
    cholmod_start(&common);
    common.print = 0;  // the library never prints; failures are reported by exceptions
  }
  ~State() {
    cholmod_free_factor(&numeric, &common);
    cholmod_free_factor(&symbolic, &common);
    cholmod_finish(&common);
  }
};

namespace {

// A view of A's storage (no copy); stype -1: symmetric, lower triangle read.
cholmod_sparse view(const Eigen::SparseMatrix<double>& A) {
  cholmod_sparse S{};
  S.nrow = static_cast<size_t>(A.rows());
  S.ncol = static_cast<size_t>(A.cols());
  S.nzmax = static_cast<size_t>(A.nonZeros());
  S.p = const_cast<int*>(A.outerIndexPtr());
  S.i = const_cast<int*>(A.innerIndexPtr());
  S.x = const_cast<double*>(A.valuePtr());
  S.stype = -1;
  S.itype = CHOLMOD_INT;
  S.xtype = CHOLMOD_REAL;
  S.dtype = CHOLMOD_DOUBLE;
  S.sorted = 1;
  S.packed = 1;
  return S;
}

}  // namespace

namespace {
std::mutex serial_mutex;
int serial_depth = 0;
int serial_saved = 0;
}  // namespace

SerialOpenMp::SerialOpenMp() {
  const std::lock_guard<std::mutex> lock(serial_mutex);
  if (serial_depth++ == 0) {
    serial_saved = omp_get_max_active_levels();
    omp_set_max_active_levels(0);
  }
}

SerialOpenMp::~SerialOpenMp() {
  const std::lock_guard<std::mutex> lock(serial_mutex);
  if (--serial_depth == 0) omp_set_max_active_levels(serial_saved);
}

CholmodFactor::CholmodFactor(std::string who) : state_(std::make_unique<State>()), who_(std::move(who)) {}

CholmodFactor::~CholmodFactor() = default;

void CholmodFactor::factorize(const Eigen::SparseMatrix<double>& A) {
  if (!A.isCompressed()) throw std::logic_error("CholmodFactor: the matrix must be compressed");
  cholmod_common& c = state_->common;
  cholmod_sparse S = view(A);
  if (!state_->symbolic) {
    if (A.rows() >= kLargeRows) {
      c.nmethods = 1;
      c.method[0].ordering = CHOLMOD_METIS;
      c.supernodal = CHOLMOD_AUTO;
    } else {  // CHOLMOD's default ordering (AMD, then METIS if AMD fills much), simplicial
      c.supernodal = CHOLMOD_SIMPLICIAL;
    }
    c.postorder = 1;
    state_->symbolic = cholmod_analyze(&S, &c);
    if (!state_->symbolic) {
      if (c.status == CHOLMOD_OUT_OF_MEMORY) throw std::bad_alloc();
      throw InvalidMeshError(who_ + ": the system could not be analysed");
    }
  }
  cholmod_free_factor(&state_->numeric, &c);
  state_->subtrees.reset();
  state_->numeric = cholmod_copy_factor(state_->symbolic, &c);
  if (!state_->numeric) throw std::bad_alloc();
  {
    std::optional<SerialOpenMp> serial;  // CHOLMOD's OpenMP regions are in the supernodal factor
    if (state_->numeric->is_super) serial.emplace();
    cholmod_factorize(&S, state_->numeric, &c);
  }
  if (c.status == CHOLMOD_OUT_OF_MEMORY) throw std::bad_alloc();
  // As Eigen's wrapper: a warning status (a tiny pivot) is not a failure, a pivot that stopped
  // the factorisation is.
  if (state_->numeric->minor < state_->numeric->n)
    throw InvalidMeshError(who_ + ": the system could not be factorised");
  if (state_->numeric->is_super &&
      !cholmod_change_factor(CHOLMOD_REAL, /*to_ll=*/0, /*to_super=*/0, /*to_packed=*/1,
                             /*to_monotonic=*/1, state_->numeric, &c))
    throw std::bad_alloc();
  // CHOLMOD's LDL^T accepts indefinite and singular matrices (D may be negative or 0); every
  // system here must be positive definite, so D is checked (each column starts at its diagonal).
  const cholmod_factor* L = state_->numeric;
  const int* p = static_cast<const int*>(L->p);
  const double* x = static_cast<const double*>(L->x);
  for (size_t j = 0; j < L->n; ++j)
    if (!(x[p[j]] > 0) || !std::isfinite(x[p[j]]))
      throw InvalidMeshError(who_ + ": the system is not positive definite");
}

namespace {

LdlFactorView view(const cholmod_factor& L) {
  return {static_cast<int>(L.n), static_cast<const int*>(L.p), static_cast<const int*>(L.i),
          static_cast<const double*>(L.x), static_cast<const int*>(L.nz),
          static_cast<const int*>(L.Perm)};
}

}  // namespace

bool CholmodFactor::solve_on_subtrees(const Eigen::MatrixXd& B, double* X) const {
  const cholmod_factor* L = state_->numeric;
  if (!L) throw std::logic_error("CholmodFactor: solve before factorize");
  state_->last_parts = 1;
  const int threads = omp_in_parallel() ? 1 : omp_get_max_threads();
  if (threads < 2 || B.cols() < 1 || B.cols() > 3 || B.rows() < kParallelSolveRows) return false;
  if (!state_->subtrees || state_->subtree_threads != threads) {
    state_->subtrees.emplace(view(*L), threads);  // depends on the pattern only
    state_->subtree_threads = threads;
  }
  if (state_->subtrees->parts() < 2) return false;
  state_->subtrees->solve(view(*L), B.data(), static_cast<int>(B.cols()), X);
  state_->last_parts = state_->subtrees->parts();
  return true;
}

int CholmodFactor::last_solve_parts() const { return state_->last_parts; }

namespace {

// CHOLMOD's A^-1 B (n x k, column-major) for the factor L; the caller frees it.
cholmod_dense* cholmod_result(cholmod_factor* L, const Eigen::MatrixXd& B, cholmod_common& c) {
  if (!L) throw std::logic_error("CholmodFactor: solve before factorize");
  cholmod_dense D{};
  D.nrow = static_cast<size_t>(B.rows());
  D.ncol = static_cast<size_t>(B.cols());
  D.nzmax = D.nrow * D.ncol;
  D.d = D.nrow;
  D.x = const_cast<double*>(B.data());
  D.xtype = CHOLMOD_REAL;
  D.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* X = cholmod_solve(CHOLMOD_A, L, &D, &c);
  if (!X) throw std::bad_alloc();
  return X;
}

}  // namespace

Eigen::MatrixXd CholmodFactor::solve(const Eigen::MatrixXd& B) const {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows(B.rows(), B.cols());
  if (solve_on_subtrees(B, rows.data())) return rows;
  cholmod_dense* X = cholmod_result(state_->numeric, B, state_->common);
  Eigen::MatrixXd result =
      Eigen::Map<const Eigen::MatrixXd>(static_cast<double*>(X->x), B.rows(), B.cols());
  cholmod_free_dense(&X, &state_->common);
  return result;
}

void CholmodFactor::solve(
    const Eigen::MatrixXd& B,
    Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> X) const {
  if (B.cols() != 3 || X.rows() != B.rows())
    throw std::logic_error("CholmodFactor: solve into an n x 3 array of B's rows");
  if (X.outerStride() == 3 && solve_on_subtrees(B, X.data())) return;
  cholmod_dense* R = cholmod_result(state_->numeric, B, state_->common);
  X = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3>>(static_cast<double*>(R->x),
                                                                 B.rows(), 3);
  cholmod_free_dense(&R, &state_->common);
}

}  // namespace meshdenoise::detail
