#include "meshdenoise/mesh.h"

#include "mesh_detail.h"

#include <cstdio>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "meshdenoise/errors.h"
#include "huge_pages.h"

namespace meshdenoise {
namespace {
// Per-face passes run in parallel from this size (each face's value is computed alone, so the
// bits do not depend on it); below it a parallel region costs more than the pass (the auto
// trial's patches).
constexpr Eigen::Index kParallelFaces = 20000;
}  // namespace

void check_coordinate_range(const VerticesRef& V) {
  if (V.rows() == 0 || !(V.cwiseAbs().maxCoeff() > kMaxCoordinate)) return;  // one pass
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const double largest = V.row(v).cwiseAbs().maxCoeff();
    if (!(largest > kMaxCoordinate)) continue;
    char value[64];
    std::snprintf(value, sizeof value, "%.6g, beyond %g", largest, kMaxCoordinate);
    throw InvalidMeshError("vertex " + std::to_string(v) + " has a coordinate of magnitude " +
                           value + ": face areas and normals would overflow double precision; "
                           "scale the mesh down or remove the far-off vertices");
  }
}

void check_face_indices(const FacesRef& F, Eigen::Index num_vertices) {
  // One pass for the common case; the face is looked for only on failure.
  if (F.rows() == 0 || (F.minCoeff() >= 0 && F.maxCoeff() < num_vertices)) return;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= num_vertices)
        throw InvalidMeshError("face " + std::to_string(f) + " references vertex " +
                               std::to_string(F(f, k)) + ", but the mesh has " +
                               std::to_string(num_vertices) + " vertices");
}

void validate_mesh(const TriMeshRef& mesh) {
  if (mesh.F.rows() == 0) throw InvalidMeshError("mesh has no faces");
  if (!mesh.V.allFinite()) throw InvalidMeshError("mesh has non-finite (NaN or inf) coordinates");
  check_coordinate_range(mesh.V);
  check_face_indices(mesh.F, mesh.V.rows());
}

void check_has_proper_face(const TriMeshRef& mesh) {
  const VerticesRef& V = mesh.V;
  const FacesRef& F = mesh.F;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    const Eigen::RowVector3d e1 = V.row(b) - V.row(a), e2 = V.row(c) - V.row(a);
    if (a != b && b != c && a != c && e1.cross(e2).squaredNorm() > 0) return;
  }
  // Areas are products of four coordinates: below about 1e-75 across they underflow to 0.
  const double extent = V.rows() ? (V.colwise().maxCoeff() - V.colwise().minCoeff()).maxCoeff() : 0;
  if (extent > 0 && extent < 1e-60) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g", extent);
    throw InvalidMeshError(std::string("the mesh is only ") + text +
                           " across: face areas underflow double precision; scale it up");
  }
  throw InvalidMeshError("only degenerate faces (every face repeats a vertex or has zero area)");
}

Vectors face_normals(const VerticesRef& V, const FacesRef& F) {
  check_face_indices(F, V.rows());
  Vectors N(F.rows(), 3);
#pragma omp parallel for schedule(static) if (F.rows() >= kParallelFaces)
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    Eigen::RowVector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    N.row(f) = len > 0 ? Eigen::RowVector3d(n / len) : Eigen::RowVector3d::Zero();
  }
  return N;
}

Eigen::VectorXd face_areas(const VerticesRef& V, const FacesRef& F) {
  check_face_indices(F, V.rows());
  Eigen::VectorXd A(F.rows());
#pragma omp parallel for schedule(static) if (F.rows() >= kParallelFaces)
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    A(f) = 0.5 * (b - a).cross(c - a).norm();
  }
  return A;
}

Vectors face_centroids(const VerticesRef& V, const FacesRef& F) {
  check_face_indices(F, V.rows());
  Vectors C(F.rows(), 3);
#pragma omp parallel for schedule(static) if (F.rows() >= kParallelFaces)
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    C.row(f) = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
  return C;
}

Vectors vertex_normals(const VerticesRef& V, const FacesRef& F) {
  check_face_indices(F, V.rows());
  Vectors N = Vectors::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a);  // length = 2 area: area weighting
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n;
  }
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0) N.row(v) /= len;
  }
  return N;
}

// Each unique edge counted once, at its first occurrence in face order, and summed in that order
// (the sum's bits do not depend on how the duplicates are found). Occurrences are grouped by their
// smaller vertex (counting sort, so each group is in occurrence order), and a short sort per
// vertex finds the first one of each edge: no hash set, which took 0.5 s at 1.1M faces.
double mean_edge_length(const VerticesRef& V, const FacesRef& F) {
  check_face_indices(F, V.rows());
  const Eigen::Index nf = F.rows();
  const size_t n = static_cast<size_t>(nf) * 3;
  const int nv = static_cast<int>(V.rows());
  auto ends = [&](size_t o, int& i, int& j) {
    const Eigen::Index f = static_cast<Eigen::Index>(o / 3);
    const int k = static_cast<int>(o % 3);
    i = F(f, k);
    j = F(f, (k + 1) % 3);
    if (i > j) std::swap(i, j);
  };
  const bool parallel = nf >= kParallelFaces;
  // Slots within a group are claimed in any order: the sort below orders each group anyway.
  std::vector<int> offsets(static_cast<size_t>(nv) + 1, 0);
#pragma omp parallel for schedule(static) if (parallel)
  for (size_t o = 0; o < n; ++o) {
    int i, j;
    ends(o, i, j);
    if (i != j) {
#pragma omp atomic
      ++offsets[static_cast<size_t>(i) + 1];
    }
  }
  for (int v = 0; v < nv; ++v) offsets[static_cast<size_t>(v) + 1] += offsets[static_cast<size_t>(v)];
  // (j, occurrence) per edge occurrence, grouped by i; left uninitialised (every slot is
  // written below), so its pages are first touched by the parallel scatter.
  struct Occurrence {
    int j, o;
    bool operator<(const Occurrence& b) const { return j != b.j ? j < b.j : o < b.o; }
  };
  const size_t occurrences = static_cast<size_t>(offsets.back());
  const std::unique_ptr<Occurrence[]> group(new Occurrence[occurrences]);
  detail::advise_huge_pages(group.get(), occurrences * sizeof(Occurrence));
  {
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
#pragma omp parallel for schedule(static) if (parallel)
    for (size_t o = 0; o < n; ++o) {
      int i, j;
      ends(o, i, j);
      if (i == j) continue;
      int slot;
#pragma omp atomic capture
      slot = fill[static_cast<size_t>(i)]++;
      group[static_cast<size_t>(slot)] = {j, static_cast<int>(o)};
    }
  }
  std::vector<char> first(n, 0);
#pragma omp parallel for schedule(static) if (parallel)
  for (int v = 0; v < nv; ++v) {
    Occurrence* const b = group.get() + offsets[static_cast<size_t>(v)];
    Occurrence* const e = group.get() + offsets[static_cast<size_t>(v) + 1];
    std::sort(b, e);  // by (j, occurrence): the first of each j is that edge's first occurrence
    for (Occurrence* it = b; it != e; ++it)
      if (it == b || it->j != (it - 1)->j) first[static_cast<size_t>(it->o)] = 1;
  }
  // The lengths in parallel, a block at a time; their sum in occurrence order, on one thread.
  constexpr size_t kBlock = size_t{1} << 16;
  std::vector<double> length(std::min(n, kBlock));
  double sum = 0;
  long long count = 0;
  for (size_t b = 0; b < n; b += kBlock) {
    const size_t e = std::min(n, b + kBlock);
#pragma omp parallel for schedule(static) if (parallel)
    for (size_t o = b; o < e; ++o) {
      if (!first[o]) continue;
      int i, j;
      ends(o, i, j);
      length[o - b] = (V.row(i) - V.row(j)).norm();
    }
    for (size_t o = b; o < e; ++o)
      if (first[o]) {
        sum += length[o - b];
        ++count;
      }
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

double bounding_box_diagonal(const VerticesRef& V, const FacesRef& F) {
  check_face_indices(F, V.rows());
  if (F.rows() == 0) return 0;
  Eigen::RowVector3d lo = V.row(F(0, 0)), hi = lo;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(V.row(F(f, k)));
      hi = hi.cwiseMax(V.row(F(f, k)));
    }
  return (hi - lo).norm();
}

int count_thin_faces(const VerticesRef& V, const FacesRef& F) {
  check_face_indices(F, V.rows());
  int n = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double twice_area = (b - a).cross(c - a).norm();
    const double e2 = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
    if (!(2 * std::sqrt(3.0) * twice_area >= kThinFaceQuality * e2)) ++n;
  }
  return n;
}

std::vector<char> far_vertex_flags(const VerticesRef& V, const FacesRef& F) {
  check_face_indices(F, V.rows());
  std::vector<double> lengths;
  lengths.reserve(static_cast<size_t>(F.rows()) * 3);
  std::vector<double> shortest(static_cast<size_t>(V.rows()), INFINITY);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      const double l = (V.row(a) - V.row(b)).norm();
      if (!(l > 0)) continue;
      lengths.push_back(l);
      shortest[static_cast<size_t>(a)] = std::min(shortest[static_cast<size_t>(a)], l);
      shortest[static_cast<size_t>(b)] = std::min(shortest[static_cast<size_t>(b)], l);
    }
  std::vector<char> far(static_cast<size_t>(V.rows()), 0);
  if (lengths.empty()) return far;
  const auto mid = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
  std::nth_element(lengths.begin(), mid, lengths.end());
  const double bound = kFarVertexRatio * *mid;
  for (size_t v = 0; v < shortest.size(); ++v)
    far[v] = std::isfinite(shortest[v]) && shortest[v] > bound;
  return far;
}

int count_far_vertices(const VerticesRef& V, const FacesRef& F) {
  const std::vector<char> far = far_vertex_flags(V, F);
  return static_cast<int>(std::count(far.begin(), far.end(), 1));
}

int detail::count_faces_of_area_at_most(const VerticesRef& V, const FacesRef& F, double area) {
  const Eigen::VectorXd A = face_areas(V, F);
  int n = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (!(A(f) > area)) ++n;
  return n;
}

int count_degenerate_faces(const VerticesRef& V, const FacesRef& F, double tol) {
  const double l = mean_edge_length(V, F);
  return detail::count_faces_of_area_at_most(V, F, tol * l * l);
}

}  // namespace meshdenoise
