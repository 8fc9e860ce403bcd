// Choice of sparse SPD solver for the methods that solve one system per iteration.
#pragma once

#include <array>
#include <string_view>

#include "meshdenoise/enum_names.h"

namespace meshdenoise {

enum class LinearSolver {
  /// Warm-started conjugate gradients (fast; agrees with Cholesky to the CG tolerance).
  ConjugateGradient,
  /// Sparse Cholesky (LDL^T, CHOLMOD): symbolic analysis once, numeric refactorisation per
  /// iteration. Exact, slower.
  Cholesky,
};

template <>
struct EnumNames<LinearSolver> {
  static constexpr std::array<std::string_view, 2> names{"cg", "cholesky"};
};

/// CgPreconditioner::Automatic takes incomplete Cholesky from this many rows on. On ASO's N-step
/// (one thread) it took the CG from 0.33 to 0.36 s at 70K rows, from 5.3-6.4 to 3.3-4.6 s at
/// 278K, from 32-37 to 18-21 s at 1.1M (docs/results/performance.md).
inline constexpr long kIncompleteCholeskyRows = 150000;

/// Preconditioner of the conjugate gradients (where a method lets one choose).
enum class CgPreconditioner {
  /// Incomplete Cholesky for systems of kIncompleteCholeskyRows rows or more, Jacobi below
  /// (where its cheaper passes, partly in cache, are as fast, and results stay those of earlier
  /// versions).
  Automatic,
  /// Zero fill-in incomplete Cholesky on the matrix's own pattern, refreshed as its values change:
  /// about 4x fewer iterations than Jacobi on ASO's N-step, each about 1.8x the memory traffic.
  IncompleteCholesky,
  /// The inverse diagonal.
  Jacobi,
};

template <>
struct EnumNames<CgPreconditioner> {
  static constexpr std::array<std::string_view, 3> names{"auto", "ichol", "jacobi"};
};

}  // namespace meshdenoise
