// Neighbourhoods shared by the methods (faces: the bilateral filters and RHM; vertices: RHM and
// the estimate), and the faces' length unit.
#pragma once

#include <vector>

#include "meshdenoise/mesh.h"
#include "meshdenoise/topology.h"

namespace meshdenoise {

/// Vertices with more faces than this (no shared or CGAL mesh has more than 44) add only edge
/// neighbours to the face rings: a ring over every face there makes the rings quadratic in the
/// valence (a 10,000-face fan took 23 s and 1.3 GB to estimate).
inline constexpr int kMaxRingValence = 256;

/// Face neighbourhoods N(i) of the bilateral filters, CSR: the neighbours of face i are
/// faces[offsets[i] .. offsets[i+1]), ascending, i excluded. They are the faces sharing a vertex v
/// with i that are reached from i by turning around v across manifold-interior edges
/// (Topology::face_neighbors). On a manifold mesh this is the usual vertex ring (faces sharing at
/// least one vertex); it never couples faces through a boundary or non-manifold edge, nor through a
/// vertex where two sheets only touch. The relation is symmetric. At a vertex of more than
/// kMaxRingValence faces (the centre of a fan-triangulated polygon or hole) only the faces across
/// i's edges count, so that the rings stay linear in the mesh size.
struct FaceRings {
  std::vector<int> offsets;  ///< #F + 1
  std::vector<int> faces;
};
FaceRings face_vertex_rings(const FacesRef& F, const Topology& topo);

/// The edge neighbours of every vertex, CSR: those of vertex v are
/// neighbors[offsets[v] .. offsets[v+1]), in the order of Topology::edges; degenerate edges
/// (both ends one vertex) are skipped.
struct VertexNeighbors {
  std::vector<int> offsets;  ///< #V + 1 (Topology::num_vertices)
  std::vector<int> neighbors;
};
VertexNeighbors vertex_neighbors(const Topology& topo);

/// Mean distance between the centroids of faces adjacent across manifold-interior edges: the
/// length unit of sigma_c and of RhmOptions::radius. Without any such pair, the mean edge length
/// divided by sqrt(3) (the value for equilateral triangles); 1 if the mesh has no extent at all.
double mean_centroid_distance(const VerticesRef& V, const FacesRef& F, const Topology& topo);

/// The value of mean_centroid_distance without any adjacent pair: the mean edge length divided
/// by sqrt(3), or 1 if that is 0.
double centroid_distance_fallback(const VerticesRef& V, const FacesRef& F);

}  // namespace meshdenoise
