// What every stage function returns. Each stage has the shape
//   XResult x(V, F, topo, options, progress)
// with V #V x 3, F #F x 3 consistently oriented, topo = build_topology(F, #V) (checked), options
// validated on entry (InvalidParameterError) and progress called once per iteration. Each
// renumbers the mesh internally for memory locality (faces along a space-filling curve, computed
// from V and F) and returns per-face and per-vertex results in the caller's order; a mesh already
// in that order is used as given, which is how denoise() (meshdenoise/denoise.h) and the stages
// called one by one compute on the same arrays and agree bit for bit.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "meshdenoise/mesh.h"

namespace meshdenoise {

/// Where a stage spent its time, for benchmarks and profiling; it never affects results. Wall
/// seconds per named phase, summed over the iterations ("assembly", "solve", ...), and event
/// counts ("cg iterations", ...), each list in the order its names were first recorded.
struct StageProfile {
  std::vector<std::pair<std::string, double>> seconds;
  std::vector<std::pair<std::string, long long>> counts;

  void add_seconds(std::string_view name, double s);
  void add_count(std::string_view name, long long n);
  /// 0 when the name was never recorded.
  double seconds_of(std::string_view name) const;
  long long count_of(std::string_view name) const;
  /// Adds every entry of other under prefix + "/" + its name.
  void merge(const StageProfile& other, std::string_view prefix);
};

/// Result of a normal-filtering stage (aso, tv, bnf-local, bnf-global).
struct NormalFilterResult {
  Vectors normals;      ///< #F x 3 filtered unit normals (zero rows for degenerate faces)
  int iterations = 0;   ///< iterations of the stage's loop (1 for a single solve)
  double residual = 0;  ///< stage-specific convergence measure, see the method's docs
  double change = 0;    ///< final mean squared change of the normals
  StageProfile profile;
};

/// Result of a stage that moves vertices (vertex update, l0, rhm).
struct PositionResult {
  Vertices V;           ///< #V x 3 new positions
  int iterations = 0;   ///< iterations performed
  double residual = 0;  ///< stage-specific convergence measure, see the method's docs
  StageProfile profile;
};

}  // namespace meshdenoise
