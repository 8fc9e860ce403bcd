#include <gtest/gtest.h>

#include "meshdenoise/topology.h"

#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

using namespace meshdenoise;

namespace {
// Two triangles sharing edge (1,2), consistently wound.
TriMesh two_triangles() {
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 2, 1, 3;
  return m;
}
}  // namespace

TEST(Topology, TwoTriangles) {
  const TriMesh m = two_triangles();
  const Topology t = build_topology(m.F, 4);
  EXPECT_EQ(t.num_edges(), 5);
  EXPECT_EQ(t.num_boundary_edges, 4);
  EXPECT_EQ(t.num_nonmanifold_edges, 0);
  EXPECT_EQ(t.num_inconsistent_edges, 0);
  EXPECT_EQ(t.num_components, 1);
  // Face 0 corner 0 is opposite edge (1,2), shared with face 1 (opposite its corner 2).
  EXPECT_EQ(t.face_neighbors(0, 0), 1);
  EXPECT_EQ(t.face_neighbors(1, 2), 0);
  EXPECT_EQ(t.face_edges(0, 0), t.face_edges(1, 2));
  EXPECT_EQ(t.face_neighbors(0, 1), -1);
}

TEST(Topology, NonManifoldEdgeCouplesNothing) {
  TriMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0;
  m.F.resize(3, 3);
  m.F << 0, 1, 2, 1, 0, 3, 0, 1, 4;  // three faces on edge (0,1)
  const Topology t = build_topology(m.F, 5);
  EXPECT_EQ(t.num_nonmanifold_edges, 1);
  EXPECT_EQ(t.face_neighbors(0, 2), -1);
  EXPECT_EQ(t.face_neighbors(1, 2), -1);
  EXPECT_EQ(t.num_components, 1);
}

TEST(Topology, OrientationFixesOneFlippedFace) {
  TriMesh m = two_triangles();
  m.F.row(1) << 1, 2, 3;  // reversed winding
  Topology t = build_topology(m.F, 4);
  EXPECT_EQ(t.num_inconsistent_edges, 1);
  const OrientationReport r = orient_consistently(m.V, m.F, t);
  EXPECT_EQ(r.flipped_faces, 1);
  EXPECT_EQ(r.non_orientable_components, 0);
  t = build_topology(m.F, 4);
  EXPECT_EQ(t.num_inconsistent_edges, 0);
}

TEST(Topology, ComponentsAndUnreferencedVertices) {
  TriMesh m;
  m.V.resize(7, 3);
  m.V.setRandom();
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 3, 4, 5;
  const Topology t = build_topology(m.F, 7);
  EXPECT_EQ(t.num_components, 2);
  EXPECT_EQ(t.num_unreferenced_vertices, 1);
  EXPECT_EQ(t.num_boundary_edges, 6);
}

// The edges are numbered in (lo, hi) order and each edge lists its faces in (face, corner)
// order, as a comparison sort of the half-edges by (lo, hi, face, corner) gives them; the
// counting sort that builds them must agree with that sort exactly, also with repeated
// half-edges (non-manifold edges, faces repeating a vertex) and unreferenced vertices.
TEST(Topology, EdgeOrderIsTheSortedHalfEdgeOrder) {
  const int nv = 60, nf = 400;
  Faces F(nf, 3);
  std::uint32_t state = 12345;
  auto next = [&] { return static_cast<int>((state = state * 1664525u + 1013904223u) >> 8); };
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = next() % (nv - 5);  // the last 5 unreferenced
  struct H { int lo, hi, face, corner; };
  std::vector<H> he;
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3);
      he.push_back({std::min(a, b), std::max(a, b), f, k});
    }
  std::sort(he.begin(), he.end(), [](const H& x, const H& y) {
    return std::tie(x.lo, x.hi, x.face, x.corner) < std::tie(y.lo, y.hi, y.face, y.corner);
  });
  const Topology t = build_topology(F, nv);
  EXPECT_EQ(t.num_unreferenced_vertices, 5);
  size_t i = 0;
  for (int e = 0; e < t.num_edges(); ++e) {
    for (int k = t.edge_face_offsets[e]; k < t.edge_face_offsets[e + 1]; ++k, ++i) {
      ASSERT_LT(i, he.size());
      EXPECT_EQ(t.edges(e, 0), he[i].lo);
      EXPECT_EQ(t.edges(e, 1), he[i].hi);
      EXPECT_EQ(t.edge_faces[static_cast<size_t>(k)], he[i].face);
      EXPECT_EQ(t.face_edges(he[i].face, he[i].corner), e);
    }
  }
  EXPECT_EQ(i, he.size());
  EXPECT_GT(t.num_nonmanifold_edges, 0);
}
