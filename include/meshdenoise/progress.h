// Progress reporting from long-running library calls. The library never prints.
#pragma once

#include <functional>
#include <string_view>

namespace meshdenoise {

struct Progress {
  /// "normals", "vertices", "positions" (L0, which has no other), or "auto" (choose_options and
  /// select_*: the estimate and each parallel phase of the trial, whose number is not known
  /// beforehand)
  std::string_view stage;
  int iteration = 0;       ///< 1-based iteration (for "auto": step) just finished
  int max_iterations = 0;  ///< upper bound for this stage; 0 where none is known ("auto")
  double residual = 0;     ///< stage-specific convergence measure (see the method's docs)
};

/// Called after every iteration of a stage, on the calling thread and outside any parallel
/// region. It may throw to cancel: the exception propagates unchanged out of the library call
/// (denoise(), a stage function), which owns all of its state by RAII, leaves its inputs as they
/// were and has no effect on later calls. This is how the Python module cancels a computation
/// when its progress callable raises (tests/test_progress.cpp).
using ProgressCallback = std::function<void(const Progress&)>;

}  // namespace meshdenoise
