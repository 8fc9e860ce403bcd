#include <gtest/gtest.h>

#include <set>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "test_support.h"

using namespace meshdenoise;

namespace {

TriMesh triangle(Eigen::RowVector3d a, Eigen::RowVector3d b, Eigen::RowVector3d c) {
  TriMesh m;
  m.V.resize(3, 3);
  m.V << a, b, c;
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  return m;
}

}  // namespace

TEST(Metrics, TiltedTriangleGivesThetaSquared) {
  const TriMesh ref = triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  for (double alpha : {0.3, 1.2, 2.5, 1e-7}) {
    const TriMesh tilted = triangle({0, 0, 0}, {1, 0, 0}, {0, std::cos(alpha), std::sin(alpha)});
    const NormalError e = normal_error(tilted.V, ref.V, ref.F);
    EXPECT_NEAR(e.msae, alpha * alpha, 1e-15 * alpha * alpha + 1e-30);
    EXPECT_NEAR(e.mean_angle_deg, alpha * 180 / std::numbers::pi, 1e-12 * alpha);
    EXPECT_EQ(e.flipped, alpha > std::numbers::pi / 2 ? 1 : 0);
  }
  // Reversed winding: theta = pi, flipped.
  const TriMesh reversed = triangle({0, 0, 0}, {0, 1, 0}, {1, 0, 0});
  Eigen::VectorXd theta = face_normal_angles(reversed.V, ref.V, ref.F);
  EXPECT_NEAR(theta(0), std::numbers::pi, 1e-15);
}

TEST(Metrics, DegenerateFaces) {
  const TriMesh ref = triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  const TriMesh flat = triangle({0, 0, 0}, {1, 0, 0}, {2, 0, 0});
  EXPECT_EQ(face_normal_angles(flat.V, ref.V, ref.F)(0), std::numbers::pi / 2);
  EXPECT_EQ(face_normal_angles(ref.V, flat.V, ref.F)(0), std::numbers::pi / 2);
  EXPECT_EQ(face_normal_angles(flat.V, flat.V, ref.F)(0), 0.0);
  EXPECT_EQ(normal_error(flat.V, ref.V, ref.F).flipped, 0);
}

TEST(Metrics, ThinFaces) {
  // Isosceles on a unit base with height h: quality 2 sqrt(3) h / (1.5 + 2 h^2), 0.228 at
  // h = 0.1 (thin), 0.439 at h = 0.2; the equilateral one has quality 1; a collapsed face is thin.
  const double s3 = std::sqrt(3.0) / 2;
  for (const auto& [h, thin] : {std::pair{0.1, 1}, {0.2, 0}, {s3, 0}, {0.0, 1}}) {
    const TriMesh t = triangle({0, 0, 0}, {1, 0, 0}, {0.5, h, 0});
    EXPECT_EQ(count_thin_faces(t.V, t.F), thin) << h;
  }
  // At the threshold: quality 0.3 exactly is not thin (h solves 2 sqrt(3) h = 0.3 (1.5 + 2 h^2)).
  const double q = kThinFaceQuality, a = 2 * q, b = -2 * std::sqrt(3.0), c = 1.5 * q;
  const double h = (-b - std::sqrt(b * b - 4 * a * c)) / (2 * a);
  const TriMesh below = triangle({0, 0, 0}, {1, 0, 0}, {0.5, h * (1 - 1e-9), 0});
  const TriMesh above = triangle({0, 0, 0}, {1, 0, 0}, {0.5, h * (1 + 1e-9), 0});
  EXPECT_EQ(count_thin_faces(below.V, below.F), 1);
  EXPECT_EQ(count_thin_faces(above.V, above.F), 0);
  // Counted per face: a cube stretched 6 times along z has 2/3 of its faces thin.
  TriMesh box = cube(4);
  box.V.col(2) *= 6.0;
  EXPECT_EQ(count_thin_faces(box.V, box.F), 2 * static_cast<int>(box.F.rows()) / 3);
}

TEST(Metrics, IdenticalMeshesGiveZero) {
  const TriMesh m = cad_part(10);
  const NormalError n = normal_error(m.V, m.V, m.F);
  EXPECT_EQ(n.msae, 0.0);
  EXPECT_EQ(n.mean_angle_deg, 0.0);
  EXPECT_EQ(n.flipped, 0);
  const VertexError v = vertex_error(m, m);
  EXPECT_LT(v.ev2, 1e-15);
  EXPECT_LT(v.ev2_bbox, 1e-15);
}

TEST(Metrics, MismatchedSizes) {
  const TriMesh a = cube(2), b = cube(3);
  EXPECT_THROW(normal_error(a.V, b.V, a.F), MismatchError);
  EXPECT_THROW(face_normal_angles(a.V, b.V, a.F), MismatchError);
  Faces bad = a.F;
  bad(0, 1) = 1000;
  EXPECT_THROW(normal_error(a.V, a.V, bad), InvalidMeshError);
  // E_v,2 accepts any connectivity: cube(2) against cube(3) is fine (same surface).
  EXPECT_LT(vertex_error(a, b).ev2, 1e-15);
  EXPECT_THROW(vertex_error(a, TriMesh{b.V, Faces(0, 3)}), InvalidMeshError);
}

TEST(Metrics, PlaneOffsetGivesTheOffset) {
  const TriMesh ref = plane_grid(10, 2.0);
  TriMesh result = plane_grid(7, 1.5);  // different connectivity, inside the reference
  const double d = 0.0125;
  result.V.col(2).array() += d;
  const VertexError e = vertex_error(result, ref);
  EXPECT_NEAR(e.ev2, d, 1e-15);
  EXPECT_NEAR(e.ev2_bbox, d / (2 * std::sqrt(2.0)), 1e-15);
  // Scale invariance of the normalised figure.
  const VertexError big = vertex_error(TriMesh{result.V * 1000.0, result.F},
                                       TriMesh{ref.V * 1000.0, ref.F});
  EXPECT_NEAR(big.ev2, 1000 * d, 1e-12);
  EXPECT_NEAR(big.ev2_bbox, e.ev2_bbox, 1e-15);
}

TEST(Metrics, DistanceIsToTheTriangleNotItsPlane) {
  const TriMesh ref = triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  // Every result vertex carries the same area weight, so E_v,2^2 = mean of the squared distances.
  // (0.5,-1,0): beyond edge y=0, d^2 = 1 (plane distance 0). (0.7,-1.5,1): beyond the same edge,
  // d^2 = 1.5^2 + 1. (-1,-2,0): beyond vertex 0, d^2 = 1 + 4.
  const TriMesh result = triangle({0.5, -1, 0}, {0.7, -1.5, 1}, {-1, -2, 0});
  const VertexError e = vertex_error(result, ref);
  EXPECT_NEAR(e.ev2, std::sqrt((1 + 3.25 + 5) / 3), 1e-14);
  // Above the interior it is the plane distance.
  const TriMesh above = triangle({0.2, 0.2, 0.5}, {0.3, 0.2, 0.5}, {0.2, 0.3, 0.5});
  EXPECT_NEAR(vertex_error(above, ref).ev2, 0.5, 1e-15);
}

TEST(Metrics, ScaledSphereOnTwoThreads) {
  // 10242 vertices: the threaded path. A vertex pushed radially off a convex polyhedron whose
  // vertices lie on a sphere is closest to its own original vertex, so every distance is eps.
  const TriMesh ref = icosphere(5);
  const double eps = 1e-3;
  const TriMesh result{ref.V * (1 + eps), ref.F};
  const VertexError e = vertex_error(result, ref);
  EXPECT_NEAR(e.ev2, eps, 1e-14);
  EXPECT_NEAR(e.ev2_bbox, eps / bounding_box_diagonal(ref.V, ref.F), 1e-14);
}

TEST(Metrics, FandiskNoisyReferenceValues) {
  const std::filesystem::path dir = std::filesystem::path(MESHDENOISE_DATA_DIR) / "pairs/fandisk-0.3";
  if (!std::filesystem::exists(dir / "noisy.obj")) GTEST_SKIP() << "no data at " << dir;
  const TriMesh clean = read_mesh((dir / "clean.obj").string());
  const TriMesh noisy = read_mesh((dir / "noisy.obj").string());
  ASSERT_EQ(clean.V.rows(), 6475);
  ASSERT_EQ(noisy.F.rows(), 12946);
  ASSERT_TRUE(clean.F == noisy.F);
  const NormalError n = normal_error(noisy.V, clean.V, clean.F);
  EXPECT_NEAR(n.msae, 0.302, 0.01 * 0.302);
  EXPECT_NEAR(n.mean_angle_deg, 28.4, 0.01 * 28.4);
  // Noise is 0.3 mean edge lengths along normals: E_v,2 is a fraction of that, but not tiny.
  const VertexError v = vertex_error(TriMesh{noisy.V, clean.F}, clean);
  const double l = mean_edge_length(clean.V, clean.F);
  EXPECT_GT(v.ev2, 0.1 * l);
  EXPECT_LT(v.ev2, 0.35 * l);
}

// Each unique edge once, summed in the order of first occurrence: exact on a hand-built square,
// and the same bits as a set-based reference on a larger mesh.
TEST(Metrics, MeanEdgeLengthCountsEachEdgeOnceInFaceOrder) {
  Vertices V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Faces F(4, 3);
  F << 0, 1, 2, 0, 2, 3, 2, 1, 0, 1, 1, 0;  // the third repeats the first reversed; the fourth is degenerate
  EXPECT_DOUBLE_EQ(mean_edge_length(V, F), (4 + std::sqrt(2.0)) / 5);
  // icosphere(3) runs serially, icosphere(6) (81,920 faces) in parallel: both on one and two
  // threads, and with every face's corners rotated (other first occurrences, another sum).
  for (const int subdivisions : {3, 6}) {
    TriMesh m = icosphere(subdivisions);
    NoiseOptions o;
    o.level = 0.3;
    const Vertices W = add_noise(m.V, m.F, o);
    for (Eigen::Index f = 0; f < m.F.rows(); f += 3) m.F.row(f) << m.F(f, 1), m.F(f, 2), m.F(f, 0);
    std::set<std::pair<int, int>> seen;
    double sum = 0;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        int i = m.F(f, k), j = m.F(f, (k + 1) % 3);
        if (i > j) std::swap(i, j);
        if (i != j && seen.insert({i, j}).second) sum += (W.row(i) - W.row(j)).norm();
      }
    for (const int threads : {1, 2}) {
      test::ScopedThreads t(threads);
      EXPECT_EQ(mean_edge_length(W, m.F), sum / static_cast<double>(seen.size()));
    }
  }
}
