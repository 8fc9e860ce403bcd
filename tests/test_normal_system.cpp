// The ALM N-step system assembled without D (src/normal_system.h) against the same system built
// from FaceOperator's matrix: M = diag(c) + D^T diag(rm) D, rhs = c_rhs + D^T Y and D u, for
// every operator, on a closed noisy shape and on an open grid with holes (boundary rows), with
// dynamic and with given weights.
#include <gtest/gtest.h>

#include <cmath>

#include "../src/normal_system.h"
#include "meshdenoise/operators.h"
#include "meshdenoise/shapes.h"
#include "test_support.h"

using namespace meshdenoise;
using namespace meshdenoise::test;
using detail::Block3;

namespace {

// A grid with a few faces removed: boundary edges inside, faces with one or two neighbours.
TriMesh holed_grid() {
  TriMesh g = with_noise(plane_grid(6, 6.0), 5, 0.3);
  Faces F(g.F.rows() - 3, 3);
  int k = 0;
  for (Eigen::Index f = 0; f < g.F.rows(); ++f)
    if (f != 20 && f != 21 && f != 40) F.row(k++) = g.F.row(f);
  g.F = F;
  return g;
}

void compare(const TriMesh& m, RegularizerOperator kind, double sigma) {
  const Topology topo = build_topology(m.F, static_cast<int>(m.V.rows()));
  const Vectors N = face_normals(m.V, m.F);
  FaceOperator op(kind, m.V, m.F, topo);
  op.set_weights(edge_weights(topo, N, sigma));
  const Eigen::MatrixXd D = Eigen::MatrixXd(op.matrix());
  // Gradient rows are anchored at their smaller face: FaceOperator's rows times -1.
  const double sign = kind == RegularizerOperator::Gradient ? -1.0 : 1.0;

  detail::NormalSystem sys(kind, m.V, m.F, topo);
  ASSERT_EQ(sys.rows(), op.rows());
  EXPECT_EQ(sys.measure(), op.measure());
  const Eigen::Index nf = m.F.rows();
  const Eigen::VectorXd rm = 0.7 * op.measure();
  const Eigen::VectorXd c = Eigen::VectorXd::LinSpaced(nf, 1.0, 2.0);
  const Eigen::VectorXd scale = Eigen::VectorXd::LinSpaced(nf, 0.5, 1.5);
  const Block3 Nr = N;
  Block3 Y(op.rows(), 3);
  for (Eigen::Index i = 0; i < Y.size(); ++i) Y.data()[i] = std::sin(0.37 * static_cast<double>(i));

  const Eigen::MatrixXd M_ref = Eigen::MatrixXd(c.asDiagonal()) + D.transpose() * rm.asDiagonal() * D;
  const Eigen::MatrixXd rhs_ref =
      Eigen::MatrixXd(scale.asDiagonal() * N) + sign * D.transpose() * Eigen::MatrixXd(Y);
  const Eigen::MatrixXd DN_ref = sign * D * N;

  for (int mode = 0; mode < 2; ++mode) {
    if (mode == 0) sys.set_weights(Nr, sigma);
    else sys.set_weights(edge_weights(topo, N, sigma));
    Block3 rhs, DN;
    sys.assemble(0.7, c, scale, Nr, Y, rhs);
    const Eigen::MatrixXd M = Eigen::MatrixXd(sys.matrix());
    EXPECT_LT((M - M_ref).cwiseAbs().maxCoeff(), 1e-12 * M_ref.cwiseAbs().maxCoeff()) << mode;
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14) << mode;
    EXPECT_LT((Eigen::MatrixXd(rhs) - rhs_ref).cwiseAbs().maxCoeff(), 1e-12) << mode;
    sys.apply(Nr, DN);
    EXPECT_LT((Eigen::MatrixXd(DN) - DN_ref).cwiseAbs().maxCoeff(), 1e-13) << mode;
  }
  // The pattern holds every entry that some weights can make nonzero: that of |D|^T |D|.
  const Eigen::MatrixXd reach = D.cwiseAbs().transpose() * D.cwiseAbs();
  const auto& S = sys.matrix();
  for (Eigen::Index i = 0; i < nf; ++i)
    for (Eigen::Index j = 0; j < nf; ++j) {
      if (reach(i, j) == 0) continue;
      bool stored = false;
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(S, i); it; ++it)
        stored = stored || it.col() == j;
      EXPECT_TRUE(stored) << i << " " << j;
    }
}

}  // namespace

TEST(NormalSystem, MatchesFaceOperatorOnAClosedShape) {
  const TriMesh m = with_noise(cube(3), 2, 0.3);
  for (auto kind : {RegularizerOperator::SecondOrder, RegularizerOperator::Gradient,
                    RegularizerOperator::Laplace})
    compare(m, kind, 0.7);
}

TEST(NormalSystem, MatchesFaceOperatorWithBoundaries) {
  const TriMesh m = holed_grid();
  for (auto kind : {RegularizerOperator::SecondOrder, RegularizerOperator::Gradient,
                    RegularizerOperator::Laplace}) {
    compare(m, kind, 0.4);
    compare(m, kind, INFINITY);
  }
}

namespace {

// M's values and rhs of two systems' last assemble, bit for bit.
void expect_same_bits(const detail::NormalSystem& a, const Block3& rhs_a,
                      const detail::NormalSystem& b, const Block3& rhs_b) {
  const auto& A = a.matrix();
  const auto& B = b.matrix();
  ASSERT_EQ(A.nonZeros(), B.nonZeros());
  for (Eigen::Index k = 0; k < A.nonZeros(); ++k)
    ASSERT_EQ(A.valuePtr()[k], B.valuePtr()[k]) << k;
  ASSERT_EQ(rhs_a.rows(), rhs_b.rows());
  for (Eigen::Index k = 0; k < rhs_a.size(); ++k) ASSERT_EQ(rhs_a.data()[k], rhs_b.data()[k]) << k;
}

struct Inputs {
  Eigen::VectorXd c, scale;
  Block3 N, N2, Y;
};

Inputs inputs(const TriMesh& m, int rows) {
  Inputs in;
  const Eigen::Index nf = m.F.rows();
  in.c = Eigen::VectorXd::LinSpaced(nf, 1.0, 2.0);
  in.scale = Eigen::VectorXd::LinSpaced(nf, 0.5, 1.5);
  in.N = face_normals(m.V, m.F);
  in.N2 = face_normals(with_noise(m, 9, 0.2).V, m.F);
  in.Y.resize(rows, 3);
  for (Eigen::Index i = 0; i < in.Y.size(); ++i) in.Y.data()[i] = std::sin(0.37 * static_cast<double>(i));
  return in;
}

}  // namespace

// assemble()'s register path for faces with 10 distinct columns against the general per-row
// path: the same bits, on a closed shape (mostly such faces) and on the holed grid (boundary
// faces take the general path inside the same assemble()).
TEST(NormalSystem, DistinctFacePathSameBitsAsGeneral) {
  for (const TriMesh& m : {with_noise(cube(3), 2, 0.3), holed_grid()}) {
    const Topology topo = build_topology(m.F, static_cast<int>(m.V.rows()));
    detail::NormalSystem sys(RegularizerOperator::SecondOrder, m.V, m.F, topo);
    detail::NormalSystem ref(RegularizerOperator::SecondOrder, m.V, m.F, topo);
    EXPECT_GT(sys.distinct_faces(), 0);
    const Inputs in = inputs(m, sys.rows());
    for (double sigma : {0.4, static_cast<double>(INFINITY)}) {
      sys.set_weights(in.N, sigma);
      ref.set_weights(in.N, sigma);
      Block3 rhs, rhs_ref;
      sys.assemble(0.7, in.c, in.scale, in.N, in.Y, rhs);
      ref.assemble_general(0.7, in.c, in.scale, in.N, in.Y, rhs_ref);
      expect_same_bits(sys, rhs, ref, rhs_ref);
    }
  }
  const TriMesh g = holed_grid();
  const Topology topo = build_topology(g.F, static_cast<int>(g.V.rows()));
  detail::NormalSystem sys(RegularizerOperator::SecondOrder, g.V, g.F, topo);
  EXPECT_LT(sys.distinct_faces(), g.F.rows());
}

// Weights staged face by face (in reverse order here) into a lent array of other values leave
// the current ones in place until commit_weights(), and are then those of set_weights(N, sigma),
// bit for bit.
TEST(NormalSystem, StagedWeightsEqualSetWeights) {
  const TriMesh m = holed_grid();
  const Topology topo = build_topology(m.F, static_cast<int>(m.V.rows()));
  for (auto kind : {RegularizerOperator::SecondOrder, RegularizerOperator::Gradient,
                    RegularizerOperator::Laplace}) {
    detail::NormalSystem sys(kind, m.V, m.F, topo), ref(kind, m.V, m.F, topo);
    Inputs in = inputs(m, sys.rows());
    const double sigma = 0.4, inv = 1.0 / (2.0 * sigma * sigma);
    sys.set_weights(in.N, sigma);
    ref.set_weights(in.N, sigma);
    Block3 next = Block3::Constant(m.F.rows(), 3, 7.0);
    for (int round = 0; round < 2; ++round) {  // the second round stages into the old weights
      for (int t = static_cast<int>(m.F.rows()) - 1; t >= 0; --t)
        sys.stage_weights(t, in.N2, inv, next);
      Block3 du, du_ref, rhs, rhs_ref;
      sys.apply(in.N2, du);
      ref.apply(in.N2, du_ref);
      ASSERT_EQ(Eigen::MatrixXd(du), Eigen::MatrixXd(du_ref)) << "before commit";
      sys.commit_weights(next);
      ref.set_weights(in.N2, sigma);
      sys.assemble(0.7, in.c, in.scale, in.N, in.Y, rhs);
      ref.assemble(0.7, in.c, in.scale, in.N, in.Y, rhs_ref);
      expect_same_bits(sys, rhs, ref, rhs_ref);
      std::swap(in.N, in.N2);
    }
  }
}
