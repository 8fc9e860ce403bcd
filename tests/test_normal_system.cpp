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
