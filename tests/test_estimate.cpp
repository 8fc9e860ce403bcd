#include "meshdenoise/estimate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "test_support.h"

using namespace meshdenoise;

namespace {

TriMesh noisy(TriMesh m, double level, NoiseDirection direction = NoiseDirection::Normal,
              std::uint64_t seed = 1, double fraction = 1.0) {
  NoiseOptions o;
  o.level = level;
  o.direction = direction;
  o.seed = seed;
  o.fraction = fraction;
  m.V = add_noise(m.V, m.F, o);
  return m;
}

double level_of(const TriMesh& m) { return estimate(m.V, m.F).noise_level; }

// Two meshes as one (the second's indices shifted), e.g. several components.
TriMesh join(const TriMesh& a, const TriMesh& b) {
  TriMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return m;
}

}  // namespace

TEST(Estimate, CleanPlaneAndSphereReadZero) {
  const TriMesh plane = plane_grid(30), sphere = icosphere(4);
  EXPECT_LT(level_of(plane), 1e-9);
  EXPECT_LT(level_of(sphere), 1e-3);  // the cubic fit leaves the sphere's quartic term
  const MeshEstimate e = estimate(plane.V, plane.F);
  EXPECT_NEAR(e.mean_edge_length, mean_edge_length(plane.V, plane.F), 1e-12);
  EXPECT_EQ(e.input_mean_edge_length, mean_edge_length(plane.V, plane.F));
  EXPECT_EQ(e.samples, plane.V.rows());
}

TEST(Estimate, CleanCadShapesReadLow) {
  for (const TriMesh& m : {cube(12), cad_part(40)}) {
    const MeshEstimate e = estimate(m.V, m.F);
    EXPECT_LT(e.noise_level, 0.03);
    EXPECT_GT(e.feature_score, 0.02);
  }
}

TEST(Estimate, KnownNormalNoiseOnGeneratedShapes) {
  // Measured within 10 %; the target is 20 % (0.02 absolute below 0.1).
  for (const TriMesh& m : {plane_grid(40), icosphere(4), cube(16), cad_part(40)})
    for (const double level : {0.05, 0.2, 0.5})
      for (const std::uint64_t seed : {1u, 2u}) {
        const double e = level_of(noisy(m, level, NoiseDirection::Normal, seed));
        EXPECT_NEAR(e, level, level < 0.1 ? 0.02 : 0.2 * level)
            << "level " << level << " seed " << seed << " vertices " << m.V.rows();
      }
}

TEST(Estimate, RandomDirectionNoiseReadsItsNormalComponent) {
  // Random-direction noise of level k has a normal component of deviation k / sqrt(3), and its
  // tangential part shows; noise along the normals has none.
  for (const TriMesh& m : {icosphere(4), cad_part(40)})
    for (const double level : {0.2, 0.5}) {
      const double truth = level / std::sqrt(3.0);
      const TriMesh r = noisy(m, level, NoiseDirection::Random);
      const MeshEstimate e = estimate(r.V, r.F);
      EXPECT_NEAR(e.noise_level, truth, 0.2 * truth);
      EXPECT_GT(e.tangential_share, 0.5) << level;
      EXPECT_LT(e.tail_ratio, 2.0) << level;
      EXPECT_EQ(e.tangential_share, std::clamp(e.tail_ratio, 0.0, 1.0));
      const TriMesh n = noisy(m, level, NoiseDirection::Normal);
      EXPECT_LT(estimate(n.V, n.F).tangential_share, 0.05) << level;
    }
}

namespace {

// A sphere with bumps of a wavelength of five mean edge lengths and an amplitude of 0.3: detail
// finer than the 2-ring fits, which read 0.044 as noise before the detail ratio told it apart.
TriMesh bumpy_sphere() {
  TriMesh m = icosphere(5);
  const double L = mean_edge_length(m.V, m.F), k = 2 * std::acos(-1.0) / (5 * L);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const Eigen::RowVector3d p = m.V.row(i);
    m.V.row(i) *= 1 + 0.3 * L * std::sin(k * p(0)) * std::sin(k * p(1)) * std::sin(k * p(2));
  }
  return m;
}

}  // namespace

TEST(Estimate, FineDetailIsNotNoise) {
  const TriMesh m = bumpy_sphere();
  const MeshEstimate clean = estimate(m.V, m.F);
  EXPECT_GT(clean.detail_ratio, 2.0);  // measured 2.94
  EXPECT_LT(clean.noise_level, 0.03);  // measured 0.019
  for (const double level : {0.1, 0.2}) {
    const MeshEstimate e = estimate(noisy(m, level).V, m.F);
    EXPECT_NEAR(e.noise_level, level, 0.2 * level) << level;  // measured 0.099, 0.204
  }
}

TEST(Estimate, WhiteNoiseReadsTheSameAtEveryScale) {
  // No detail: the 3-ring fit's residual deviation equals the 2-ring's (the shared meshes:
  // 0.97-1.05), so the detail correction leaves the level as it is.
  for (const double level : {0.1, 0.4}) {
    const MeshEstimate e = estimate(noisy(icosphere(4), level).V, icosphere(4).F);
    EXPECT_NEAR(e.detail_ratio, 1.0, 0.1) << level;
  }
}

TEST(Estimate, InvariantUnderScalingAndRigidMotion) {
  const TriMesh m = noisy(cad_part(30), 0.2);
  const MeshEstimate e = estimate(m.V, m.F);
  TriMesh moved = m;
  const Eigen::Matrix3d R = test::rotation(0.7, Eigen::Vector3d(1, 2, 3));
  moved.V = ((m.V * R.transpose() * 1000.0).rowwise() + Eigen::RowVector3d(5e3, -2e3, 7e2)).eval();
  const MeshEstimate f = estimate(moved.V, moved.F);
  EXPECT_NEAR(f.noise_level, e.noise_level, 1e-3 * e.noise_level);
  EXPECT_NEAR(f.noise_std, 1000 * e.noise_std, 1e-3 * 1000 * e.noise_std);
  EXPECT_NEAR(f.feature_score, e.feature_score, 1e-3);
}

TEST(Estimate, Deterministic) {
  const TriMesh m = noisy(icosphere(3), 0.3);
  const MeshEstimate a = estimate(m.V, m.F), b = estimate(m.V, m.F);
  EXPECT_EQ(a.noise_level, b.noise_level);
  EXPECT_EQ(a.feature_score, b.feature_score);
}

// Above max_faces the estimate is made on patches: the statistics stay those of the whole.
TEST(Estimate, LargeMeshesAreMeasuredOnPatches) {
  const TriMesh m = noisy(icosphere(6), 0.3);  // 81,920 faces
  EstimateOptions all, sampled;
  all.max_faces = 0;
  sampled.max_faces = 40000;
  const MeshEstimate a = estimate(m.V, m.F, all), b = estimate(m.V, m.F, sampled);
  EXPECT_EQ(a.faces_measured, m.F.rows());
  EXPECT_LE(b.faces_measured, 40000);
  EXPECT_GE(b.faces_measured, 20000);
  EXPECT_NEAR(b.noise_level, a.noise_level, 0.03 * a.noise_level);
  EXPECT_NEAR(b.noise_level, 0.3, 0.06);
  EXPECT_EQ(b.input_mean_edge_length, a.input_mean_edge_length);
  EXPECT_EQ(estimate(m.V, m.F).faces_measured, m.F.rows());  // the default: below 250,000
}

// Patches that stop short in small components and hold less than half of max_faces: the whole
// mesh is measured instead.
TEST(Estimate, ManySmallComponentsAreMeasuredWhole) {
  const TriMesh ball = icosphere(1);  // 80 faces
  TriMesh m = ball;
  for (int k = 1; k < 150; ++k) {
    TriMesh next = ball;
    next.V.col(0).array() += 3.0 * k;
    m = join(m, next);
  }
  m = noisy(m, 0.2);
  EstimateOptions o;
  o.max_faces = 10000;  // 50 patches of 200 faces asked, 80 found in each
  ASSERT_GT(m.F.rows(), o.max_faces);
  EXPECT_EQ(estimate(m.V, m.F, o).faces_measured, m.F.rows());
  o.max_faces = 5000;
  EXPECT_THROW(estimate(m.V, m.F, o), InvalidParameterError);
}

TEST(Estimate, ImpulsiveNoiseDoesNotBlowUp) {
  const TriMesh base = cad_part(40);
  // A fraction f of the vertices displaced by level 0.5: reads about 0.5 sqrt(f), the deviation
  // over all vertices, and never more than the level.
  for (const double fraction : {0.01, 0.05, 0.2}) {
    const double e = level_of(noisy(base, 0.5, NoiseDirection::Normal, 3, fraction));
    EXPECT_LE(e, 1.3 * 0.5 * std::sqrt(fraction)) << fraction;
  }
  // Gaussian noise 0.3 plus 1 % of the vertices thrown 10 edge lengths: the outliers are trimmed.
  const TriMesh spiky = noisy(noisy(base, 0.3), 10.0, NoiseDirection::Normal, 7, 0.01);
  EXPECT_NEAR(level_of(spiky), 0.3, 0.08);
}

TEST(Estimate, ImpulsiveNoiseShowsInTheOutliersAndTheRms) {
  // 10-30 % of the vertices moved by level 1: noise_level reads the bulk, low at 10 % (0.16-0.19
  // on the shared meshes), while the outliers' share stands out and the RMS with them kept reads
  // about 1 x sqrt(fraction), the deviation over all vertices. At 30 % both read high (0.8-0.9
  // here and on the shared meshes, against 0.55): bounded by the level itself.
  for (const TriMesh& m : {cad_part(40), icosphere(4)})
    for (const double fraction : {0.1, 0.2, 0.3}) {
      const TriMesh n = noisy(m, 1.0, NoiseDirection::Normal, 2, fraction);
      const MeshEstimate e = estimate(n.V, n.F);
      const double rms = std::sqrt(fraction);
      EXPECT_GT(e.outlier_share, 1e-3) << fraction;
      if (fraction < 0.25)
        EXPECT_NEAR(e.rms_level, rms, 0.25 * rms) << fraction << " vertices " << m.V.rows();
      else
        EXPECT_LE(e.rms_level, 1.0) << fraction << " vertices " << m.V.rows();
      EXPECT_GE(e.rms_level, e.noise_level * (1 - 1e-6)) << fraction;
      // Heavier tails than random-direction noise gives (whose tail ratio is near 1).
      EXPECT_GT(e.tail_ratio, 2.0) << fraction;
    }
  // Gaussian noise has no outliers to speak of: the share stays under the threshold auto uses,
  // and the RMS is the level.
  for (const double level : {0.2, 0.5}) {
    const TriMesh n = noisy(cad_part(40), level, NoiseDirection::Normal, 2);
    const MeshEstimate g = estimate(n.V, n.F);
    EXPECT_LT(g.outlier_share, 1e-3) << level;
    EXPECT_NEAR(g.rms_level, g.noise_level, 0.01 * g.noise_level) << level;
  }
}

TEST(Estimate, OpenMultiComponentNonManifoldAndMisoriented) {
  // An open plane, a sphere beside it and a fin on one edge of the plane (non-manifold).
  TriMesh sphere = icosphere(4);
  sphere.V = (sphere.V * 0.5).rowwise() + Eigen::RowVector3d(3, 0, 0);
  TriMesh m = join(plane_grid(50, 2.0), sphere);
  TriMesh fin;
  fin.V.resize(1, 3);
  fin.V << 0, 0, 0.2;
  m.V.conservativeResize(m.V.rows() + 1, 3);
  m.V.row(m.V.rows() - 1) = fin.V.row(0);
  m.F.conservativeResize(m.F.rows() + 1, 3);
  m.F.row(m.F.rows() - 1) << m.F(0, 0), m.F(0, 1), static_cast<int>(m.V.rows()) - 1;
  EXPECT_NEAR(level_of(noisy(m, 0.2)), 0.2, 0.04);

  // Half of the sphere's faces flipped: the estimate orients a copy first.
  TriMesh flipped = noisy(icosphere(4), 0.2);
  const double consistent = level_of(flipped);
  for (Eigen::Index f = 0; f < flipped.F.rows(); f += 2) std::swap(flipped.F(f, 1), flipped.F(f, 2));
  EXPECT_NEAR(level_of(flipped), consistent, 0.02 * consistent);
}

TEST(Estimate, DegenerateInputIsHandled) {
  TriMesh triangle;
  triangle.V.resize(3, 3);
  triangle.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  triangle.F.resize(1, 3);
  triangle.F << 0, 1, 2;
  EXPECT_THROW(estimate(triangle.V, triangle.F), InvalidMeshError);  // nothing to fit

  TriMesh collapsed = icosphere(2);
  collapsed.V.setZero();
  EXPECT_THROW(estimate(collapsed.V, collapsed.F), InvalidMeshError);  // zero edge length

  TriMesh empty;
  empty.V.resize(3, 3);
  EXPECT_THROW(estimate(empty.V, empty.F), InvalidMeshError);

  // Some collapsed faces, a duplicated vertex and an unreferenced one: a finite, sane value.
  TriMesh m = noisy(plane_grid(30), 0.2);
  for (int k = 0; k < 40; ++k) m.V.row(m.F(10 * k, 1)) = m.V.row(m.F(10 * k, 0));
  m.V.conservativeResize(m.V.rows() + 1, 3);
  m.V.row(m.V.rows() - 1) << 100, 100, 100;
  const MeshEstimate e = estimate(m.V, m.F);
  EXPECT_TRUE(std::isfinite(e.noise_level));
  EXPECT_NEAR(e.noise_level, 0.2, 0.08);
  EXPECT_LT(e.samples, m.V.rows());

  EstimateOptions bad;
  bad.smoothing_sigma = 0;
  EXPECT_THROW(estimate(m.V, m.F, bad), InvalidParameterError);
  bad = {};
  bad.feature_angle_deg = 90;
  EXPECT_THROW(bad.validate(), InvalidParameterError);
}

TEST(Estimate, FeatureScoreSeparatesCadFromSmoothShapes) {
  const TriMesh sphere = icosphere(4);
  EXPECT_EQ(estimate(sphere.V, sphere.F).feature_score, 0);
  for (const double level : {0.1, 0.3}) {
    const TriMesh s = noisy(icosphere(4), level), c = noisy(cad_part(40), level);
    const MeshEstimate es = estimate(s.V, s.F), ec = estimate(c.V, c.F);
    EXPECT_LT(es.feature_score, 0.01) << level;
    EXPECT_GT(ec.feature_score, 0.02) << level;
    EXPECT_LE(ec.feature_score, 1);
  }
}

TEST(Estimate, SharedPairsAndCleanMeshes) {
  const std::filesystem::path data = MESHDENOISE_DATA_DIR;
  if (!std::filesystem::exists(data / "pairs")) GTEST_SKIP() << "no shared data at " << data;
  // Published pairs (nominal level in the name; never tuned on): within 15 % of it.
  for (const auto& [name, level] : {std::pair<std::string, double>{"fandisk-0.3", 0.3},
                                    {"block-0.4", 0.4},
                                    {"bunny-0.2", 0.2},
                                    {"nicolo-0.2", 0.2},
                                    {"sharp_sphere-0.3", 0.3}}) {
    const TriMesh m = read_mesh((test::pair_dir(name) / "noisy.obj").string());
    EXPECT_NEAR(level_of(m), level, 0.15 * level) << name;
  }
  for (const char* name : {"fandisk.obj", "joint.obj", "casting.obj", "part.obj"}) {
    const TriMesh m = read_mesh((data / "clean" / name).string());
    EXPECT_LT(level_of(m), 0.03) << name;
  }
  const TriMesh fandisk = read_mesh((data / "clean" / "fandisk.obj").string());
  EXPECT_GT(estimate(fandisk.V, fandisk.F).feature_score, 0.02);
  const TriMesh bunny = read_mesh((data / "clean" / "bunny.obj").string());
  EXPECT_LT(estimate(bunny.V, bunny.F).feature_score, 0.01);
}
