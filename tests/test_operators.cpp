// Exact operator entries on a hand-built four-face mesh: a centre face t0 = (0,1,2) with one
// neighbour across each of its edges, so the lines cover all four boundary cases of eq. (2).
#include <gtest/gtest.h>

#include <cmath>

#include "meshdenoise/operators.h"

using namespace meshdenoise;

namespace {

TriMesh four_faces() {
  TriMesh m;
  m.V.resize(6, 3);
  m.V << 0, 0, 0,  // 0
      2, 0, 0,     // 1
      0, 2, 0,     // 2
      2, 2, 0,     // 3, across edge (1,2)
      -1, 1, 0,    // 4, across edge (2,0)
      1, -1, 0;    // 5, across edge (0,1)
  m.F.resize(4, 3);
  m.F << 0, 1, 2, 2, 1, 3, 0, 2, 4, 1, 0, 5;
  return m;
}

int edge_of(const Topology& t, int a, int b) {
  for (int e = 0; e < t.num_edges(); ++e)
    if ((t.edges(e, 0) == std::min(a, b)) && (t.edges(e, 1) == std::max(a, b))) return e;
  return -1;
}

struct Fixture {
  TriMesh m = four_faces();
  Topology topo = build_topology(m.F, 6);
  Eigen::VectorXd w;
  int e12, e20, e01;
  Fixture() {
    w.resize(topo.num_edges());
    for (int e = 0; e < topo.num_edges(); ++e) w(e) = 0.1 * (e + 1);  // distinct weights
    e12 = edge_of(topo, 1, 2);
    e20 = edge_of(topo, 2, 0);
    e01 = edge_of(topo, 0, 1);
  }
};

}  // namespace

TEST(SecondOrderOperator, AllFourBoundaryCases) {
  Fixture fx;
  FaceOperator op(RegularizerOperator::SecondOrder, fx.m.V, fx.m.F, fx.topo);
  ASSERT_EQ(op.rows(), 12);
  op.set_weights(fx.w);
  const Eigen::MatrixXd D = Eigen::MatrixXd(op.matrix());
  const double w12 = fx.w(fx.e12), w20 = fx.w(fx.e20), w01 = fx.w(fx.e01);

  // Case 1, both edges interior. Line 0 of t0 joins the midpoints of (2,0) and (0,1).
  EXPECT_DOUBLE_EQ(D(0, 0), -(w20 + w01));
  EXPECT_DOUBLE_EQ(D(0, 2), w20);  // t2 across (2,0)
  EXPECT_DOUBLE_EQ(D(0, 3), w01);  // t3 across (0,1)
  EXPECT_DOUBLE_EQ(D(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(op.measure()(0), 0.5 * std::sqrt(8.0));  // half of edge (1,2)
  // Line 1 of t0: edges (0,1) and (1,2); line 2: edges (1,2) and (2,0).
  EXPECT_DOUBLE_EQ(D(1, 0), -(w01 + w12));
  EXPECT_DOUBLE_EQ(D(1, 1), w12);
  EXPECT_DOUBLE_EQ(D(1, 3), w01);
  EXPECT_DOUBLE_EQ(D(2, 0), -(w12 + w20));
  EXPECT_DOUBLE_EQ(op.measure()(1), 1.0);  // half of edge (2,0)
  EXPECT_DOUBLE_EQ(op.measure()(2), 1.0);  // half of edge (0,1)

  // t1 = (2,1,3): edge opposite corner 2 is (2,1), shared with t0; the others are boundary.
  // Line 3 (k=0): e+ = (3,2) boundary, e- = (2,1) interior: case 2, w(e-)(u(t-) - u(t)).
  EXPECT_DOUBLE_EQ(D(3, 1), -w12);
  EXPECT_DOUBLE_EQ(D(3, 0), w12);
  EXPECT_DOUBLE_EQ(op.measure()(3), 1.0);  // half of edge (1,3)
  // Line 4 (k=1): e+ = (2,1) interior, e- = (1,3) boundary: case 3, w(e+)(u(t+) - u(t)).
  EXPECT_DOUBLE_EQ(D(4, 1), -w12);
  EXPECT_DOUBLE_EQ(D(4, 0), w12);
  // Line 5 (k=2): both edges on the boundary: case 4, the zero row.
  EXPECT_DOUBLE_EQ(D.row(5).cwiseAbs().sum(), 0.0);
  EXPECT_DOUBLE_EQ(op.measure()(5), std::sqrt(2.0));  // half of edge (2,1)

  // Every row annihilates constants.
  EXPECT_NEAR((D * Eigen::VectorXd::Ones(4)).cwiseAbs().maxCoeff(), 0.0, 1e-15);
}

TEST(SecondOrderOperator, PatternIsFixedAcrossWeights) {
  Fixture fx;
  FaceOperator op(RegularizerOperator::SecondOrder, fx.m.V, fx.m.F, fx.topo);
  op.set_weights(fx.w);
  const auto nnz = op.matrix().nonZeros();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(fx.topo.num_edges());
  op.set_weights(zero);
  const auto& D0 = op.matrix();
  EXPECT_EQ(D0.nonZeros(), nnz);
  EXPECT_EQ(Eigen::MatrixXd(D0).cwiseAbs().sum(), 0.0);
}

TEST(GradientOperator, OneRowPerInteriorEdge) {
  Fixture fx;
  FaceOperator op(RegularizerOperator::Gradient, fx.m.V, fx.m.F, fx.topo);
  ASSERT_EQ(op.rows(), 3);
  op.set_weights(fx.w);
  const Eigen::MatrixXd G = Eigen::MatrixXd(op.matrix());
  // Rows in order of (face, corner): t0 corner 0 -> t1 across (1,2), corner 1 -> t2, corner 2 -> t3.
  EXPECT_DOUBLE_EQ(G(0, 0), fx.w(fx.e12));
  EXPECT_DOUBLE_EQ(G(0, 1), -fx.w(fx.e12));
  EXPECT_DOUBLE_EQ(G(1, 2), -fx.w(fx.e20));
  EXPECT_DOUBLE_EQ(G(2, 3), -fx.w(fx.e01));
  EXPECT_DOUBLE_EQ(op.measure()(0), std::sqrt(8.0));
  EXPECT_DOUBLE_EQ(op.measure()(1), 2.0);
}

TEST(LaplaceOperator, FaceRowsWithAreaMeasure) {
  Fixture fx;
  FaceOperator op(RegularizerOperator::Laplace, fx.m.V, fx.m.F, fx.topo);
  ASSERT_EQ(op.rows(), 4);
  op.set_weights(fx.w);
  const Eigen::MatrixXd L = Eigen::MatrixXd(op.matrix());
  const double w12 = fx.w(fx.e12), w20 = fx.w(fx.e20), w01 = fx.w(fx.e01);
  EXPECT_DOUBLE_EQ(L(0, 0), -(w12 + w20 + w01));
  EXPECT_DOUBLE_EQ(L(0, 1), w12);
  EXPECT_DOUBLE_EQ(L(0, 2), w20);
  EXPECT_DOUBLE_EQ(L(0, 3), w01);
  EXPECT_DOUBLE_EQ(L(1, 1), -w12);
  EXPECT_DOUBLE_EQ(L(1, 0), w12);
  EXPECT_DOUBLE_EQ(op.measure()(0), 2.0);  // area of t0
  EXPECT_DOUBLE_EQ(op.measure()(1), 2.0);  // area of t1
  EXPECT_DOUBLE_EQ(op.measure()(2), 1.0);  // area of t2
}

TEST(EdgeWeights, GaussianOfNormalDifference) {
  // A hinge folded by 90 degrees: |n1 - n2|^2 = 2.
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 1, 0, 3;
  const Topology t = build_topology(m.F, 4);
  const Vectors n = face_normals(m.V, m.F);
  const Eigen::VectorXd w = edge_weights(t, n, 0.5);
  const int e = edge_of(t, 0, 1);
  EXPECT_NEAR(w(e), std::exp(-2.0 / (2 * 0.25)), 1e-15);
  for (int k = 0; k < t.num_edges(); ++k)
    if (k != e) EXPECT_EQ(w(k), 0.0);  // boundary edges carry no weight
  EXPECT_EQ(edge_weights(t, n, INFINITY)(e), 1.0);
}
