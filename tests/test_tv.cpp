// TV normal filtering (Zhang et al. 2015a) through denoise(): the ALM of ASO with the unweighted
// gradient operator.
#include <gtest/gtest.h>

#include <filesystem>

#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "test_support.h"

using namespace meshdenoise;
using namespace meshdenoise::test;
namespace fs = std::filesystem;

namespace {

TriMesh noisy_cube(std::uint64_t seed = 11) { return with_noise(cube(8), seed); }

// The TV objective at unit mean edge length: alpha/2 sum A |N - Nin|^2 + sum len(e) |G N|.
double tv_energy(const TriMesh& m, const Vectors& N, double alpha) {
  const double l = mean_edge_length(m.V, m.F);
  const Vertices Vs = m.V / l;
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  FaceOperator G(RegularizerOperator::Gradient, Vs, m.F, t);
  G.set_weights(Eigen::VectorXd::Ones(t.num_edges()));
  const Eigen::MatrixXd GN = G.matrix() * N;
  const Eigen::VectorXd A = face_areas(Vs, m.F);
  const Vectors Nin = face_normals(Vs, m.F);
  return 0.5 * alpha * (A.array() * (N - Nin).rowwise().squaredNorm().array()).sum() +
         (G.measure().array() * GN.rowwise().norm().array()).sum();
}

}  // namespace

TEST(Tv, PlaneAndCubeAreFixedPoints) {
  const TriMesh plane = plane_grid(10, 2.0);
  EXPECT_LT(max_row_distance(denoise(plane, TvOptions{}).V, plane.V), 1e-9);
  // TV shrinks jumps (the contrast loss of ROF models): strips of faces along a 90-degree edge
  // turn slightly towards each other, so a clean cube moves a little, boundedly. Measured on
  // cube(6): 2.2e-3 rad^2, 0.16 l.
  const TriMesh c = cube(6);
  const DenoiseResult r = denoise(c, TvOptions{});
  EXPECT_LT(normal_error(r.V, c.V, c.F).msae, 4e-3);
  EXPECT_LT(max_row_distance(r.V, c.V), 0.25 * mean_edge_length(c.V, c.F));
  // With a large alpha fidelity wins and the cube is nearly kept.
  TvOptions strong;
  strong.alpha = 100;
  EXPECT_LT(normal_error(denoise(c, strong).V, c.V, c.F).msae, 1e-4);  // measured 4.3e-5
}

TEST(Tv, RigidMotionAndScaleCommute) {
  const TriMesh m = noisy_cube();
  TvOptions o;
  o.cg_tolerance = 0;  // every solve to 1e-6: looser solves stop at different iterates
  const DenoiseResult a = denoise(m, o);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  TriMesh moved = m;
  moved.V = ((m.V * R.transpose()) * 1000.0).rowwise() + Eigen::RowVector3d(1, 2, 3);
  const DenoiseResult b = denoise(moved, o);
  const Vertices expect = ((a.V * R.transpose()) * 1000.0).rowwise() + Eigen::RowVector3d(1, 2, 3);
  EXPECT_LT(max_row_distance(expect, b.V) / 1000.0, 1e-5 * mean_edge_length(m.V, m.F));
}

TEST(Tv, DeterministicAndEnergyDecreases) {
  const TriMesh m = noisy_cube();
  const TvOptions o;
  const DenoiseResult a = denoise(m, o), b = denoise(m, o);
  EXPECT_EQ(a.V, b.V);
  const Vectors Nin = face_normals(m.V, m.F);
  const double before = tv_energy(m, Nin, o.alpha);
  const double after = tv_energy(m, a.normals, o.alpha);
  EXPECT_LT(after, 0.5 * before) << before << " -> " << after;
  // More iterations do not raise the objective much beyond the 10-iteration value.
  TvOptions few = o;
  few.iterations = 10;
  const double after10 = tv_energy(m, denoise(m, few).normals, o.alpha);
  EXPECT_LT(after, after10 * 1.02);
}

TEST(Tv, FandiskErrorDropsFiveFold) {
  const fs::path dir = fs::path(MESHDENOISE_DATA_DIR) / "pairs/fandisk-0.3";
  if (!fs::exists(dir)) GTEST_SKIP() << "no shared data at " << dir;
  const TriMesh noisy = read_mesh((dir / "noisy.obj").string());
  const TriMesh clean = read_mesh((dir / "clean.obj").string());
  const DenoiseResult r = denoise(noisy, TvOptions{});
  const double before = normal_error(noisy.V, clean.V, clean.F).msae;
  const double after = normal_error(r.V, clean.V, clean.F).msae;
  EXPECT_LT(after, before / 5) << before << " -> " << after;
}

TEST(Tv, InvalidParametersAreRejected) {
  TvOptions o;
  o.alpha = 0;
  EXPECT_THROW(denoise(cube(2), o), InvalidParameterError);
}
