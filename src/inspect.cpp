#include "meshdenoise/inspect.h"

#include "meshdenoise/errors.h"
#include "meshdenoise/parts.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/unfold.h"

namespace meshdenoise {

MeshReport inspect_mesh(const TriMeshRef& mesh) {
  validate_mesh(mesh);
  const Topology topo = build_topology(mesh.F, static_cast<int>(mesh.V.rows()));
  MeshReport r;
  r.vertices = static_cast<int>(mesh.V.rows());
  r.faces = static_cast<int>(mesh.F.rows());
  r.edges = topo.num_edges();
  r.boundary_edges = topo.num_boundary_edges;
  r.nonmanifold_edges = topo.num_nonmanifold_edges;
  r.inconsistent_edges = topo.num_inconsistent_edges;
  r.components = topo.num_components;
  r.component_scale_spread = component_scale_spread(mesh.V, topo, kScaleSpreadMinFaces);
  r.unreferenced_vertices = topo.num_unreferenced_vertices;
  Faces oriented = mesh.F;  // only to learn whether a consistent orientation exists
  r.non_orientable_components = orient_consistently(mesh.V, oriented, topo).non_orientable_components;
  r.degenerate_faces = count_degenerate_faces(mesh.V, mesh.F, topo);
  r.thin_faces = count_thin_faces(mesh.V, mesh.F);
  r.folded_faces = count_folded_faces(mesh.V, oriented, topo);  // as denoise() judges them
  const FarHoldOut far = hold_out_far_faces(mesh);
  r.far_vertices = far.far_vertices;
  r.mean_edge_length = mean_edge_length(mesh.V, mesh.F, topo);
  r.bbox_diagonal = bounding_box_diagonal(mesh.V, mesh.F);
  try {
    if (far.held_out())  // as choose_options() measures it: without the spikes' faces
      r.estimate = estimate(far.mesh.V, far.mesh.F);
    else if (far.far_vertices == 0)
      r.estimate = estimate(mesh.V, mesh.F, topo);
  } catch (const InvalidMeshError&) {
  }
  return r;
}

}  // namespace meshdenoise
