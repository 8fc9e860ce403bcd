// A sparse Cholesky factor from CHOLMOD (private header), behind SpdSolver.
//
// Why not Eigen's CHOLMOD wrapper: large mesh systems (the vertex update at 1M faces has
// ~40 flops per factor entry) factor 1.7x faster supernodally even with the reference BLAS,
// but CHOLMOD's supernodal solves were 2x slower than simplicial ones on 3 columns, and the
// vertex update solves 30 times per factor. So: factor supernodally where CHOLMOD's own rule
// (flops per entry) says so, then convert the numeric factor to simplicial LDL^T for the
// solves. Ordering: METIS for systems of kMetisRows rows or more (CHOLMOD's default would try
// AMD first, whose fill is 1.6x METIS's on meshes of that size), AMD below.
#pragma once

#include <Eigen/Core>
#include <Eigen/Sparse>
#include <memory>
#include <string>

namespace meshdenoise::detail {

class CholmodFactor {
 public:
  static constexpr long kMetisRows = 20000;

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

 private:
  struct State;
  std::unique_ptr<State> state_;
  std::string who_;
};

}  // namespace meshdenoise::detail
