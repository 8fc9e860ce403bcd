#include <gtest/gtest.h>

#include "meshdenoise/topology.h"
#include "meshdenoise/errors.h"

#include "test_support.h"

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

TEST(Topology, ComponentScaleSpreadComparesTheComponentsMeanEdgeLengths) {
  // A unit square (two triangles: edges 1, 1, 1, 1, sqrt 2) and the same square at scale 0.1,
  // one file; a lone triangle of edges 10 joins only when one face is enough.
  TriMesh m;
  m.V.resize(11, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,                    // square
      5, 5, 5, 5.1, 5, 5, 5.1, 5.1, 5, 5, 5.1, 5,              // square x 0.1
      20, 0, 0, 30, 0, 0, 25, 10 * std::sqrt(0.75), 0;          // equilateral, edge 10
  m.F.resize(5, 3);
  m.F << 0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7, 8, 9, 10;
  const Topology t = build_topology(m.F, 11);
  ASSERT_EQ(t.num_components, 3);
  const double square = (4 + std::sqrt(2.0)) / 5;  // the unit square's mean edge length
  EXPECT_NEAR(component_scale_spread(m.V, t, 2), 10.0, 1e-9);
  EXPECT_NEAR(component_scale_spread(m.V, t, 1), 10.0 / (0.1 * square), 1e-9);
  EXPECT_EQ(component_scale_spread(m.V, t, 3), 1.0);  // no component of three faces
  const Topology one = build_topology(m.F.topRows(2), 11);
  EXPECT_EQ(component_scale_spread(m.V, one, 1), 1.0);
  EXPECT_THROW(component_scale_spread(m.V.topRows(4), t, 1), InvalidParameterError);
}

// The edges are numbered in (lo, hi) order and each edge lists its faces in (face, corner)
// order, as a comparison sort of the half-edges by (lo, hi, face, corner) gives them; the
// counting sort that builds them must agree with that sort exactly, also with repeated
// half-edges (non-manifold edges) and unreferenced vertices. Faces repeating a vertex are listed
// at no edge (their face_edges still name the edges along them).
namespace {
// Random faces over nv - 5 vertices (the last 5 unreferenced; many non-manifold edges and
// repeated corners), against a comparison sort of the half-edges and plain loops.
void expect_sorted_half_edge_order(int nv, int nf) {
  Faces F(nf, 3);
  std::uint32_t state = 12345;
  auto next = [&] { return static_cast<int>((state = state * 1664525u + 1013904223u) >> 8); };
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = next() % (nv - 5);
  struct H { int lo, hi, face, corner; };
  std::vector<H> he, repeating;
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3);
      const bool repeats = F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2);
      (repeats ? repeating : he).push_back({std::min(a, b), std::max(a, b), f, k});
    }
  ASSERT_GT(repeating.size(), 0u);
  std::sort(he.begin(), he.end(), [](const H& x, const H& y) {
    return std::tie(x.lo, x.hi, x.face, x.corner) < std::tie(y.lo, y.hi, y.face, y.corner);
  });
  const Topology t = build_topology(F, nv);
  EXPECT_EQ(t.num_unreferenced_vertices, 5);
  size_t i = 0;
  int boundary = 0, nonmanifold = 0;
  for (int e = 0; e < t.num_edges(); ++e) {
    boundary += t.edge_valence(e) == 1 ? 1 : 0;
    nonmanifold += t.edge_valence(e) > 2 ? 1 : 0;
    if (t.edge_valence(e) == 2) {
      const H& x = he[i];
      const H& y = he[i + 1];
      if (x.face != y.face) {
        EXPECT_EQ(t.face_neighbors(x.face, x.corner), y.face);
        EXPECT_EQ(t.face_neighbors(y.face, y.corner), x.face);
      }
    }
    for (int k = t.edge_face_offsets[e]; k < t.edge_face_offsets[e + 1]; ++k, ++i) {
      ASSERT_LT(i, he.size());
      EXPECT_EQ(t.edges(e, 0), he[i].lo);
      EXPECT_EQ(t.edges(e, 1), he[i].hi);
      EXPECT_EQ(t.edge_faces[static_cast<size_t>(k)], he[i].face);
      EXPECT_EQ(t.face_edges(he[i].face, he[i].corner), e);
    }
  }
  EXPECT_EQ(i, he.size());
  for (const H& h : repeating) {
    const int e = t.face_edges(h.face, h.corner);
    EXPECT_EQ(t.edges(e, 0), h.lo);
    EXPECT_EQ(t.edges(e, 1), h.hi);
    EXPECT_EQ(t.face_neighbors(h.face, h.corner), -1);
  }
  EXPECT_EQ(t.num_boundary_edges, boundary);
  EXPECT_EQ(t.num_nonmanifold_edges, nonmanifold);
  EXPECT_GT(t.num_nonmanifold_edges, 0);
  std::vector<int> offsets(static_cast<size_t>(nv) + 1, 0), faces;
  for (int v = 0; v < nv; ++v) {
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k)
        if (F(f, k) == v) faces.push_back(f);
    offsets[static_cast<size_t>(v) + 1] = static_cast<int>(faces.size());
  }
  EXPECT_EQ(t.vertex_face_offsets, offsets);
  EXPECT_EQ(t.vertex_faces, faces);
}
}  // namespace

// One chunk of half-edges (400 faces) and the parallel build's 64 (30000 faces), on one and two
// threads.
TEST(Topology, EdgeOrderIsTheSortedHalfEdgeOrder) {
  for (const int threads : {1, 2}) {
    test::ScopedThreads scoped(threads);
    expect_sorted_half_edge_order(60, 400);
    expect_sorted_half_edge_order(3000, 30000);
  }
}

TEST(Topology, AnIndexOutOfRangeNamesTheFirstFaceWithOne) {
  Faces F(40000, 3);
  for (int f = 0; f < F.rows(); ++f) F.row(f) << f % 7, (f + 1) % 7, (f + 3) % 7;
  F(30001, 2) = 7;
  F(25000, 1) = -1;
  try {
    build_topology(F, 7);
    FAIL() << "no error";
  } catch (const InvalidMeshError& e) {
    EXPECT_STREQ(e.what(), "face 25000 has a vertex index out of range");
  }
}

TEST(Topology, MeanEdgeLengthFromTheTopologyIsBitwiseTheSame) {
  // A shuffled noisy sphere (edges first met in scattered order) with a face repeating a vertex
  // and an edge shared by three faces: the same sum in the same order as mean_edge_length(V, F).
  TriMesh m = test::shuffled(test::with_noise(icosphere(3), 5, 0.3), 9);
  m.F.conservativeResize(m.F.rows() + 2, 3);
  m.F.row(m.F.rows() - 2) << m.F(0, 0), m.F(0, 0), m.F(3, 1);
  m.F.row(m.F.rows() - 1) << m.F(0, 0), m.F(0, 1), m.F(7, 2);
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  EXPECT_EQ(mean_edge_length(m.V, m.F, t), mean_edge_length(m.V, m.F));
  EXPECT_EQ(count_degenerate_faces(m.V, m.F, t), count_degenerate_faces(m.V, m.F));
  EXPECT_EQ(count_degenerate_faces(m.V, m.F, t), 1);
}

TEST(Topology, FacesThatRepeatAVertexAreListedAtNoEdge) {
  // A closed icosphere with faces [a, a, b] on one of its edges, [c, c, d] on a new edge and
  // [e, e, e], as vertex clustering leaves them: still closed, manifold and one component.
  const TriMesh s = icosphere(2);
  const Topology plain = build_topology(s.F, static_cast<int>(s.V.rows()));
  const int a = plain.edges(10, 0), b = plain.edges(10, 1);
  const int c = s.F(20, 0), d = s.F(40, 2);  // not an edge of the sphere
  Faces F(s.F.rows() + 3, 3);
  F.topRows(s.F.rows()) = s.F;
  F.bottomRows(3) << a, a, b, c, d, c, 7, 7, 7;
  const Topology t = build_topology(F, static_cast<int>(s.V.rows()));
  EXPECT_EQ(t.num_boundary_edges, 0);
  EXPECT_EQ(t.num_nonmanifold_edges, 0);
  EXPECT_EQ(t.num_inconsistent_edges, 0);
  EXPECT_EQ(t.num_components, 1);  // the added faces join the faces at their vertices
  EXPECT_EQ(t.edge_faces.size(), plain.edge_faces.size());
  // The sphere's own faces keep their neighbours; the added ones have none.
  EXPECT_EQ(t.face_neighbors.topRows(s.F.rows()), plain.face_neighbors);
  EXPECT_TRUE((t.face_neighbors.bottomRows(3).array() == -1).all());
  for (int e = 0; e < t.num_edges(); ++e) {
    const bool loop = t.edges(e, 0) == t.edges(e, 1);
    const bool new_edge = t.edges(e, 0) == std::min(c, d) && t.edges(e, 1) == std::max(c, d);
    EXPECT_EQ(t.edge_valence(e), loop || new_edge ? 0 : 2) << e;
  }
  // Each added face still names its edges.
  for (int k = 0; k < 3; ++k) EXPECT_GE(t.face_edges(s.F.rows(), k), 0);
}
