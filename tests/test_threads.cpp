// Thread-count independence: ASO's guide normals (--guided-weights) and its N-step with the
// incomplete Cholesky CG (factorisation and sweeps over 8 parts above 32768 faces), the parallel loops of RHM (neighbourhood growth and its
// per-face cache, fairing), L0 (coefficients, threshold, gathered right-hand side and matrix values, CG)
// and the bilateral filters (rings, weights, CG) and the vertex update's subtree solves give the
// same bits on one thread and on two; so does the auto trial, whose runs are spread over the
// threads.
#include <gtest/gtest.h>

#include <omp.h>
#include <tuple>
#include <utility>

#include "meshdenoise/aso.h"
#include "meshdenoise/bilateral.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/l0.h"
#include "meshdenoise/neighborhoods.h"
#include "meshdenoise/rhm.h"
#include "meshdenoise/select_options.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/vertex_update.h"
#include "test_support.h"

#include "../src/cholmod_factor.h"
#include "../src/thread_budget.h"

using namespace meshdenoise;

namespace {

// 2562 vertices, 5120 faces: more than one 2048-row block of the CG sums, uneven thread ranges.
const TriMesh& mesh() {
  static const TriMesh m = test::with_noise(icosphere(4), 7, 0.3);
  return m;
}

const Topology& topology() {
  static const Topology t = build_topology(mesh().F, static_cast<int>(mesh().V.rows()));
  return t;
}

// f() on one thread, then on two; restores the thread count. The thread guard is off, so a
// busy machine does not turn the two into one.
template <class Fn>
auto on_one_and_two(Fn&& f) {
  detail::ScopedThreadBudgetOverride no_guard;
  auto one = [&] {
    test::ScopedThreads t(1);
    return f();
  }();
  test::ScopedThreads t(2);
  auto two = f();
  return std::make_pair(one, two);
}

}  // namespace

TEST(Threads, RhmSameBits) {
  RhmOptions o;
  o.iterations = 15;
  o.fairing = 0.5;  // large early moves: some faces grow their neighbourhoods afresh
  const auto [one, two] = on_one_and_two(
      [&] { return rhm_denoise(mesh().V, mesh().F, topology(), o).V; });
  EXPECT_TRUE(one == two);
  EXPECT_FALSE(one == mesh().V);
}

TEST(Threads, L0SameBits) {
  L0Options o;
  o.beta_max = 1;  // 20 rounds
  const auto [one, two] = on_one_and_two(
      [&] { return l0_denoise(mesh().V, mesh().F, topology(), o).V; });
  EXPECT_TRUE(one == two);
  EXPECT_FALSE(one == mesh().V);
}

TEST(Threads, BilateralSameBits) {
  BnfLocalOptions local;
  local.iterations = 5;
  const auto [one, two] = on_one_and_two([&] {
    return std::make_pair(
        bnf_global_filter_normals(mesh().V, mesh().F, topology(), BnfGlobalOptions{}).normals,
        bnf_local_filter_normals(mesh().V, mesh().F, topology(), local).normals);
  });
  EXPECT_TRUE(one.first == two.first);
  EXPECT_TRUE(one.second == two.second);
}

TEST(Threads, RingsAndLengthUnitSameOnAnyCount) {
  const auto [one, two] = on_one_and_two([&] {
    const FaceRings r = face_vertex_rings(mesh().F, topology());
    return std::make_tuple(r.offsets, r.faces, mean_centroid_distance(mesh().V, mesh().F, topology()));
  });
  EXPECT_EQ(std::get<0>(one), std::get<0>(two));
  EXPECT_EQ(std::get<1>(one), std::get<1>(two));
  EXPECT_EQ(std::get<2>(one), std::get<2>(two));
}

TEST(Threads, AutoTrialSameScoresAndChoice) {
  const TriMesh in = test::with_noise(cube(12), 3, 0.4);  // 1728 faces: both stages run
  const MeshEstimate e = estimate(in.V, in.F);
  ASSERT_GE(e.noise_level, SelectOptions{}.method_min_noise);
  SelectOptions o;
  o.patch_faces = 500;
  o.patches = 2;
  const auto [one, two] = on_one_and_two([&] {
    const Selection s = select_aso_options(in.V, in.F, e, AsoOptions{}, o);
    std::vector<double> scores;
    for (const SelectCandidate& c : s.candidates) {
      scores.push_back(c.score);
      scores.push_back(c.method_score);
      scores.push_back(c.correlation);
      scores.push_back(c.sure);
    }
    return std::make_pair(s.chosen, scores);
  });
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
  EXPECT_EQ(one.second.size(), 44u);  // eleven candidates: the method level ran (bnf-global its last)
}

// 81920 faces: the incomplete Cholesky of the N-step (chosen: auto would take Jacobi below 150K
// faces) over 8 parts and its interface, with the CG's columns over the threads.
TEST(Threads, AsoGuidedWeightsSameBits) {
  AsoOptions o = AsoOptions::preset("cad");
  o.guided_weights = true;
  o.iterations = 6;
  const auto [one, two] =
      on_one_and_two([&] { return aso_filter_normals(mesh().V, mesh().F, topology(), o).normals; });
  EXPECT_TRUE(one == two);
}

TEST(Threads, AsoIncompleteCholeskySameBits) {
  static const TriMesh m = test::with_noise(icosphere(6), 5, 0.3);
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  AsoOptions o = AsoOptions::preset("smooth");
  o.iterations = 4;
  o.cg_preconditioner = CgPreconditioner::IncompleteCholesky;
  const auto [one, two] =
      on_one_and_two([&] { return aso_filter_normals(m.V, m.F, t, o).normals; });
  EXPECT_TRUE(one == two);
}

// The vertex update's solves run on subtrees of the elimination tree on two threads (from
// CholmodFactor::kParallelSolveRows rows), with the bits of one thread.
TEST(Threads, VertexUpdateSameBits) {
  const test::VertexUpdateCase k = test::subtree_solve_case();
  ASSERT_GE(k.mesh.V.rows(), detail::CholmodFactor::kParallelSolveRows);
  VertexUpdateOptions o;
  o.iterations = 3;
  const auto [one, two] = on_one_and_two(
      [&] { return update_vertices(k.mesh.V, k.mesh.F, k.topo, k.targets, o).V; });
  EXPECT_TRUE(one == two);
  EXPECT_FALSE(one == k.mesh.V);
}

// The CG steps of the vertex update (incomplete Cholesky over parts, blocked sums) give the
// same bits on one and two threads.
TEST(Threads, VertexUpdateCgSameBits) {
  const test::VertexUpdateCase k = test::subtree_solve_case();
  VertexUpdateOptions o;
  o.iterations = 3;
  o.solver = VertexSolver::ConjugateGradient;
  const auto [one, two] = on_one_and_two(
      [&] { return update_vertices(k.mesh.V, k.mesh.F, k.topo, k.targets, o).V; });
  EXPECT_TRUE(one == two);
  EXPECT_FALSE(one == k.mesh.V);
}
