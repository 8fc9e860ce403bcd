// Triangle mesh as flat arrays, and per-element geometry.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products are used everywhere on rows of these arrays

namespace meshdenoise {

/// #V x 3 vertex positions, double precision.
using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3>;
/// #F x 3 vertex indices of triangles (0-based), counter-clockwise seen from outside.
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3>;
/// #N x 3 per-element vectors (normals, centroids, displacements).
using Vectors = Eigen::Matrix<double, Eigen::Dynamic, 3>;

struct TriMesh {
  Vertices V;  ///< #V x 3
  Faces F;     ///< #F x 3
};

/// Read-only #V x 3 positions / #F x 3 indices as the library's functions take them: they bind a
/// Vertices / Faces, or any buffer of doubles / ints mapped column-major with positive strides,
/// without a copy. Free strides cover row-major memory too (numpy C order: inner stride 3, outer
/// 1), e.g. Eigen::Map<const Vertices, 0, Eigen::Stride<-1, -1>>(p, n, 3, {1, 3}); an Eigen
/// RowMajor matrix type itself is copied into a temporary by Eigen::Ref (storage orders differ).
using VerticesRef = Eigen::Ref<const Vertices, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;
using FacesRef = Eigen::Ref<const Faces, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;

/// A triangle mesh viewed, not owned: a TriMesh, or V and F from elsewhere (no copy). The viewed
/// arrays must outlive it; one built from arguments that Eigen::Ref had to copy (an expression, a
/// RowMajor matrix) is valid only until the end of the full expression, e.g. as an argument.
struct TriMeshRef {
  VerticesRef V;  ///< #V x 3
  FacesRef F;     ///< #F x 3
  TriMeshRef(const VerticesRef& V_, const FacesRef& F_) : V(V_), F(F_) {}
  TriMeshRef(const TriMesh& mesh) : V(mesh.V), F(mesh.F) {}  // NOLINT: implicit on purpose
};

/// Coordinates are at most this in magnitude: areas and squared normal lengths are products of
/// four coordinates, which overflow double precision from about 1e76; the bound leaves room for
/// sums of them. No physical mesh comes near it.
inline constexpr double kMaxCoordinate = 1e30;

/// Throws InvalidMeshError, naming the first such vertex, where a coordinate of V is beyond
/// kMaxCoordinate in magnitude (NaN passes: validate_mesh's finiteness check names it).
void check_coordinate_range(const VerticesRef& V);

/// Throws InvalidMeshError, naming the first such face, unless every index of F is in
/// [0, num_vertices). Every function of this header that takes F calls it (the others of the
/// library validate_mesh or check_topology); non-finite coordinates give non-finite results.
void check_face_indices(const FacesRef& F, Eigen::Index num_vertices);

/// Throws InvalidMeshError unless F indexes V in range, V is finite with no coordinate beyond
/// kMaxCoordinate in magnitude, and F is non-empty.
void validate_mesh(const TriMeshRef& mesh);

/// Throws InvalidMeshError unless some face has three distinct corners and a non-zero area:
/// there is nothing to denoise otherwise (also where a mesh under about 1e-60 across makes
/// every area underflow, which the message then says). denoise() and the readers call it.
void check_has_proper_face(const TriMeshRef& mesh);

/// #F x 3 unit face normals (right-hand rule over F's winding); zero rows for degenerate faces.
Vectors face_normals(const VerticesRef& V, const FacesRef& F);
/// #F face areas.
Eigen::VectorXd face_areas(const VerticesRef& V, const FacesRef& F);
/// #F x 3 face centroids.
Vectors face_centroids(const VerticesRef& V, const FacesRef& F);
/// #V x 3 area-weighted vertex normals, unit; zero rows for unreferenced vertices.
Vectors vertex_normals(const VerticesRef& V, const FacesRef& F);
/// Mean length of the unique (undirected) edges of F.
double mean_edge_length(const VerticesRef& V, const FacesRef& F);
/// Length of the diagonal of the axis-aligned bounding box of the referenced vertices.
double bounding_box_diagonal(const VerticesRef& V, const FacesRef& F);
/// Number of faces with area <= tol * mean_edge_length^2 (slivers and collapsed faces).
int count_degenerate_faces(const VerticesRef& V, const FacesRef& F, double tol = 1e-12);
/// A face is thin when its quality 4 sqrt(3) area / (sum of squared edge lengths), 1 for an
/// equilateral face, is below this (0.3: about 4.5 times as long as high). Well-shaped meshes have
/// at most 10 % of such faces, CAD tessellations 35-100 %, where ASO's second-order operator
/// fails (docs/methods/aso.md, Known behaviour).
inline constexpr double kThinFaceQuality = 0.3;
/// Number of thin faces (kThinFaceQuality; degenerate ones included).
int count_thin_faces(const VerticesRef& V, const FacesRef& F);
/// A vertex is far (a spike: a scanner's stray point joined into the surface) when its every
/// edge is longer than this many times the median edge length. Such vertices inflate the mean
/// edge length, the unit of the noise level and of every length parameter, their huge faces
/// outweigh the rest in every area-weighted sum, and no denoiser can tell where they belong:
/// denoise(), choose_options() and inspect_mesh()'s estimate hold their faces out (parts.h,
/// near_part), so they stay where they are and the rest is treated as if they were not there.
inline constexpr double kFarVertexRatio = 100;
/// Flags (#V; 1: far) of the referenced vertices whose every edge is longer than
/// kFarVertexRatio x the median edge length (over the faces' edges, each interior edge counted
/// from both faces; zero-length edges skipped). Linear in the mesh size.
std::vector<char> far_vertex_flags(const VerticesRef& V, const FacesRef& F);
/// Number of far vertices (far_vertex_flags).
int count_far_vertices(const VerticesRef& V, const FacesRef& F);

}  // namespace meshdenoise
