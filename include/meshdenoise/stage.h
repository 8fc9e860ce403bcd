// What every stage function returns. Each stage has the shape
//   XResult x(V, F, topo, options, progress)
// with V #V x 3, F #F x 3 consistently oriented, topo = build_topology(F, #V) (checked), options
// validated on entry (InvalidParameterError) and progress called once per iteration.
#pragma once

#include "meshdenoise/mesh.h"

namespace meshdenoise {

/// Result of a normal-filtering stage (aso, tv, bnf-local, bnf-global).
struct NormalFilterResult {
  Vectors normals;      ///< #F x 3 filtered unit normals (zero rows for degenerate faces)
  int iterations = 0;   ///< iterations of the stage's loop (1 for a single solve)
  double residual = 0;  ///< stage-specific convergence measure, see the method's docs
  double change = 0;    ///< final mean squared change of the normals
};

/// Result of a stage that moves vertices (vertex update, l0, rhm).
struct PositionResult {
  Vertices V;           ///< #V x 3 new positions
  int iterations = 0;   ///< iterations performed
  double residual = 0;  ///< stage-specific convergence measure, see the method's docs
};

}  // namespace meshdenoise
