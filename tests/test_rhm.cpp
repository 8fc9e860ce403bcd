// RHM (Yadav et al. 2018b): invariances, shapes that must survive, robustness and the full
// pipeline on published noisy input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/rhm.h"
#include "meshdenoise/shapes.h"
#include "test_support.h"

using namespace meshdenoise;

namespace {

TriMesh noisy_sphere(int subdivisions = 3, double level = 0.2) {
  return test::with_noise(icosphere(subdivisions), 11, level);
}

Eigen::Matrix3d some_rotation() {
  return Eigen::AngleAxisd(-1.1, Eigen::Vector3d(3, -1, 2).normalized()).toRotationMatrix();
}

Vertices rigid(const Vertices& V, const Eigen::Matrix3d& R, const Eigen::RowVector3d& t,
               double scale = 1.0) {
  return ((scale * V * R.transpose()).rowwise() + t).eval();
}

// Angle between corresponding unit rows; 2 asin(|a-b|/2) stays accurate near 0.
Eigen::VectorXd angles(const Vectors& a, const Vectors& b) {
  Eigen::VectorXd t(a.rows());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    t(i) = 2 * std::asin(std::min(1.0, 0.5 * (a.row(i) - b.row(i)).norm()));
  return t;
}

Vertices run(const TriMesh& m, const RhmOptions& o = {}) {
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  return rhm_denoise(m.V, m.F, t, o).V;
}

const std::string kData = MESHDENOISE_DATA_DIR;

}  // namespace

TEST(Rhm, TiltedPlaneIsUnchanged) {
  TriMesh m = plane_grid(12, 3.0);
  m.V = rigid(m.V, some_rotation(), Eigen::RowVector3d(4, 1, -2));
  const Vertices V = denoise(m, RhmOptions{}).V;
  EXPECT_LT((V - m.V).cwiseAbs().maxCoeff(), 1e-9 * 3.0);
}

TEST(Rhm, CleanCubeWithoutFairingIsExactlyKept) {
  // Normal pass and Sun step alone: the Tukey weight is 0 across a 90 degree edge, so every
  // filtered normal is the cube's and nothing moves.
  const TriMesh m = cube(8);
  RhmOptions o;
  o.fairing = 0;
  const Vertices V = run(m, o);
  EXPECT_LT((V - m.V).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Rhm, CleanCubeStaysACube) {
  // With the default fairing (isotropic by design, factor 0.2 decaying by 0.7) the first steps
  // pull corners and edges towards their barycentres and bow the faces slightly; the Tukey
  // pass then sees a smooth surface and keeps most of it. Measured on cube(8) after the default
  // 100 iterations: vertices within 0.17 l̄ of the cube, face normals within 0.07 rad (median
  // 0.04). The bounds below leave some margin; without fairing the cube is exact (test above).
  const TriMesh m = cube(8);
  const Vertices V = run(m);
  const double l = mean_edge_length(m.V, m.F);
  double off_surface = 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    off_surface = std::max(off_surface, std::abs(V.row(v).cwiseAbs().maxCoeff() - 0.5));
  EXPECT_LT(off_surface, 0.25 * l);
  const Eigen::VectorXd theta = angles(face_normals(V, m.F), face_normals(m.V, m.F));
  EXPECT_LT(theta.maxCoeff(), 0.1);
}

TEST(Rhm, CommutesWithRigidMotionAndScaling) {
  const TriMesh m = noisy_sphere(3);
  RhmOptions o;
  o.iterations = 30;
  const Vertices base = run(m, o);
  const Eigen::Matrix3d R = some_rotation();
  const Eigen::RowVector3d t(-6, 2, 9);
  for (const double scale : {1.0, 1000.0}) {
    TriMesh moved = m;
    moved.V = rigid(m.V, R, scale * t, scale);
    const Vertices V = run(moved, o);
    EXPECT_LT((V - rigid(base, R, scale * t, scale)).cwiseAbs().maxCoeff(), 1e-9 * scale)
        << "scale " << scale;
  }
}

TEST(Rhm, DeterministicAndComponentsIndependent) {
  const TriMesh one = noisy_sphere(2);
  RhmOptions o;
  o.iterations = 30;
  const Vertices a = run(one, o);
  EXPECT_EQ(a, run(one, o));

  const Eigen::Index nv = one.V.rows(), nf = one.F.rows();
  TriMesh two;
  two.V.resize(2 * nv, 3);
  two.F.resize(2 * nf, 3);
  two.V << one.V, (one.V.rowwise() + Eigen::RowVector3d(0, 5, 0));
  two.F << one.F, (one.F.array() + static_cast<int>(nv)).matrix();
  const Vertices V = run(two, o);
  EXPECT_LT((V.topRows(nv) - a).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((V.bottomRows(nv).rowwise() - Eigen::RowVector3d(0, 5, 0) - a).cwiseAbs().maxCoeff(),
            1e-9);
}

TEST(Rhm, DegenerateFacesStayFinite) {
  TriMesh m = noisy_sphere(2);
  const int a = m.F(0, 0), b = m.F(0, 1);
  m.V.row(a) = m.V.row(b);
  ASSERT_GE(count_degenerate_faces(m.V, m.F), 2);
  const Vertices V = denoise(m, RhmOptions{}).V;
  ASSERT_TRUE(V.allFinite());
  // The fairing opens the collapsed edge again.
  EXPECT_EQ(count_degenerate_faces(V, m.F), 0);
}

TEST(Rhm, NonManifoldFlapDoesNotBendThePlane) {
  // A flap hinged on an interior edge of a flat grid, lifted by only 10 degrees: its normal is
  // within the Tukey width of the grid's, so any coupling across the non-manifold edge (or
  // through the flap's nearby centroid) would tilt the grid. None may happen.
  TriMesh m = plane_grid(4);
  const int a = 2 * 5 + 1, b = 2 * 5 + 2;  // interior edge along x at y = 0
  const Eigen::Index nv = m.V.rows(), nf = m.F.rows();
  const double h = 0.2, angle = 10.0 * M_PI / 180.0;
  m.V.conservativeResize(nv + 1, 3);
  m.V.row(nv) = 0.5 * (m.V.row(a) + m.V.row(b)) +
                Eigen::RowVector3d(0, h * std::cos(angle), h * std::sin(angle));
  m.F.conservativeResize(nf + 1, 3);
  m.F.row(nf) << a, b, static_cast<int>(nv);
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  ASSERT_EQ(t.num_nonmanifold_edges, 1);
  const Vertices V = rhm_denoise(m.V, m.F, t, RhmOptions{}).V;
  const Vectors N = face_normals(V, m.F);
  for (Eigen::Index f = 0; f < nf; ++f)
    EXPECT_LT((N.row(f) - Eigen::RowVector3d(0, 0, 1)).norm(), 1e-12) << "face " << f;
  EXPECT_LT((V - m.V).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Rhm, ValidateNamesTheField) {
  RhmOptions o;
  o.radius = 0;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos);
  }
  o = {};
  o.sigma_s = 3;
  EXPECT_THROW(o.validate(), InvalidParameterError);
  o = {};
  o.fairing_decay = 1.5;
  EXPECT_THROW(o.validate(), InvalidParameterError);
  o = {};
  o.vertex_iterations = 0;
  EXPECT_THROW(o.validate(), InvalidParameterError);
  o = {};
  o.iterations = 0;
  EXPECT_THROW(o.validate(), InvalidParameterError);
  EXPECT_NO_THROW(RhmOptions{}.validate());
}

TEST(RhmData, FandiskErrorDrops) {
  const std::string dir = kData + "/pairs/fandisk-0.3";
  if (!std::filesystem::exists(dir + "/noisy.obj")) GTEST_SKIP() << dir << " absent";
  const TriMesh clean = read_mesh(dir + "/clean.obj"), noisy = read_mesh(dir + "/noisy.obj");
  const double before = normal_error(noisy.V, clean.V, clean.F).msae;
  const double after = normal_error(denoise(noisy, RhmOptions{}).V, clean.V, clean.F).msae;
  EXPECT_LT(after, before / 5) << "RHM MSAE " << after << " from " << before;
}
