// What `meshdenoise info` and md.info report about a mesh beyond what the reader knows: counts,
// topology defects, sizes and the noise estimate. The one place these are computed and named.
#pragma once

#include <optional>
#include <string_view>
#include <variant>

#include "meshdenoise/estimate.h"
#include "meshdenoise/mesh.h"

namespace meshdenoise {

struct MeshReport {
  int vertices = 0, faces = 0, edges = 0;
  int boundary_edges = 0;             ///< edges with one face
  int nonmanifold_edges = 0;          ///< edges with three or more faces
  int inconsistent_edges = 0;         ///< interior edges whose two faces traverse it the same way
  int components = 0;                 ///< joined through any shared edge
  double component_scale_spread = 1;  ///< component_scale_spread(V, topo, kScaleSpreadMinFaces)
  int non_orientable_components = 0;  ///< components with no consistent orientation
  int degenerate_faces = 0;           ///< count_degenerate_faces
  int thin_faces = 0;                 ///< count_thin_faces
  int folded_faces = 0;               ///< count_folded_faces in the consistent winding
  int far_vertices = 0;               ///< count_far_vertices: spikes to remove first
  int unreferenced_vertices = 0;
  double mean_edge_length = 0;  ///< mesh units, unique edges
  double bbox_diagonal = 0;     ///< mesh units
  /// None for a mesh with too few vertices to fit (or a zero mean edge length): that mesh has no
  /// estimate, which is not a failure of the whole report.
  std::optional<MeshEstimate> estimate;
};

struct MeshReportField {
  std::string_view key;
  std::variant<double MeshReport::*, int MeshReport::*> member;
};

/// Every scalar field of MeshReport, in the order printed; kEstimateFields follow them. The one
/// list of their keys (`info --json`, md.info).
inline constexpr MeshReportField kMeshReportFields[] = {
    {"vertices", &MeshReport::vertices},
    {"faces", &MeshReport::faces},
    {"edges", &MeshReport::edges},
    {"boundary_edges", &MeshReport::boundary_edges},
    {"nonmanifold_edges", &MeshReport::nonmanifold_edges},
    {"inconsistent_edges", &MeshReport::inconsistent_edges},
    {"components", &MeshReport::components},
    {"component_scale_spread", &MeshReport::component_scale_spread},
    {"non_orientable_components", &MeshReport::non_orientable_components},
    {"degenerate_faces", &MeshReport::degenerate_faces},
    {"thin_faces", &MeshReport::thin_faces},
    {"folded_faces", &MeshReport::folded_faces},
    {"far_vertices", &MeshReport::far_vertices},
    {"unreferenced_vertices", &MeshReport::unreferenced_vertices},
    {"mean_edge_length", &MeshReport::mean_edge_length},
    {"bbox_diagonal", &MeshReport::bbox_diagonal},
};

/// Inspects (V, F) in time about linear in its size. Throws InvalidMeshError for an invalid mesh
/// (validate_mesh).
MeshReport inspect_mesh(const TriMeshRef& mesh);

}  // namespace meshdenoise
