// One entry point for every method: orientation fix-up, scale normalisation, normal filtering and
// vertex update, timings and a report of what was found in the mesh.
#pragma once

#include <string_view>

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
  /// What the input held of what scans and CAD exports often do (its topology's counts; the
  /// methods handle all of it): edges with one face, edges with three or more, components joined
  /// through edges, faces of area <= 1e-12 mean edge length^2, vertices no face uses; and
  /// spikes (count_far_vertices), whose faces are held out (held_out_faces: left as they are).
  int boundary_edges = 0, nonmanifold_edges = 0, components = 0, degenerate_faces = 0,
      unreferenced_vertices = 0, far_vertices = 0, held_out_faces = 0;
  UnfoldReport unfold_input;   ///< the fold repair of the input (unfold both), else all zero
  UnfoldReport unfold_output;  ///< the fold repair of the result (unfold output, both, new)
  /// Phases of the run (for benchmarks): "topology", "orient", "reorder", "unfold", then the
  /// stages' own entries under "normals/" and "vertices/" (StageProfile, meshdenoise/stage.h).
  StageProfile profile;
};

/// DenoiseResult's counts of the input, by their `denoise --json` / md.denoise keys: the one list.
struct DenoiseCountField {
  std::string_view key;
  int DenoiseResult::*member;
};
inline constexpr DenoiseCountField kDenoiseCountFields[] = {
    {"reoriented_faces", &DenoiseResult::reoriented_faces},
    {"non_orientable_components", &DenoiseResult::non_orientable_components},
    {"boundary_edges", &DenoiseResult::boundary_edges},
    {"nonmanifold_edges", &DenoiseResult::nonmanifold_edges},
    {"components", &DenoiseResult::components},
    {"degenerate_faces", &DenoiseResult::degenerate_faces},
    {"unreferenced_vertices", &DenoiseResult::unreferenced_vertices},
    {"far_vertices", &DenoiseResult::far_vertices},
    {"held_out_faces", &DenoiseResult::held_out_faces},
};

/// Denoises a mesh. Faces are processed consistently oriented, but the result keeps F as given.
/// Internally the mesh is renumbered for memory locality (faces along a space-filling curve);
/// V and normals come back in the caller's order. The stage functions (aso_filter_normals, ...,
/// update_vertices, l0_denoise, rhm_denoise) renumber the same way from the same (V, F) and
/// return in the caller's order too, so the stages called one after the other on the
/// consistently wound faces give denoise()'s normals and V bit for bit.
/// A mesh with far vertices (far_vertex_flags: a scanner's spikes) is denoised without the faces
/// that use them (near_part, parts.h), bit for bit as that part alone; the far vertices keep
/// their positions, the held-out faces' normals are their own in the result, and the counts are
/// the whole input's.
/// Throws InvalidMeshError (also for a mesh with no proper face: check_has_proper_face),
/// InvalidParameterError.
DenoiseResult denoise(const TriMeshRef& mesh, const MethodOptions& options,
                      const ProgressCallback& progress = {});

}  // namespace meshdenoise
