// The vertex update without the public entry's checks and renumbering (private header), for
// methods that call it once per round on a mesh they already renumbered (RHM): the renumbering
// test depends on the positions, which move between rounds, so the public entry would renumber
// and rebuild the topology again whenever it failed.
#pragma once

#include "meshdenoise/vertex_update.h"

namespace meshdenoise::detail {

/// update_vertices on (V0, F) exactly as given; target_normals #F x 3; no residual computed
/// (PositionResult::residual is 0).
PositionResult update_vertices_as_given(const VerticesRef& V0, const FacesRef& F,
                                        const Topology& topo, const Vectors& target_normals,
                                        const VertexUpdateOptions& options,
                                        const ProgressCallback& progress = {});

}  // namespace meshdenoise::detail
