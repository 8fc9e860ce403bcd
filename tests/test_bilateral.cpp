// Bilateral normal filtering (Zheng et al. 2011), local and global: neighbourhoods, the filters
// against direct evaluations of their formulas, invariances and the full pipeline.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "meshdenoise/bilateral.h"
#include "meshdenoise/neighborhoods.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "test_support.h"

using namespace meshdenoise;

namespace {

TriMesh noisy_sphere(int subdivisions = 3, double level = 0.2) {
  return test::with_noise(icosphere(subdivisions), 7, level);
}

Eigen::Matrix3d some_rotation() {
  return Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
}

Vertices rigid(const Vertices& V, const Eigen::Matrix3d& R, const Eigen::RowVector3d& t,
               double scale = 1.0) {
  return ((scale * V * R.transpose()).rowwise() + t).eval();
}

std::vector<int> ring_of(const FaceRings& r, int f) {
  return {r.faces.begin() + r.offsets[f], r.faces.begin() + r.offsets[f + 1]};
}

// Largest angle between corresponding unit rows; 2 asin(|a-b|/2) stays accurate near 0.
double max_angle(const Vectors& a, const Vectors& b) {
  double m = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    m = std::max(m, 2 * std::asin(std::min(1.0, 0.5 * (a.row(i) - b.row(i)).norm())));
  return m;
}

const std::string kData = MESHDENOISE_DATA_DIR;

// Agreement expected between runs that are equal in exact arithmetic. The global solve stops at a
// relative residual of 1e-5, and roundoff may stop it one iteration earlier or later.
double tolerance_of(const std::string& method) { return method == "bnf-global" ? 1e-6 : 1e-9; }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Neighbourhoods.

TEST(FaceVertexRings, RegularGridInteriorFaceHasTwelveNeighbours) {
  const TriMesh m = plane_grid(6);
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  const FaceRings r = face_vertex_rings(m.F, t);
  // A face in the middle of a valence-6 grid shares a vertex with 12 others.
  const int f = 2 * (3 * 6 + 3);
  EXPECT_EQ(ring_of(r, f).size(), 12u);
  // Symmetric, ascending, centre excluded.
  for (Eigen::Index i = 0; i < m.F.rows(); ++i) {
    const std::vector<int> ri = ring_of(r, static_cast<int>(i));
    EXPECT_TRUE(std::is_sorted(ri.begin(), ri.end()));
    EXPECT_EQ(std::count(ri.begin(), ri.end(), i), 0);
    for (int j : ri) {
      const std::vector<int> rj = ring_of(r, j);
      EXPECT_TRUE(std::binary_search(rj.begin(), rj.end(), static_cast<int>(i)));
    }
  }
}

TEST(FaceVertexRings, NeverCrossesNonManifoldEdgeOrTouchingVertex) {
  TriMesh m;
  m.V.resize(7, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 2, 1, 1, 2, -1, 1;
  m.F.resize(5, 3);
  // Faces 0..2 share edge (0,1): non-manifold, and they share no other edge. Face 3 touches them
  // only at vertex 1 (a bow-tie); face 4 shares edge (5,6) with face 3 and only vertex 3 with 1.
  m.F << 0, 1, 2,  // sheet A
      1, 0, 3,     // sheet B (fin)
      0, 1, 4,     // sheet C
      1, 6, 5,     // bow-tie at vertex 1
      5, 6, 3;     // shares edge (5,6) with face 3 and vertex 3 with face 1
  const Topology t = build_topology(m.F, 7);
  ASSERT_EQ(t.num_nonmanifold_edges, 1);
  const FaceRings r = face_vertex_rings(m.F, t);
  for (int f = 0; f < 3; ++f) EXPECT_TRUE(ring_of(r, f).empty()) << "face " << f;
  EXPECT_EQ(ring_of(r, 3), std::vector<int>({4}));
  EXPECT_EQ(ring_of(r, 4), std::vector<int>({3}));
}

TEST(FaceVertexRings, AFanOfManyFacesKeepsTheRingsLinear) {
  // A cone of n faces around one apex (a fan-filled hole): past kMaxRingValence faces the apex
  // adds only the faces across each face's edges, so each ring is its two fan neighbours plus the
  // faces at its rim vertices (the neighbours again): exactly 2, and the rings are symmetric.
  const int n = 3 * kMaxRingValence;
  TriMesh m{Vertices(n + 1, 3), Faces(n, 3)};
  m.V.row(0) << 0, 0, 1;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    m.V.row(i + 1) << std::cos(t), std::sin(t), 0;
    m.F.row(i) << 0, i + 1, (i + 1) % n + 1;
  }
  const FaceRings r = face_vertex_rings(m.F, build_topology(m.F, n + 1));
  ASSERT_EQ(r.faces.size(), static_cast<size_t>(2 * n));
  for (int f = 0; f < n; ++f) {
    const std::vector<int> ring(r.faces.begin() + r.offsets[f], r.faces.begin() + r.offsets[f + 1]);
    std::vector<int> expected{(f + n - 1) % n, (f + 1) % n};
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(ring, expected) << f;
  }
  // The estimate runs on it too (it was quadratic in the valence: 23 s at 10,000 faces).
  EXPECT_LT(estimate(m.V, m.F).noise_level, 0.03);  // a clean mesh reads clean
}

TEST(FaceVertexRings, MeanCentroidDistanceOfTwoTriangles) {
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 2, 1, 3;
  const Topology t = build_topology(m.F, 4);
  // Centroids (1/3, 1/3) and (2/3, 2/3).
  EXPECT_NEAR(mean_centroid_distance(m.V, m.F, t), std::sqrt(2.0) / 3.0, 1e-15);
  EXPECT_EQ(ring_of(face_vertex_rings(m.F, t), 0), std::vector<int>({1}));
  // Scale: the unit follows the mesh.
  EXPECT_NEAR(mean_centroid_distance(1000.0 * m.V, m.F, t), 1000.0 * std::sqrt(2.0) / 3.0, 1e-10);
}

// ---------------------------------------------------------------------------------------------
// The filters against their formulas.

TEST(BnfLocal, OneIterationMatchesTheFormula) {
  const TriMesh m = noisy_sphere(1);
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  BnfLocalOptions o;
  o.iterations = 1;
  o.sigma_s = 0.4;
  o.sigma_c = 1.3;
  const Vectors N = bnf_local_filter_normals(m.V, m.F, t, o).normals;

  const Vectors N0 = face_normals(m.V, m.F), C = face_centroids(m.V, m.F);
  const Eigen::VectorXd A = face_areas(m.V, m.F);
  const FaceRings r = face_vertex_rings(m.F, t);
  const double sc = o.sigma_c * mean_centroid_distance(m.V, m.F, t);
  for (Eigen::Index i = 0; i < m.F.rows(); ++i) {
    Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
    for (int j : ring_of(r, static_cast<int>(i))) {
      const double dc = (C.row(i) - C.row(j)).norm(), dn = (N0.row(i) - N0.row(j)).norm();
      s += A(j) * std::exp(-dc * dc / (2 * sc * sc)) * std::exp(-dn * dn / (2 * o.sigma_s * o.sigma_s)) *
           N0.row(j);
    }
    EXPECT_LT((N.row(i) - s.normalized()).norm(), 1e-13) << "face " << i;
  }
}

TEST(BnfGlobal, MatchesADenseSolveOfTheModel) {
  const TriMesh m = noisy_sphere(1, 0.3);
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  BnfGlobalOptions o;
  o.lambda = 0.05;
  const Vectors N = bnf_global_filter_normals(m.V, m.F, t, o).normals;

  const int nf = static_cast<int>(m.F.rows());
  const Vectors N0 = face_normals(m.V, m.F), C = face_centroids(m.V, m.F);
  const Eigen::VectorXd A = face_areas(m.V, m.F);
  const FaceRings r = face_vertex_rings(m.F, t);
  const double sc = o.sigma_c * mean_centroid_distance(m.V, m.F, t);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(nf, nf);
  for (int i = 0; i < nf; ++i) {
    for (int j : ring_of(r, i)) {
      const double dc = (C.row(i) - C.row(j)).norm(), dn = (N0.row(i) - N0.row(j)).norm();
      W(i, j) = A(j) * std::exp(-dc * dc / (2 * sc * sc)) *
                std::exp(-dn * dn / (2 * o.sigma_s * o.sigma_s));
    }
    W.row(i) /= W.row(i).sum();
  }
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(nf, nf) - W;
  const Eigen::MatrixXd M = (1 - o.lambda) * B.transpose() * A.asDiagonal() * B +
                            o.lambda * Eigen::MatrixXd(A.asDiagonal());
  const Eigen::MatrixXd rhs = o.lambda * A.asDiagonal() * N0;
  const Eigen::MatrixXd X = M.ldlt().solve(rhs);
  for (int i = 0; i < nf; ++i)
    EXPECT_LT((N.row(i) - X.row(i).normalized()).norm(), 1e-5) << "face " << i;
  // Smoothing happened: the result is not the input.
  EXPECT_GT(max_angle(N, N0), 0.05);
}

// ---------------------------------------------------------------------------------------------
// Shapes that must survive: a plane and a clean cube.

class BilateralMethods : public ::testing::TestWithParam<std::string> {};

TEST_P(BilateralMethods, TiltedPlaneIsUnchanged) {
  TriMesh m = plane_grid(12, 3.0);
  m.V = rigid(m.V, some_rotation(), Eigen::RowVector3d(0.3, -2, 5));
  const DenoiseResult r = denoise(m, method_defaults(GetParam()));
  EXPECT_LT((r.V - m.V).cwiseAbs().maxCoeff(), 1e-9 * 3.0);
  EXPECT_LT(max_angle(r.normals, face_normals(m.V, m.F)), 1e-9);
}

TEST_P(BilateralMethods, CleanCubeStaysACube) {
  const TriMesh m = cube(8);
  const DenoiseResult r = denoise(m, method_defaults(GetParam()));
  const double l = mean_edge_length(m.V, m.F);
  // The range weight across a 90 degree edge is exp(-2 / (2 0.35^2)) = 3e-4, not 0: normals
  // next to edges and corners lean by about 1e-3 rad, vertices move by well under 1% of l̄.
  EXPECT_LT(max_angle(r.normals, face_normals(m.V, m.F)), 5e-3);
  EXPECT_LT(max_angle(face_normals(r.V, m.F), face_normals(m.V, m.F)), 5e-3);
  EXPECT_LT((r.V - m.V).rowwise().norm().maxCoeff(), 0.01 * l);
}

// ---------------------------------------------------------------------------------------------
// Invariances and determinism.

TEST_P(BilateralMethods, CommutesWithRigidMotionAndScaling) {
  const TriMesh m = noisy_sphere(3);
  const MethodOptions o = method_defaults(GetParam());
  const DenoiseResult base = denoise(m, o);
  const Eigen::Matrix3d R = some_rotation();
  const Eigen::RowVector3d t(10, -3, 7);
  for (const double scale : {1.0, 1000.0}) {
    TriMesh moved = m;
    moved.V = rigid(m.V, R, scale * t, scale);
    const DenoiseResult r = denoise(moved, o);
    const Vertices expected = rigid(base.V, R, scale * t, scale);
    const double tol = tolerance_of(GetParam());
    EXPECT_LT((r.V - expected).cwiseAbs().maxCoeff(), tol * scale) << "scale " << scale;
    EXPECT_LT((r.normals - base.normals * R.transpose()).cwiseAbs().maxCoeff(), tol);
  }
}

TEST_P(BilateralMethods, DeterministicAndComponentsIndependent) {
  const TriMesh one = noisy_sphere(2);
  const MethodOptions o = method_defaults(GetParam());
  const DenoiseResult a = denoise(one, o), b = denoise(one, o);
  EXPECT_EQ(a.V, b.V);
  EXPECT_EQ(a.normals, b.normals);

  // Two copies side by side never couple: each comes out as the single copy does.
  const Eigen::Index nv = one.V.rows(), nf = one.F.rows();
  TriMesh two;
  two.V.resize(2 * nv, 3);
  two.F.resize(2 * nf, 3);
  two.V << one.V, (one.V.rowwise() + Eigen::RowVector3d(5, 0, 0));
  two.F << one.F, (one.F.array() + static_cast<int>(nv)).matrix();
  const DenoiseResult r = denoise(two, o);
  const double tol = tolerance_of(GetParam());
  EXPECT_LT((r.V.topRows(nv) - a.V).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((r.V.bottomRows(nv).rowwise() - Eigen::RowVector3d(5, 0, 0) - a.V).cwiseAbs().maxCoeff(),
            tol);
}

// ---------------------------------------------------------------------------------------------
// Robustness: degenerate faces, boundaries, non-manifold edges.

TEST_P(BilateralMethods, DegenerateFacesStayFinite) {
  TriMesh m = noisy_sphere(2);
  // Collapse an edge geometrically: its two faces get zero area and zero normals.
  const int a = m.F(0, 0), b = m.F(0, 1);
  m.V.row(a) = m.V.row(b);
  ASSERT_GE(count_degenerate_faces(m.V, m.F), 2);
  const DenoiseResult r = denoise(m, method_defaults(GetParam()));
  ASSERT_TRUE(r.V.allFinite());
  ASSERT_TRUE(r.normals.allFinite());
  const Eigen::VectorXd area = face_areas(m.V, m.F);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (area(f) > 0) EXPECT_NEAR(r.normals.row(f).norm(), 1.0, 1e-12) << "face " << f;
}

TEST_P(BilateralMethods, NonManifoldFinDoesNotBendThePlane) {
  // A vertical fin standing on an interior edge of a flat grid: three faces on that edge. Faces
  // are never coupled across it, so the grid's normals stay exactly +z.
  TriMesh m = plane_grid(4);
  const int a = 2 * 5 + 1, b = 2 * 5 + 2;  // an interior edge along x
  const Eigen::Index nv = m.V.rows(), nf = m.F.rows();
  m.V.conservativeResize(nv + 1, 3);
  m.V.row(nv) = 0.5 * (m.V.row(a) + m.V.row(b)) + Eigen::RowVector3d(0, 0, 0.25);
  m.F.conservativeResize(nf + 1, 3);
  m.F.row(nf) << a, b, static_cast<int>(nv);
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  ASSERT_EQ(t.num_nonmanifold_edges, 1);
  const Vectors N = GetParam() == "bnf-local"
                        ? bnf_local_filter_normals(m.V, m.F, t, BnfLocalOptions{}).normals
                        : bnf_global_filter_normals(m.V, m.F, t, BnfGlobalOptions{}).normals;
  for (Eigen::Index f = 0; f < nf; ++f)
    EXPECT_LT((N.row(f) - Eigen::RowVector3d(0, 0, 1)).norm(), 1e-12) << "face " << f;
  EXPECT_LT((N.row(nf) - face_normals(m.V, m.F).row(nf)).norm(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Variants, BilateralMethods, ::testing::Values("bnf-local", "bnf-global"),
                         [](const auto& info) {
                           return info.param == "bnf-local" ? std::string("Local")
                                                            : std::string("Global");
                         });

// ---------------------------------------------------------------------------------------------
// Options.

TEST(BnfOptions, ValidateNamesTheField) {
  BnfLocalOptions l;
  l.sigma_s = 0;
  EXPECT_THROW(l.validate(), InvalidParameterError);
  l = {};
  l.iterations = 0;
  try {
    l.validate();
    FAIL();
  } catch (const InvalidParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("bnf-local: iterations"), std::string::npos);
  }
  BnfGlobalOptions g;
  g.lambda = 1.0;
  EXPECT_THROW(g.validate(), InvalidParameterError);
  g = {};
  g.sigma_c = -1;
  EXPECT_THROW(g.validate(), InvalidParameterError);
  g = {};
  g.vertex.iterations = 0;
  EXPECT_THROW(g.validate(), InvalidParameterError);
  EXPECT_NO_THROW(BnfLocalOptions{}.validate());
  EXPECT_NO_THROW(BnfGlobalOptions{}.validate());
}

// ---------------------------------------------------------------------------------------------
// Published noisy input.

TEST(BilateralData, FandiskErrorDrops) {
  const std::string dir = kData + "/pairs/fandisk-0.3";
  if (!std::filesystem::exists(dir + "/noisy.obj")) GTEST_SKIP() << dir << " absent";
  const TriMesh clean = read_mesh(dir + "/clean.obj"), noisy = read_mesh(dir + "/noisy.obj");
  const double before = normal_error(noisy.V, clean.V, clean.F).msae;

  const double local = normal_error(denoise(noisy, BnfLocalOptions{}).V, clean.V, clean.F).msae;
  EXPECT_LT(local, before / 5) << "LocalBF MSAE " << local << " from " << before;

  // GlobalBF's weights are fixed from the noisy normals: with lambda = 0.01 it reaches only about
  // 4.4x at this noise level (0.3 l̄), hence its default of 0.003 (about 7.3x).
  const double global = normal_error(denoise(noisy, BnfGlobalOptions{}).V, clean.V, clean.F).msae;
  EXPECT_LT(global, before / 5) << "GlobalBF MSAE " << global << " from " << before;
  BnfGlobalOptions stiff;
  stiff.lambda = 0.01;
  const double global_stiff = normal_error(denoise(noisy, stiff).V, clean.V, clean.F).msae;
  EXPECT_LT(global_stiff, before / 4) << "GlobalBF (lambda 0.01) MSAE " << global_stiff;
}
