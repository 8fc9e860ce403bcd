// Mesh connectivity built once per mesh: unique edges, edge<->face incidence, face adjacency across
// manifold edges, components and orientation consistency. Index tables, libigl style.
#pragma once

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "meshdenoise/mesh.h"

namespace meshdenoise {

struct Topology {
  int num_vertices = 0;
  int num_faces = 0;
  /// #E x 2 unique undirected edges, edges(e,0) < edges(e,1).
  Eigen::Matrix<int, Eigen::Dynamic, 2> edges;
  /// #F x 3: face_edges(f,k) is the edge opposite corner k, i.e. between F(f,k+1) and F(f,k+2).
  Eigen::Matrix<int, Eigen::Dynamic, 3> face_edges;
  /// CSR edge -> incident faces: faces of edge e are edge_faces[edge_face_offsets[e] ..
  /// edge_face_offsets[e+1]). Size #E+1 and sum of incidences (3 #F, less 3 per face that
  /// repeats a vertex: such a face, of no area, is listed at no edge, so its edges keep the
  /// valence of the other faces; a self-loop edge (a, a) has valence 0).
  std::vector<int> edge_face_offsets, edge_faces;
  /// #F x 3: the face across face_edges(f,k) when that edge is manifold-interior (exactly two
  /// faces), else -1. Operators couple faces only through this table, so they never cross a
  /// boundary or a non-manifold edge.
  Eigen::Matrix<int, Eigen::Dynamic, 3> face_neighbors;
  /// CSR vertex -> incident faces. Size #V+1 and 3 #F.
  std::vector<int> vertex_face_offsets, vertex_faces;
  /// #F connected component id per face (components joined through any shared edge), 0-based.
  Eigen::VectorXi face_component;
  int num_components = 0;
  int num_boundary_edges = 0;      ///< edges with exactly one face (edge_valence)
  int num_nonmanifold_edges = 0;   ///< edges with three or more faces (edge_valence)
  int num_inconsistent_edges = 0;  ///< interior edges whose two faces traverse it the same way
  int num_unreferenced_vertices = 0;

  int num_edges() const { return static_cast<int>(edges.rows()); }
  int edge_valence(int e) const { return edge_face_offsets[e + 1] - edge_face_offsets[e]; }
  bool is_referenced(int v) const { return vertex_face_offsets[v] < vertex_face_offsets[v + 1]; }
  bool is_boundary_edge(int e) const { return edge_valence(e) == 1; }
  bool is_nonmanifold_edge(int e) const { return edge_valence(e) > 2; }
};

/// Builds the topology of F over num_vertices vertices. F must index in range.
Topology build_topology(const FacesRef& F, int num_vertices);

/// Throws InvalidParameterError, naming `who`, unless topo was built for a mesh with the vertex
/// and face counts of (V, F). Every stage function that takes a Topology calls it.
void check_topology(const Topology& topo, const VerticesRef& V, const FacesRef& F,
                    std::string_view who);

/// mean_edge_length(V, F) bit for bit (the same lengths summed in the same order), read off the
/// topology's edges instead of sorting F's: for callers that have built it.
double mean_edge_length(const VerticesRef& V, const FacesRef& F, const Topology& topo);
/// count_degenerate_faces(V, F, tol) with the topology at hand (its mean edge length above).
int count_degenerate_faces(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                           double tol = 1e-12);

/// Per component of topo (face_component's ids), #components each: its faces, and the number and
/// summed length (mesh units) of its unique edges (those of a face repeating a vertex skipped).
struct ComponentEdgeLengths {
  std::vector<int> faces, edges;
  std::vector<double> length_sum;
};
ComponentEdgeLengths component_edge_lengths(const VerticesRef& V, const Topology& topo);

/// The largest over the smallest mean edge length (unique edges, mesh units) among the
/// components of at least `min_faces` faces; 1 where fewer than two components are that large.
/// The noise estimate and every length-based parameter are per mesh, in its mean edge length, so
/// parts far apart in scale are denoised at one scale (docs/methods/auto.md, Limits).
double component_scale_spread(const VerticesRef& V, const Topology& topo, int min_faces);

/// Components from this many faces count in `meshdenoise info`'s component_scale_spread.
inline constexpr int kScaleSpreadMinFaces = 50;

struct OrientationReport {
  int flipped_faces = 0;              ///< faces whose winding was reversed
  int non_orientable_components = 0;  ///< components where no consistent orientation exists
};

/// Makes the winding consistent within each component by breadth-first propagation across
/// manifold edges, keeping the winding of the face that covers the larger area share in each
/// component's majority. Returns what it changed. F is modified in place.
OrientationReport orient_consistently(const VerticesRef& V, Faces& F, const Topology& topo);

}  // namespace meshdenoise
