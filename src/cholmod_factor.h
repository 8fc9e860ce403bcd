// A sparse Cholesky factor from CHOLMOD (private header), behind SpdSolver.
//
// Why not Eigen's CHOLMOD wrapper: on large systems (the vertex update at 1M faces, ~260 flops
// per factor entry) a supernodal factorisation is 2.3x faster even with the reference BLAS, but
// CHOLMOD's supernodal solves were 2x slower than simplicial ones on 3 columns, and the vertex
// update solves 30 times per factor. So, from kLargeRows rows: METIS ordering alone (CHOLMOD's
// default tries AMD first, 0.8 s lost at 556K vertices, where its fill is 1.6x METIS's), a
// supernodal factor where CHOLMOD's flops rule picks it, converted to simplicial LDL^T for the
// solves. Below: CHOLMOD's default ordering and a simplicial LDL^T, as Eigen's wrapper did; on a
// 35K-vertex mesh the large-system path took 0.23 s to factor instead of 0.13 and its 30
// solves 0.25 s instead of 0.16.
#pragma once

#include <Eigen/Core>
#include <Eigen/Sparse>
#include <memory>
#include <string>

namespace meshdenoise::detail {

/// CHOLMOD's supernodal numeric factorisation asks OpenMP for CHOLMOD_OMP_NUM_THREADS threads
/// (4, fixed when SuiteSparse was built) for short loops inside each supernode. On two cores those
/// regions cost more than they gain: the 1.1M recipe's vertex factor took 2.58 s with them and
/// 2.09 s without, the same bits. While a SerialOpenMp lives, OpenMP's nesting limit is 0, so every
/// parallel region runs on one thread. With libgomp (GCC's OpenMP, what this project builds with)
/// that limit is one process-wide value: the guard is counted, so overlapping guards on several
/// threads (batch jobs) restore it once, after the last, and meanwhile other threads' regions run
/// on one thread too, which changes their speed, not their results.
class SerialOpenMp {
 public:
  SerialOpenMp();
  ~SerialOpenMp();
  SerialOpenMp(const SerialOpenMp&) = delete;
  SerialOpenMp& operator=(const SerialOpenMp&) = delete;
};

class CholmodFactor {
 public:
  static constexpr long kLargeRows = 200000;
  /// From this many rows, on more than one thread, solves of 1 to 3 columns run on subtrees of
  /// the elimination tree side by side (ldl_solve.h; the same bits as one thread): bunny-0.2's
  /// 35K-row vertex system, 30 solves, 0.10 -> 0.07 s on two idle threads (3.3 -> 2.3 ms a
  /// solve); smaller systems were not measured. When another process holds a core, the thread
  /// guard of the calling loop drops to one thread, and with it this path.
  static constexpr long kParallelSolveRows = 30000;

  explicit CholmodFactor(std::string who);
  ~CholmodFactor();
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  /// Factorises the symmetric positive definite A (n x n, column-major compressed; only its
  /// lower triangle is read). The ordering and symbolic analysis of the first call are reused,
  /// so A's pattern must be the same on every call. Throws InvalidMeshError naming the system
  /// if A is not positive definite, std::bad_alloc if CHOLMOD runs out of memory.
  void factorize(const Eigen::SparseMatrix<double>& A);
  /// A^-1 B for the last factorize(); B n x k.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  /// The same for B n x 3, written into X (n x 3, row-major): one copy from CHOLMOD's result
  /// instead of a temporary and a second, transposing copy.
  void solve(const Eigen::MatrixXd& B,
             Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> X) const;
  /// Threads the last solve ran on (1: cholmod_solve itself); for tests.
  int last_solve_parts() const;

 private:
  // A^-1 B into X (n x k row-major) by SubtreeLdlSolve; false (X untouched) where that does not
  // apply: one thread, a small system, more than 3 columns, no useful split.
  bool solve_on_subtrees(const Eigen::MatrixXd& B, double* X) const;

  struct State;
  std::unique_ptr<State> state_;
  std::string who_;
};

}  // namespace meshdenoise::detail
