#include "meshdenoise/mesh.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <unordered_set>

#include "meshdenoise/errors.h"

namespace meshdenoise {

void validate_mesh(const TriMeshRef& mesh) {
  if (mesh.F.rows() == 0) throw InvalidMeshError("mesh has no faces");
  if (!mesh.V.allFinite()) throw InvalidMeshError("mesh has non-finite (NaN or inf) coordinates");
  const int n = static_cast<int>(mesh.V.rows());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= n)
        throw InvalidMeshError("face " + std::to_string(f) + " references vertex " +
                               std::to_string(mesh.F(f, k)) + ", but the mesh has " +
                               std::to_string(n) + " vertices");
}

Vectors face_normals(const VerticesRef& V, const FacesRef& F) {
  Vectors N(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    Eigen::RowVector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    N.row(f) = len > 0 ? Eigen::RowVector3d(n / len) : Eigen::RowVector3d::Zero();
  }
  return N;
}

Eigen::VectorXd face_areas(const VerticesRef& V, const FacesRef& F) {
  Eigen::VectorXd A(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    A(f) = 0.5 * (b - a).cross(c - a).norm();
  }
  return A;
}

Vectors face_centroids(const VerticesRef& V, const FacesRef& F) {
  Vectors C(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    C.row(f) = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
  return C;
}

Vectors vertex_normals(const VerticesRef& V, const FacesRef& F) {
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

double mean_edge_length(const VerticesRef& V, const FacesRef& F) {
  std::unordered_set<long long> seen;
  seen.reserve(static_cast<size_t>(F.rows()) * 2);
  double sum = 0;
  long long count = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      long long i = F(f, k), j = F(f, (k + 1) % 3);
      if (i > j) std::swap(i, j);
      if (i == j || !seen.insert(i * (1LL << 32) + j).second) continue;
      sum += (V.row(i) - V.row(j)).norm();
      ++count;
    }
  return count ? sum / static_cast<double>(count) : 0.0;
}

double bounding_box_diagonal(const VerticesRef& V, const FacesRef& F) {
  if (F.rows() == 0) return 0;
  Eigen::RowVector3d lo = V.row(F(0, 0)), hi = lo;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(V.row(F(f, k)));
      hi = hi.cwiseMax(V.row(F(f, k)));
    }
  return (hi - lo).norm();
}

int count_degenerate_faces(const VerticesRef& V, const FacesRef& F, double tol) {
  const double l = mean_edge_length(V, F);
  const Eigen::VectorXd A = face_areas(V, F);
  int n = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (!(A(f) > tol * l * l)) ++n;
  return n;
}

}  // namespace meshdenoise
