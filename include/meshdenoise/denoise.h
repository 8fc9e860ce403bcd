// One entry point for every method: orientation fix-up, scale normalisation, normal filtering and
// vertex update, timings and a report of what was found in the mesh.
#pragma once


#include "meshdenoise/mesh.h"
#include "meshdenoise/methods.h"
#include "meshdenoise/progress.h"
#include "meshdenoise/stage.h"
#include "meshdenoise/unfold.h"

namespace meshdenoise {

struct DenoiseResult {
  Vertices V;               ///< #V x 3 denoised positions, input frame and scale
  Vectors normals;          ///< #F x 3 filtered normals (empty for position-based methods)
  int iterations = 0;       ///< iterations of the main loop (ALM, filter or outer)
  double residual = 0;      ///< final residual of the main loop (method-specific, see docs)
  double seconds = 0;       ///< total wall time, without I/O
  double seconds_normals = 0;
  double seconds_vertices = 0;
  int reoriented_faces = 0;  ///< faces processed with reversed winding for consistency
  int non_orientable_components = 0;
  UnfoldReport unfold_input;   ///< the fold repair of the input (unfold both), else all zero
  UnfoldReport unfold_output;  ///< the fold repair of the result (unfold output, both, new)
  /// Phases of the run (for benchmarks): "topology", "orient", "reorder", "unfold", then the
  /// stages' own entries under "normals/" and "vertices/" (StageProfile, meshdenoise/stage.h).
  StageProfile profile;
};

/// Denoises a mesh. Faces are processed consistently oriented, but the result keeps F as given.
/// Internally the mesh is renumbered for memory locality (faces along a space-filling curve);
/// V and normals come back in the caller's order. The stage functions (aso_filter_normals, ...,
/// update_vertices, l0_denoise, rhm_denoise) renumber the same way from the same (V, F) and
/// return in the caller's order too, so the stages called one after the other on the
/// consistently wound faces give denoise()'s normals and V bit for bit.
/// Throws InvalidMeshError, InvalidParameterError.
DenoiseResult denoise(const TriMeshRef& mesh, const MethodOptions& options,
                      const ProgressCallback& progress = {});

}  // namespace meshdenoise
