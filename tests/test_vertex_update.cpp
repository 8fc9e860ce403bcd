// The Zhang et al. 2018 vertex update on hand-built meshes: a mesh whose targets are its own
// normals does not move, also when a face repeats a vertex (each corner counted once on both
// sides of the normal equations); the CG steps (VertexSolver::ConjugateGradient) against the
// exact solves.
#include <gtest/gtest.h>

#include <cmath>

#include "meshdenoise/errors.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/vertex_update.h"
#include "test_support.h"

using namespace meshdenoise;
using namespace meshdenoise::test;

namespace {

// Every face's target is its current normal (zero for a degenerate face, which keeps its shape):
// X0 solves the normal equations, so every iteration returns it.
Vertices update_with_own_normals(const TriMesh& m, VertexSolver solver = VertexSolver::Automatic) {
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  VertexUpdateOptions o;
  o.solver = solver;
  return update_vertices(m.V, m.F, t, face_normals(m.V, m.F), o).V;
}

// A noisy icosphere(5): 10,242 vertices, the clean normals as targets.
VertexUpdateCase sphere_case() { return vertex_update_case(5); }

PositionResult update_with(const VertexUpdateCase& k, VertexSolver solver, const Vertices& V) {
  VertexUpdateOptions o;
  o.solver = solver;
  o.iterations = 8;  // a unit test: enough for the steps to have shrunk
  return update_vertices(V, k.mesh.F, k.topo, k.targets, o);
}

}  // namespace

TEST(VertexUpdate, OwnNormalsAreAFixedPoint) {
  const TriMesh m = with_noise(cube(6), 3);
  const double l = mean_edge_length(m.V, m.F);
  EXPECT_LT(max_row_distance(update_with_own_normals(m), m.V), 1e-10 * l);
}

TEST(VertexUpdate, NonFiniteTargetsAreAnError) {
  // NaN targets once left V unchanged with a NaN residual, as if they had been used.
  const TriMesh m = icosphere(2);
  const Topology topo = build_topology(m.F, static_cast<int>(m.V.rows()));
  Vectors targets = face_normals(m.V, m.F);
  targets(7, 1) = std::nan("");
  EXPECT_THROW(update_vertices(m.V, m.F, topo, targets, {}), InvalidParameterError);
  targets(7, 1) = INFINITY;
  EXPECT_THROW(update_vertices(m.V, m.F, topo, targets, {}), InvalidParameterError);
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

TEST(VertexUpdate, FarFromTheOriginTheFixedPointHoldsToItsRoundOff) {
  // Georeferenced scans sit 1e6-1e8 from the origin with millimetre edges. Solved in absolute
  // coordinates, the right-hand side's cancellation lost ~3000x the coordinates' round-off
  // (a flat plane at 1e8 moved 4.7e-5 = 9.5e-4 l).
  for (const double offset : {1e6, 1e8})
    for (const VertexSolver solver : {VertexSolver::Cholesky, VertexSolver::ConjugateGradient}) {
      TriMesh m = with_noise(cube(6), 3);
      m.V.col(0).array() += offset;
      m.V.col(2).array() -= 0.5 * offset;
      const double ulp = std::nextafter(offset, INFINITY) - offset;
      EXPECT_LE(max_row_distance(update_with_own_normals(m, solver), m.V), 8 * ulp) << offset;
    }
}

TEST(VertexUpdate, CgOwnNormalsAreAFixedPoint) {
  // Every step's right-hand side is zero up to round-off, so the steps are too.
  const TriMesh m = with_noise(cube(6), 3);
  const double l = mean_edge_length(m.V, m.F);
  EXPECT_LT(max_row_distance(update_with_own_normals(m, VertexSolver::ConjugateGradient), m.V),
            1e-10 * l);
}

TEST(VertexUpdate, CgStepsAgreeWithTheExactSolves) {
  const VertexUpdateCase k = sphere_case();
  const double l = mean_edge_length(k.mesh.V, k.mesh.F);
  const PositionResult exact = update_with(k, VertexSolver::Cholesky, k.mesh.V);
  const PositionResult cg = update_with(k, VertexSolver::ConjugateGradient, k.mesh.V);
  EXPECT_GT(cg.profile.count_of("cg iterations"), 0);
  EXPECT_EQ(exact.profile.count_of("cg iterations"), 0);
  const double msae_exact = normal_error(exact.V, k.clean.V, k.mesh.F).msae;
  const double msae_cg = normal_error(cg.V, k.clean.V, k.mesh.F).msae;
  const double msae_noisy = normal_error(k.mesh.V, k.clean.V, k.mesh.F).msae;
  EXPECT_LT(msae_exact, 0.05 * msae_noisy);
  EXPECT_NEAR(msae_cg, msae_exact, 0.01 * msae_exact);
  const double rms = std::sqrt((cg.V - exact.V).rowwise().squaredNorm().mean());
  EXPECT_LT(rms, 0.02 * l);  // 0.005 l here
  EXPECT_FALSE(cg.V == exact.V);
}

TEST(VertexUpdate, AutomaticSolvesExactlyBelowTheBound) {
  const VertexUpdateCase k = sphere_case();
  ASSERT_LT(k.mesh.V.rows(), kIterativeVertexRows);
  EXPECT_TRUE(update_with(k, VertexSolver::Automatic, k.mesh.V).V ==
              update_with(k, VertexSolver::Cholesky, k.mesh.V).V);
}

TEST(VertexUpdate, CgStepsFollowATranslation) {
  // Each step is solved relative to its own residual, so a mesh far from the origin gets the
  // same steps (up to round-off in its coordinates).
  const VertexUpdateCase k = sphere_case();
  const double l = mean_edge_length(k.mesh.V, k.mesh.F);
  const Eigen::RowVector3d shift(1000.0, -2000.0, 500.0);
  const Vertices moved = k.mesh.V.rowwise() + shift;
  const Vertices at_origin = update_with(k, VertexSolver::ConjugateGradient, k.mesh.V).V;
  const Vertices back = update_with(k, VertexSolver::ConjugateGradient, moved).V.rowwise() - shift;
  EXPECT_LT(max_row_distance(back, at_origin), 1e-6 * l);
}
