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

}  // namespace meshdenoise
