// A cache-friendly order for a mesh's faces and vertices (private header). Every stage function
// (aso_filter_normals, ..., update_vertices, l0_denoise, rhm_denoise) runs on the mesh in this
// order and returns its results in the caller's order: neighbours that are near on the surface
// are then near in memory, which at a million faces decides the speed of every pass over them
// (meshes from subdivision or scanners often interleave distant parts). Only the order of
// floating-point sums changes, so results agree with a run in the input order to round-off.
//
// The order is idempotent: a mesh already in it gets the identity (in_locality_order, a cheap
// test), so a stage called on it runs as given. denoise() renumbers once, builds the topology once, and
// calls the stages on the renumbered mesh; a stage called directly on the caller's mesh
// renumbers the same way from the same (V, F). Both paths therefore compute on the same arrays
// and agree bit for bit.
#pragma once

#include <vector>

#include "meshdenoise/mesh.h"
#include "meshdenoise/topology.h"
#include "timer.h"

namespace meshdenoise::detail {

struct MeshOrder {
  std::vector<int> face_order;    ///< new face i is old face face_order[i]
  std::vector<int> vertex_order;  ///< new vertex i is old vertex vertex_order[i]
  std::vector<int> vertex_rank;   ///< old vertex v is new vertex vertex_rank[v]
};

/// Faces along a Morton (Z-order) curve through their centroids in the bounding box, ties in
/// input order; vertices by first use in that face order (corners in F's column order),
/// unreferenced ones last in input order. Depends on the winding of F (the corner order), so a
/// caller that reorients faces computes the order after reorienting.
MeshOrder locality_order(const VerticesRef& V, const FacesRef& F);

/// Whether locality_order(V, F) is the identity, in two passes without sorting.
bool in_locality_order(const VerticesRef& V, const FacesRef& F);

/// (V, F) renumbered by order.
Vertices reorder_vertices(const VerticesRef& V, const MeshOrder& order);
Faces reorder_faces(const FacesRef& F, const MeshOrder& order);
/// Rows of per-vertex or per-face values in the new order back to the old order.
Vertices vertices_to_input_order(const Vertices& V, const MeshOrder& order);
Vectors faces_to_input_order(const Vectors& N, const MeshOrder& order);
/// Rows of per-face values in the old order to the new order.
Vectors faces_from_input_order(const Vectors& N, const MeshOrder& order);

/// A stage function's entry when !in_locality_order(V, F): stage(V', F', topo', order) on the
/// renumbered mesh (topology rebuilt), its normals (when #F rows) and V (when #V rows) returned
/// in the caller's order; the renumbering's seconds are added to the profile as "reorder".
template <class Stage>
auto run_reordered(const VerticesRef& V, const FacesRef& F, Stage&& stage) {
  Timer clock;
  const MeshOrder order = locality_order(V, F);
  const Vertices V2 = reorder_vertices(V, order);
  const Faces F2 = reorder_faces(F, order);
  const Topology topo2 = build_topology(F2, static_cast<int>(V.rows()));
  double seconds = clock.lap();
  auto result = stage(V2, F2, topo2, order);
  clock.lap();
  if constexpr (requires { result.normals; })
    if (result.normals.rows() == F.rows()) result.normals = faces_to_input_order(result.normals, order);
  if constexpr (requires { result.V; })
    if (result.V.rows() == V.rows()) result.V = vertices_to_input_order(result.V, order);
  seconds += clock.lap();
  result.profile.add_seconds("reorder", seconds);
  return result;
}

}  // namespace meshdenoise::detail
