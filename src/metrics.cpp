#include "meshdenoise/metrics.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "meshdenoise/errors.h"

namespace meshdenoise {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

void check_same_size(const VerticesRef& result, const VerticesRef& reference, const char* what) {
  if (result.rows() != reference.rows())
    throw MismatchError(std::string(what) + ": the result has " + std::to_string(result.rows()) +
                        " vertices but the reference has " + std::to_string(reference.rows()) +
                        "; per-face errors need the same vertices and faces");
}

Eigen::RowVector3d unit_face_normal(const VerticesRef& V, const FacesRef& F, Eigen::Index f) {
  const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  const Eigen::RowVector3d n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0 ? Eigen::RowVector3d(n / len) : Eigen::RowVector3d::Zero();
}

}  // namespace

Eigen::VectorXd face_normal_angles(const VerticesRef& result, const VerticesRef& reference,
                                   const FacesRef& F) {
  check_same_size(result, reference, "face_normal_angles");
  validate_mesh(TriMeshRef{result, F});
  validate_mesh(TriMeshRef{reference, F});
  Eigen::VectorXd theta(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d n1 = unit_face_normal(result, F, f);
    const Eigen::RowVector3d n2 = unit_face_normal(reference, F, f);
    const bool d1 = n1.isZero(0), d2 = n2.isZero(0);
    if (d1 || d2) {
      theta(f) = d1 && d2 ? 0.0 : std::numbers::pi / 2;
      continue;
    }
    // atan2 of sine and cosine stays accurate for tiny angles, where acos(dot) loses half the digits.
    theta(f) = std::atan2(n1.cross(n2).norm(), n1.dot(n2));
  }
  return theta;
}

NormalError normal_error(const VerticesRef& result, const VerticesRef& reference,
                         const FacesRef& F) {
  const Eigen::VectorXd theta = face_normal_angles(result, reference, F);
  NormalError e;
  const double n = static_cast<double>(theta.size());
  e.msae = theta.squaredNorm() / n;
  e.mean_angle_deg = theta.mean() * 180.0 / std::numbers::pi;
  e.flipped = static_cast<int>((theta.array() > std::numbers::pi / 2).count());
  return e;
}

VertexError vertex_error(const TriMeshRef& result, const TriMeshRef& reference) {
  validate_mesh(result);
  validate_mesh(reference);

  // Per-vertex weight sum_{j in F(i)} A_j over the result's faces.
  const Eigen::VectorXd A = face_areas(result.V, result.F);
  const double total_area = A.sum();
  if (!(total_area > 0)) throw InvalidMeshError("vertex_error: the result has zero total area");
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(result.V.rows());
  for (Eigen::Index f = 0; f < result.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) weight(result.F(f, k)) += A(f);
  const double diagonal = bounding_box_diagonal(reference.V, reference.F);
  if (!(diagonal > 0))
    throw InvalidMeshError("vertex_error: the reference's bounding box has zero diagonal");

  std::vector<Triangle> triangles;
  triangles.reserve(static_cast<size_t>(reference.F.rows()));
  const auto point = [](const VerticesRef& V, int i) { return Point(V(i, 0), V(i, 1), V(i, 2)); };
  for (Eigen::Index f = 0; f < reference.F.rows(); ++f)
    triangles.emplace_back(point(reference.V, reference.F(f, 0)),
                           point(reference.V, reference.F(f, 1)),
                           point(reference.V, reference.F(f, 2)));
  // Degenerate triangles are fine: CGAL measures them as their edges.
  Tree tree(triangles.begin(), triangles.end());
  tree.build();
  tree.accelerate_distance_queries();  // builds the lazy KD-tree now, before queries go parallel

  // Queries are const on a built tree: split the vertices over two threads. Each distance lands in
  // its own slot and the sum is taken serially, so the result does not depend on the split.
  std::vector<int> queries;
  for (int i = 0; i < static_cast<int>(result.V.rows()); ++i)
    if (weight(i) > 0) queries.push_back(i);
  std::vector<double> dist2(queries.size());
  const auto run = [&](size_t begin, size_t end) {
    for (size_t q = begin; q < end; ++q) dist2[q] = tree.squared_distance(point(result.V, queries[q]));
  };
  if (queries.size() >= 4096) {
    const size_t half = queries.size() / 2;
    std::thread worker(run, half, queries.size());
    run(0, half);
    worker.join();
  } else {
    run(0, queries.size());
  }

  double sum = 0;
  for (size_t q = 0; q < queries.size(); ++q) sum += weight(queries[q]) * dist2[q];
  VertexError e;
  e.ev2 = std::sqrt(sum / (3 * total_area));
  e.ev2_bbox = e.ev2 / diagonal;
  return e;
}

}  // namespace meshdenoise
