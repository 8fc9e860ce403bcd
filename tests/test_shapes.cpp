#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "meshdenoise/errors.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"

using namespace meshdenoise;

namespace {

double signed_volume(const TriMesh& m) {
  double v = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}

// Closed, manifold, one component, consistently and outward oriented, welded, no slivers.
void expect_closed_solid(const TriMesh& m, int euler = 2) {
  validate_mesh(m);
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  EXPECT_EQ(t.num_boundary_edges, 0);
  EXPECT_EQ(t.num_nonmanifold_edges, 0);
  EXPECT_EQ(t.num_inconsistent_edges, 0);
  EXPECT_EQ(t.num_components, 1);
  EXPECT_EQ(t.num_unreferenced_vertices, 0);
  // Welded: an unwelded seam would show as boundary edges and break V - E + F.
  EXPECT_EQ(m.V.rows() - t.num_edges() + m.F.rows(), euler);
  EXPECT_GT(signed_volume(m), 0);
  EXPECT_EQ(count_degenerate_faces(m.V, m.F, 1e-3), 0);
}

}  // namespace

TEST(Shapes, PlaneGrid) {
  const TriMesh m = plane_grid(4, 2.0);
  EXPECT_EQ(m.V.rows(), 25);
  EXPECT_EQ(m.F.rows(), 32);
  const Topology t = build_topology(m.F, 25);
  EXPECT_EQ(t.num_boundary_edges, 16);
  EXPECT_EQ(t.num_inconsistent_edges, 0);
  EXPECT_EQ(t.num_nonmanifold_edges, 0);
  EXPECT_EQ(t.num_components, 1);
  EXPECT_EQ(m.V.col(2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(m.V.col(0).minCoeff(), -1.0);
  EXPECT_EQ(m.V.col(1).maxCoeff(), 1.0);
  EXPECT_EQ(m.V(2 * 5 + 3, 0), 0.5);  // vertex (i=3, j=2)
  EXPECT_EQ(m.V(2 * 5 + 3, 1), 0.0);
  const Vectors N = face_normals(m.V, m.F);
  for (Eigen::Index f = 0; f < N.rows(); ++f) EXPECT_EQ(N(f, 2), 1.0);
  EXPECT_NEAR(face_areas(m.V, m.F).sum(), 4.0, 1e-12);
}

TEST(Shapes, Cube) {
  for (int n : {1, 3, 8}) {
    const TriMesh m = cube(n);
    EXPECT_EQ(m.V.rows(), 6 * n * n + 2);
    EXPECT_EQ(m.F.rows(), 12 * n * n);
    expect_closed_solid(m);
    EXPECT_NEAR(signed_volume(m), 1.0, 1e-12);
    EXPECT_EQ(m.V.maxCoeff(), 0.5);
    EXPECT_EQ(m.V.minCoeff(), -0.5);
    EXPECT_NEAR(mean_edge_length(m.V, m.F), (2 + std::sqrt(2.0)) / 3 / n, 1e-12);
  }
}

TEST(Shapes, Icosphere) {
  for (int s : {0, 1, 3}) {
    const TriMesh m = icosphere(s);
    const int p = 1 << (2 * s);
    EXPECT_EQ(m.V.rows(), 10 * p + 2);
    EXPECT_EQ(m.F.rows(), 20 * p);
    expect_closed_solid(m);
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) EXPECT_NEAR(m.V.row(v).norm(), 1.0, 1e-15);
  }
  // Volume approaches 4/3 pi from below.
  const double v = signed_volume(icosphere(4));
  EXPECT_LT(v, 4.0 / 3 * std::numbers::pi);
  EXPECT_GT(v, 0.99 * 4.0 / 3 * std::numbers::pi);
}

TEST(Shapes, SubdivideMidpointOneTriangle) {
  TriMesh t;
  t.V.resize(3, 3);
  t.V << 0, 0, 0, 2, 0, 0, 0, 4, 0;
  t.F.resize(1, 3);
  t.F << 0, 1, 2;
  const TriMesh s = subdivide_midpoint(t);
  ASSERT_EQ(s.V.rows(), 6);
  ASSERT_EQ(s.F.rows(), 4);
  EXPECT_TRUE(s.V.topRows(3) == t.V);
  // Each corner face holds its corner and the two midpoints of the edges at that corner.
  const Topology topo = build_topology(t.F, 3);
  for (int k = 0; k < 3; ++k) {
    const int e = topo.face_edges(0, k);  // opposite corner k
    const Eigen::RowVector3d mid = 0.5 * (t.V.row(topo.edges(e, 0)) + t.V.row(topo.edges(e, 1)));
    EXPECT_TRUE(s.V.row(3 + e) == mid);
    EXPECT_EQ(s.F(3, k), 3 + e);
  }
  for (int k = 0; k < 3; ++k) EXPECT_EQ(s.F(k, 0), k);
  // Same winding: every child normal is +z, areas sum to the parent's (4 = 1/2 * 2 * 4).
  double area = 0;
  for (int f = 0; f < 4; ++f) {
    const Eigen::RowVector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a);
    EXPECT_GT(n.z(), 0);
    EXPECT_DOUBLE_EQ(n.norm() / 2, 1.0);
    area += n.norm() / 2;
  }
  EXPECT_DOUBLE_EQ(area, 4.0);
}

TEST(Shapes, SubdivideMidpointKeepsASolid) {
  const TriMesh c = cube(2);
  const TriMesh s = subdivide_midpoint(c);
  const Topology topo = build_topology(c.F, static_cast<int>(c.V.rows()));
  EXPECT_EQ(s.V.rows(), c.V.rows() + topo.num_edges());
  EXPECT_EQ(s.F.rows(), 4 * c.F.rows());
  expect_closed_solid(s);
  EXPECT_NEAR(signed_volume(s), 1.0, 1e-12);
  // icosphere(s + 1) is icosphere(s) subdivided with the new vertices projected on the sphere.
  TriMesh i = subdivide_midpoint(icosphere(1));
  i.V.bottomRows(i.V.rows() - icosphere(1).V.rows()).rowwise().normalize();
  const TriMesh i2 = icosphere(2);
  EXPECT_TRUE(i.F == i2.F);
  EXPECT_TRUE(i.V == i2.V);
  TriMesh bad = c;
  bad.F(0, 0) = 1000;
  EXPECT_THROW(subdivide_midpoint(bad), InvalidMeshError);
}

TEST(Shapes, CadPartIsAClosedSolid) {
  for (int r : {4, 10, 40}) {
    SCOPED_TRACE(r);
    const TriMesh m = cad_part(r);
    expect_closed_solid(m);
  }
}

TEST(Shapes, CadPartDefault) {
  const TriMesh m = cad_part();
  EXPECT_EQ(m.V.rows(), 6029);
  EXPECT_EQ(m.F.rows(), 12054);
  EXPECT_EQ(m.F.rows(), 2 * m.V.rows() - 4);  // genus 0
  // Exact solid is 2.4 + pi 0.5^2 0.5; the inscribed polygon of the boss is slightly smaller.
  const double exact = 2.4 + std::numbers::pi * 0.25 * 0.5;
  EXPECT_LT(signed_volume(m), exact);
  EXPECT_GT(signed_volume(m), 0.999 * exact);
  EXPECT_EQ(m.V.col(2).minCoeff(), 0.0);
  EXPECT_EQ(m.V.col(2).maxCoeff(), 1.1);
  EXPECT_EQ(m.V.col(0).minCoeff(), -1.0);
  EXPECT_EQ(m.V.col(1).maxCoeff(), 1.0);
  // Roughly uniform triangles: edge length near 2 / resolution, areas within a small range.
  EXPECT_NEAR(mean_edge_length(m.V, m.F), 0.05 * (2 + std::sqrt(2.0)) / 3, 0.01);
  const Eigen::VectorXd A = face_areas(m.V, m.F);
  EXPECT_LT(A.maxCoeff() / A.minCoeff(), 2.5);  // measured 1.91
  double min_angle = std::numbers::pi;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::RowVector3d a = m.V.row(m.F(f, k)), b = m.V.row(m.F(f, (k + 1) % 3)),
                               c = m.V.row(m.F(f, (k + 2) % 3));
      min_angle = std::min(min_angle, std::acos((b - a).normalized().dot((c - a).normalized())));
    }
  EXPECT_GT(min_angle, 20 * std::numbers::pi / 180);  // measured 23.3 degrees
  // Sharp features exist: many interior edges with dihedral angles near 90 degrees, and the rest
  // (flat and the boss's side) are nearly flat.
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  const Vectors N = face_normals(m.V, m.F);
  int sharp = 0, other = 0;
  for (int e = 0; e < t.num_edges(); ++e) {
    const int f0 = t.edge_faces[t.edge_face_offsets[e]], f1 = t.edge_faces[t.edge_face_offsets[e] + 1];
    const double angle = std::acos(std::clamp(N.row(f0).dot(N.row(f1)), -1.0, 1.0));
    if (std::abs(angle - std::numbers::pi / 2) < 0.1) ++sharp;
    else if (angle > 0.15) ++other;
  }
  // 8 box edges of 40 segments + 4 vertical of 12 + 2 circles of 63.
  EXPECT_EQ(sharp, 8 * 40 + 4 * 12 + 2 * 63);
  EXPECT_EQ(other, 0);
}

TEST(Shapes, Validation) {
  EXPECT_THROW(plane_grid(0, 1.0), InvalidParameterError);
  EXPECT_THROW(plane_grid(2, 0.0), InvalidParameterError);
  EXPECT_THROW(plane_grid(2, std::nan("")), InvalidParameterError);
  EXPECT_THROW(cube(0), InvalidParameterError);
  EXPECT_THROW(icosphere(-1), InvalidParameterError);
  EXPECT_THROW(icosphere(10), InvalidParameterError);
  EXPECT_THROW(cad_part(3), InvalidParameterError);
  try {
    cad_part(2000);
    FAIL();
  } catch (const InvalidParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos);
  }
}

TEST(Shapes, ConnectedPatchWalksSharedVerticesFromTheSeed) {
  const TriMesh m = cube(3);  // 108 faces, one component
  const Topology topo = build_topology(m.F, static_cast<int>(m.V.rows()));
  const TriMesh p = connected_patch(m.V, m.F, topo, 5, 20);
  ASSERT_EQ(p.F.rows(), 20);
  // The seed comes first, its vertices numbered 0, 1, 2 at their original positions.
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(p.F(0, k), k);
    EXPECT_EQ(p.V.row(k), m.V.row(m.F(5, k)));
  }
  // Every later face shares a vertex with an earlier one; every vertex is used.
  std::vector<char> used(static_cast<size_t>(p.V.rows()), 0);
  for (int k = 0; k < 3; ++k) used[static_cast<size_t>(p.F(0, k))] = 1;
  for (Eigen::Index f = 1; f < p.F.rows(); ++f) {
    bool shares = false;
    for (int k = 0; k < 3; ++k) shares = shares || used[static_cast<size_t>(p.F(f, k))];
    EXPECT_TRUE(shares) << f;
    for (int k = 0; k < 3; ++k) used[static_cast<size_t>(p.F(f, k))] = 1;
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), 1), p.V.rows());
  // Asking for more than the component gives the whole of it.
  EXPECT_EQ(connected_patch(m.V, m.F, topo, 0, 1000).F.rows(), m.F.rows());
  EXPECT_THROW(connected_patch(m.V, m.F, topo, 108, 5), InvalidParameterError);
}
