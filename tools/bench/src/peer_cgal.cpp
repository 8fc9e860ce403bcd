// The CGAL peers, in-process (CGAL is a required dependency, so these always run): bilateral
// smoothing of the mesh vertices as a point set with normals from the faces, and the implicit
// curvature flow of Polygon_mesh_processing::smooth_shape. One thread (Sequential_tag); the
// seconds are steady_clock around the CGAL calls only (not the copies in and out).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/smooth_shape.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/bilateral_smooth_point_set.h>
#include <CGAL/property_map.h>

#include <time.h>

#include <chrono>
#include <utility>
#include <vector>

#include "meshdenoise/errors.h"
#include "meshdenoise_bench/peers.h"

namespace meshdenoise::tools::bench {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double thread_cpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Area-weighted vertex normals of the current positions: "face-based normals".
void face_based_normals(std::vector<std::pair<Point, Vector>>& points, const Faces& F) {
  std::vector<Vector> n(points.size(), Vector(0, 0, 0));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Point& a = points[F(f, 0)].first;
    const Point& b = points[F(f, 1)].first;
    const Point& c = points[F(f, 2)].first;
    const Vector area2 = CGAL::cross_product(b - a, c - a);
    for (int k = 0; k < 3; ++k) n[F(f, k)] = n[F(f, k)] + area2;
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double len = std::sqrt(n[i].squared_length());
    points[i].second = len > 0 ? n[i] / len : Vector(0, 0, 1);  // unreferenced: any unit vector
  }
}

PeerRun bilateral(const Params& p, const TriMesh& noisy) {
  const auto k = static_cast<unsigned>(peer_value(p, "k"));
  const double sharpness = peer_value(p, "sharpness-angle");
  const int iterations = static_cast<int>(peer_value(p, "iterations"));
  if (static_cast<Eigen::Index>(k) >= noisy.V.rows())
    throw InvalidParameterError("peer cgal-bilateral: k = " + std::to_string(k) +
                                " is not below the vertex count " + std::to_string(noisy.V.rows()));
  std::vector<std::pair<Point, Vector>> points(noisy.V.rows());
  for (Eigen::Index i = 0; i < noisy.V.rows(); ++i)
    points[i].first = Point(noisy.V(i, 0), noisy.V(i, 1), noisy.V(i, 2));
  PeerRun out;
  for (int it = 0; it < iterations; ++it) {
    face_based_normals(points, noisy.F);
    const auto t0 = Clock::now();
    const double c0 = thread_cpu();
    CGAL::bilateral_smooth_point_set<CGAL::Sequential_tag>(
        points, k,
        CGAL::parameters::point_map(CGAL::First_of_pair_property_map<std::pair<Point, Vector>>())
            .normal_map(CGAL::Second_of_pair_property_map<std::pair<Point, Vector>>())
            .sharpness_angle(sharpness));
    out.seconds += since(t0);
    out.cpu_seconds += thread_cpu() - c0;
  }
  out.V.resize(noisy.V.rows(), 3);
  for (Eigen::Index i = 0; i < noisy.V.rows(); ++i)
    for (int c = 0; c < 3; ++c) out.V(i, c) = points[i].first[c];
  out.F = noisy.F;  // a point-set filter: the faces are not its to change
  return out;
}

PeerRun smooth_shape(const Params& p, const TriMesh& noisy) {
  using Mesh = CGAL::Surface_mesh<Point>;
  using VI = Mesh::Vertex_index;
  Mesh mesh;
  mesh.reserve(noisy.V.rows(), 3 * noisy.F.rows() / 2, noisy.F.rows());
  for (Eigen::Index i = 0; i < noisy.V.rows(); ++i)
    mesh.add_vertex(Point(noisy.V(i, 0), noisy.V(i, 1), noisy.V(i, 2)));
  for (Eigen::Index f = 0; f < noisy.F.rows(); ++f) {
    const VI a(noisy.F(f, 0)), b(noisy.F(f, 1)), c(noisy.F(f, 2));
    if (mesh.add_face(a, b, c) == Mesh::null_face())
      throw InvalidMeshError("peer cgal-smooth-shape: CGAL::Surface_mesh rejects face " +
                             std::to_string(f) + " (non-manifold or inconsistently oriented)");
  }
  // As the CGAL manual's example: border vertices stay fixed.
  auto fixed = mesh.add_property_map<VI, bool>("v:fixed", false).first;
  for (VI v : mesh.vertices()) fixed[v] = mesh.is_border(v);
  const auto t0 = Clock::now();
  const double c0 = thread_cpu();
  CGAL::Polygon_mesh_processing::smooth_shape(
      mesh, peer_value(p, "time"),
      CGAL::parameters::number_of_iterations(static_cast<unsigned>(peer_value(p, "iterations")))
          .vertex_is_constrained_map(fixed));
  PeerRun out;
  out.seconds = since(t0);
  out.cpu_seconds = thread_cpu() - c0;
  out.V.resize(noisy.V.rows(), 3);
  for (Eigen::Index i = 0; i < noisy.V.rows(); ++i) {
    const Point& q = mesh.point(VI(static_cast<Mesh::size_type>(i)));
    for (int c = 0; c < 3; ++c) out.V(i, c) = q[c];
  }
  // The faces as the Surface_mesh holds them; a face has no first corner there, so each cycle is
  // rotated to start at the input's first corner when it holds it (a changed face still differs).
  out.F.resize(static_cast<Eigen::Index>(mesh.number_of_faces()), 3);
  Eigen::Index row = 0;
  for (const auto f : mesh.faces()) {
    int cycle[3] = {-1, -1, -1}, n = 0;
    for (const VI v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      if (n < 3) cycle[n++] = static_cast<int>(v.idx());
    int start = 0;
    for (int s = 0; s < 3 && row < noisy.F.rows(); ++s)
      if (cycle[s] == noisy.F(row, 0)) start = s;
    for (int c = 0; c < 3; ++c) out.F(row, c) = cycle[(start + c) % 3];
    ++row;
  }
  return out;
}

}  // namespace

PeerRun run_cgal_peer(const PeerInfo& peer, const Params& parameters, const TriMesh& noisy) {
  const std::string name = peer.name;
  if (name == "cgal-bilateral") return bilateral(parameters, noisy);
  if (name == "cgal-smooth-shape") return smooth_shape(parameters, noisy);
  throw Error("peer " + name + ": no CGAL runner");
}

}  // namespace meshdenoise::tools::bench
