// The Zhang et al. 2018 vertex update on hand-built meshes: a mesh whose targets are its own
// normals does not move, also when a face repeats a vertex (each corner counted once on both
// sides of the normal equations).
#include <gtest/gtest.h>

#include "meshdenoise/mesh.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/vertex_update.h"
#include "test_support.h"

using namespace meshdenoise;
using namespace meshdenoise::test;

namespace {

// Every face's target is its current normal (zero for a degenerate face, which keeps its shape):
// X0 solves the normal equations, so every iteration returns it.
Vertices update_with_own_normals(const TriMesh& m) {
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  return update_vertices(m.V, m.F, t, face_normals(m.V, m.F), VertexUpdateOptions{}).V;
}

}  // namespace

TEST(VertexUpdate, OwnNormalsAreAFixedPoint) {
  const TriMesh m = with_noise(cube(6), 3);
  const double l = mean_edge_length(m.V, m.F);
  EXPECT_LT(max_row_distance(update_with_own_normals(m), m.V), 1e-10 * l);
}

TEST(VertexUpdate, FaceRepeatingAVertexKeepsTheFixedPoint) {
  TriMesh m = with_noise(cube(6), 3);
  const double l = mean_edge_length(m.V, m.F);
  const Eigen::Index nf = m.F.rows();
  m.F.conservativeResize(nf + 1, 3);
  m.F.row(nf) << m.F(0, 0), m.F(0, 0), m.F(0, 1);  // corners 0 and 1 at the same vertex
  ASSERT_EQ(face_normals(m.V, m.F).row(nf).squaredNorm(), 0.0);
  // Counting that face's two corners at F(0, 0) twice in the right-hand side (as the update did
  // before) moved the vertices by about 1.4 here.
  EXPECT_LT(max_row_distance(update_with_own_normals(m), m.V), 1e-10 * l);
}
