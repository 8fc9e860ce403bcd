// ASO end to end through denoise(): fixed points, invariances, solver agreement, data bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <filesystem>
#include <string>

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

TriMesh noisy_cube(std::uint64_t seed = 3) { return with_noise(cube(8), seed); }

}  // namespace

TEST(Aso, PlaneIsAFixedPoint) {
  TriMesh m = plane_grid(12, 3.0);
  const DenoiseResult r = denoise(m, AsoOptions::preset("cad"));
  EXPECT_LT(max_row_distance(r.V, m.V), 1e-9);
  EXPECT_LE(r.iterations, 2);  // normals do not move: the change test stops at k = 2
}

TEST(Aso, CleanCubeIsAFixedPoint) {
  // At a 90-degree edge w = exp(-1/sigma^2): with a small sigma the edge carries no weight and the
  // cube is a fixed point to solver precision.
  const TriMesh m = cube(6);
  const double l = mean_edge_length(m.V, m.F);
  AsoOptions o = AsoOptions::preset("cad");
  o.sigma = 0.3;
  const DenoiseResult r = denoise(m, o);
  EXPECT_LT(max_row_distance(r.V, m.V), 1e-5 * l);
  EXPECT_LT(normal_error(r.V, m.V, m.F).msae, 1e-10);
}

TEST(Aso, CleanCubeMovesLittleWithThePreset) {
  // With the cad preset (sigma 0.7, w = 0.13 across the edges) the L1 model trades a slight
  // rounding of the edges for fidelity: bounded, not zero. Measured: 1.0e-3 rad^2, 0.09 l.
  const TriMesh m = cube(6);
  const double l = mean_edge_length(m.V, m.F);
  const DenoiseResult r = denoise(m, AsoOptions::preset("cad"));
  EXPECT_LT(max_row_distance(r.V, m.V), 0.15 * l);
  EXPECT_LT(normal_error(r.V, m.V, m.F).msae, 2e-3);
}

TEST(Aso, DenoisesANoisyCube) {
  const TriMesh clean = cube(8);
  const TriMesh noisy = noisy_cube();
  const DenoiseResult r = denoise(noisy, AsoOptions::preset("cad"));
  const double before = normal_error(noisy.V, clean.V, clean.F).msae;
  const double after = normal_error(r.V, clean.V, clean.F).msae;
  EXPECT_LT(after, before / 20) << before << " -> " << after;
  EXPECT_GE(r.iterations, 1);
  EXPECT_LE(r.iterations, 70);
  EXPECT_TRUE(r.V.allFinite());
}

// Invariance holds up to the CG accuracy: round-off differs between the two poses, so the
// solves stop at different iterates. Measured: 7.4e-5 l at the default, 5.6e-7 l with every
// solve to 1e-6 (cg_tolerance 0).
TEST(Aso, RigidMotionCommutes) {
  const TriMesh m = noisy_cube();
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::RowVector3d t(5, -3, 100);
  TriMesh moved = m;
  moved.V = (m.V * R.transpose()).rowwise() + t;
  for (const auto& [c, bound] : {std::pair{AsoOptions{}.cg_tolerance, 1e-3}, std::pair{0.0, 1e-5}}) {
    AsoOptions o = AsoOptions::preset("cad");
    o.cg_tolerance = c;
    const DenoiseResult a = denoise(m, o);
    const DenoiseResult b = denoise(moved, o);
    const Vertices a_moved = (a.V * R.transpose()).rowwise() + t;
    const double d = max_row_distance(a_moved, b.V) / mean_edge_length(m.V, m.F);
    EXPECT_LT(d, bound) << c;
  }
}

TEST(Aso, UniformScalingCommutes) {
  const TriMesh m = noisy_cube();
  for (double s : {1e-3, 1e3}) {
    TriMesh scaled = m;
    scaled.V *= s;
    const DenoiseResult a = denoise(m, AsoOptions::preset("cad"));
    const DenoiseResult b = denoise(scaled, AsoOptions::preset("cad"));
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_LT(max_row_distance(a.V * s, b.V) / s, 1e-5 * mean_edge_length(m.V, m.F)) << s;
  }
}

TEST(Aso, SameInputSameOutput) {
  const TriMesh m = noisy_cube();
  const DenoiseResult a = denoise(m, AsoOptions::preset("cad"));
  const DenoiseResult b = denoise(m, AsoOptions::preset("cad"));
  EXPECT_EQ(a.V, b.V);
}

// CG agrees with the factorisation to its accuracy, and closer when asked, with either
// preconditioner: after 10 iterations the normals differ by 2.2e-3 (Jacobi) / 2.0e-3 (incomplete
// Cholesky) at the default and by 3.2e-6 / 6.1e-7 with every solve to 1e-6.
TEST(Aso, CholeskyAndConjugateGradientsAgree) {
  const TriMesh m = noisy_cube();
  AsoOptions o = AsoOptions::preset("cad");
  o.iterations = 10;
  o.solver = LinearSolver::Cholesky;
  const DenoiseResult chol = denoise(m, o);
  for (const CgPreconditioner pre : {CgPreconditioner::Jacobi, CgPreconditioner::IncompleteCholesky}) {
    o.solver = LinearSolver::ConjugateGradient;
    o.cg_preconditioner = pre;
    o.cg_tolerance = AsoOptions{}.cg_tolerance;
    const double d_default = (denoise(m, o).normals - chol.normals).rowwise().norm().maxCoeff();
    o.cg_tolerance = 0;
    const double d_tight = (denoise(m, o).normals - chol.normals).rowwise().norm().maxCoeff();
    EXPECT_LT(d_default, 1e-2);
    EXPECT_LT(d_tight, 1e-4);
    EXPECT_LT(d_tight, d_default);
  }
}

TEST(Aso, FixedWeightsDifferFromDynamic) {
  const TriMesh clean = cube(8);
  const TriMesh m = noisy_cube();
  AsoOptions o = AsoOptions::preset("cad");
  const double dynamic_err = normal_error(denoise(m, o).V, clean.V, clean.F).msae;
  o.fixed_weights = true;
  const double fixed_err = normal_error(denoise(m, o).V, clean.V, clean.F).msae;
  EXPECT_NE(dynamic_err, fixed_err);
  EXPECT_LT(dynamic_err, fixed_err);  // the paper's Fig. 2 claim, on a noisy cube
}

// A plane whose centre vertex is pushed one edge length sideways: two faces fold over (normal -z).
// The paper's weights exp(-|n1-n2|^2/2 sigma^2) are about 0.02 across the fold at sigma 0.7, so
// the filtered normals stay folded; with guided weights (vertex-ring means) the folded faces are
// coupled to their neighbours and every filtered normal comes back within 90 degrees of +z.
TEST(Aso, GuidedWeightsUnfoldAFlippedFace) {
  const TriMesh clean = plane_grid(8);
  TriMesh m = clean;
  const double l = mean_edge_length(m.V, m.F);
  Eigen::Index centre = 0;
  (m.V.rowwise() - m.V.colwise().mean()).rowwise().norm().minCoeff(&centre);
  m.V(centre, 0) += l;
  m.V(centre, 2) += 0.05 * l;
  const Eigen::RowVector3d up(0, 0, 1);
  auto folded = [&](const Vectors& N) { return ((N * up.transpose()).array() < 0).count(); };
  ASSERT_GE(folded(face_normals(m.V, m.F)), 1);  // the input has a flipped face
  const Topology topo = build_topology(m.F, static_cast<int>(m.V.rows()));
  AsoOptions o = AsoOptions::preset("cad");
  const NormalFilterResult paper = aso_filter_normals(m.V, m.F, topo, o);
  EXPECT_GE(folded(paper.normals), 1);  // the paper's weights leave it flipped
  o.guided_weights = true;
  const NormalFilterResult guided = aso_filter_normals(m.V, m.F, topo, o);
  EXPECT_EQ(folded(guided.normals), 0);
  EXPECT_GT((guided.normals * up.transpose()).minCoeff(), std::cos(5.0 * std::numbers::pi / 180));
}

TEST(Aso, GuidedWeightsOffIsThePaperPath) {
  const TriMesh m = noisy_cube();
  AsoOptions o = AsoOptions::preset("cad");
  EXPECT_FALSE(o.guided_weights);  // the paper's weights are the default
  const DenoiseResult a = denoise(m, o);
  o.guided_weights = true;
  const DenoiseResult b = denoise(m, o);
  EXPECT_GT(max_row_distance(a.V, b.V), 0.0);
  // Without anisotropic weights there is nothing to guide: the same bits either way.
  o.isotropic = true;
  const DenoiseResult c = denoise(m, o);
  o.guided_weights = false;
  const DenoiseResult d = denoise(m, o);
  EXPECT_EQ(max_row_distance(c.V, d.V), 0.0);
}

TEST(Aso, AblationOperatorsRunAndDenoise) {
  const TriMesh clean = cube(8);
  const TriMesh m = noisy_cube();
  const double before = normal_error(m.V, clean.V, clean.F).msae;
  for (RegularizerOperator op : {RegularizerOperator::Gradient, RegularizerOperator::Laplace}) {
    AsoOptions o = AsoOptions::preset("cad");
    o.regularizer = op;
    const DenoiseResult r = denoise(m, o);
    EXPECT_LT(normal_error(r.V, clean.V, clean.F).msae, before / 5);
  }
}

TEST(Aso, QuadraticNormKeepsAPlane) {
  // D N = 0 for equal normals, so P = 0, lambda = 0 and the N-step returns the input.
  TriMesh m = plane_grid(12, 3.0);
  AsoOptions o = AsoOptions::preset("smooth");
  o.norm = RegularizerNorm::Quadratic;
  const DenoiseResult r = denoise(m, o);
  EXPECT_LT(max_row_distance(r.V, m.V), 1e-9);
}

TEST(Aso, QuadraticNormSmoothsASphere) {
  // A low-pass of the normals: a few ALM iterations, and on a coarse sphere closer than either
  // preset. Measured (icosphere(3), seed 5, level 0.3): input 281e-3 rad^2, cad 8.67e-3, smooth
  // 19.9e-3, quadratic alpha 0.5 4.36e-3 in 4 iterations.
  const TriMesh clean = icosphere(3);
  const TriMesh noisy = with_noise(clean, 5, 0.3);
  auto msae = [&](const DenoiseResult& r) { return normal_error(r.V, clean.V, clean.F).msae; };
  const double cad = msae(denoise(noisy, AsoOptions::preset("cad")));
  const double smooth = msae(denoise(noisy, AsoOptions::preset("smooth")));
  AsoOptions o = AsoOptions::preset("smooth");
  o.norm = RegularizerNorm::Quadratic;
  o.alpha = 0.5;
  const DenoiseResult r = denoise(noisy, o);
  EXPECT_LT(msae(r), 0.7 * std::min(cad, smooth)) << cad << " " << smooth << " " << msae(r);
  EXPECT_LE(r.iterations, 8);
  EXPECT_LT(r.residual, 0.05) << r.residual;
}

TEST(Aso, HuberNormWithLargeDeltaIsTheQuadraticNorm) {
  // Every |W| below the knee: Huber(alpha, r, delta) runs the quadratic norm's iteration at
  // alpha x delta, r x delta (the energy and the ALM's terms scale by delta; lambda by 1/delta).
  const TriMesh clean = icosphere(3);
  const TriMesh noisy = with_noise(clean, 5, 0.3);
  AsoOptions q = AsoOptions::preset("smooth");
  q.norm = RegularizerNorm::Quadratic;
  q.alpha = 0.5;
  AsoOptions h = q;
  h.norm = RegularizerNorm::Huber;
  h.huber_delta = 100;
  h.alpha = q.alpha / h.huber_delta;
  h.penalty = q.penalty / h.huber_delta;
  const Topology topo = build_topology(noisy.F, static_cast<int>(noisy.V.rows()));
  const NormalFilterResult a = aso_filter_normals(noisy.V, noisy.F, topo, q);
  const NormalFilterResult b = aso_filter_normals(noisy.V, noisy.F, topo, h);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_LT(max_row_distance(a.normals, b.normals), 1e-9);
}

TEST(Aso, HuberNormWithSmallDeltaIsTheL1Model) {
  // The proximal map differs from shrinkage by O(delta) where |W| < 1/r + delta.
  const TriMesh m = noisy_cube();
  AsoOptions l1 = AsoOptions::preset("cad");
  l1.iterations = 10;
  AsoOptions h = l1;
  h.norm = RegularizerNorm::Huber;
  h.huber_delta = 1e-10;
  const Topology topo = build_topology(m.F, static_cast<int>(m.V.rows()));
  const NormalFilterResult a = aso_filter_normals(m.V, m.F, topo, l1);
  const NormalFilterResult b = aso_filter_normals(m.V, m.F, topo, h);
  EXPECT_LT(max_row_distance(a.normals, b.normals), 1e-7);
  h.huber_delta = 0.3;  // and the option is not ignored
  EXPECT_GT(max_row_distance(a.normals, aso_filter_normals(m.V, m.F, topo, h).normals), 1e-3);
}

TEST(Aso, ProgressReportsEveryIteration) {
  const TriMesh m = noisy_cube();
  int normal_calls = 0, vertex_calls = 0;
  AsoOptions o = AsoOptions::preset("cad");
  const DenoiseResult r = denoise(m, o, [&](const Progress& p) {
    (p.stage == "normals" ? normal_calls : vertex_calls)++;
  });
  EXPECT_EQ(normal_calls, r.iterations);
  EXPECT_EQ(vertex_calls, o.vertex.iterations);
}

// The stall rule only chooses where to stop: the run equals the paper's rule run for as many
// iterations, bit for bit, and it stops at the first iteration where the rule holds.
TEST(Aso, StallRuleStopsAtTheFirstPlateauAndOnlyTruncates) {
  const TriMesh m = noisy_cube();
  AsoOptions o = AsoOptions::preset("cad");
  o.stall_window = 3;
  std::vector<double> changes;
  const DenoiseResult r = denoise(m, o, [&](const Progress& p) {
    if (p.stage == "normals") changes.push_back(p.residual);
  });
  ASSERT_EQ(static_cast<int>(changes.size()), r.iterations);
  ASSERT_LT(r.iterations, o.iterations);  // the cube's change plateaus above the tolerance
  ASSERT_GT(changes.back(), o.tolerance);
  auto holds = [&](size_t k) {  // the rule after iteration k (1-based)
    if (k < 6) return false;
    const auto end = changes.begin() + static_cast<std::ptrdiff_t>(k);
    return *std::min_element(end - 3, end) >= 0.9 * *std::min_element(end - 6, end - 3);
  };
  for (size_t k = 1; k < changes.size(); ++k) EXPECT_FALSE(holds(k)) << k;
  EXPECT_TRUE(holds(changes.size()));

  AsoOptions paper = o;
  paper.stall_window = 0;
  paper.iterations = r.iterations;
  const DenoiseResult p = denoise(m, paper);
  EXPECT_EQ(p.iterations, r.iterations);
  EXPECT_EQ(max_row_distance(p.V, r.V), 0.0);
}

TEST(Aso, InvalidParametersAreRejected) {
  const TriMesh m = cube(2);
  AsoOptions o;
  o.alpha = -1;
  EXPECT_THROW(denoise(m, o), InvalidParameterError);
  o = AsoOptions{};
  o.sigma = 0;
  EXPECT_THROW(denoise(m, o), InvalidParameterError);
  o = AsoOptions{};
  o.iterations = 0;
  EXPECT_THROW(denoise(m, o), InvalidParameterError);
  o = AsoOptions{};
  o.vertex.iterations = 0;
  EXPECT_THROW(denoise(m, o), InvalidParameterError);
  EXPECT_THROW(AsoOptions::preset("sharp"), InvalidParameterError);
}

TEST(Aso, OddMeshesKeepEveryFace) {
  // Two noisy cubes, one with a flipped face, plus a dangling non-manifold fin and a sliver.
  TriMesh a = noisy_cube(5), b = noisy_cube(6);
  b.V.col(0).array() += 3.0;
  TriMesh m;
  const Eigen::Index na = a.V.rows(), nb = b.V.rows();
  m.V.resize(na + nb + 2, 3);
  m.V << a.V, b.V, Eigen::RowVector3d(0.5, 0.5, 2.0), Eigen::RowVector3d(0.5, 0.5, 1.0 + 1e-9);
  m.F.resize(a.F.rows() + b.F.rows() + 2, 3);
  m.F << a.F, (b.F.array() + static_cast<int>(na)).matrix(),
      Eigen::RowVector3i(a.F(0, 0), a.F(0, 1), static_cast<int>(na + nb)),
      Eigen::RowVector3i(a.F(1, 0), a.F(1, 1), static_cast<int>(na + nb + 1));
  std::swap(m.F(10, 1), m.F(10, 2));
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  ASSERT_GT(t.num_nonmanifold_edges, 0);
  ASSERT_GT(t.num_inconsistent_edges, 0);
  ASSERT_EQ(t.num_components, 2);
  const DenoiseResult r = denoise(m, AsoOptions::preset("cad"));
  EXPECT_EQ(r.V.rows(), m.V.rows());
  EXPECT_TRUE(r.V.allFinite());
  EXPECT_GE(r.reoriented_faces, 1);
  // The flipped face's filtered normal is reported in the caller's winding.
  EXPECT_LT(r.normals.row(10).dot(face_normals(m.V, m.F).row(10)), 1.0 + 1e-12);
  EXPECT_GT(r.normals.row(10).dot(face_normals(m.V, m.F).row(10)), 0.5);
}

TEST(Aso, FlippedFaceGivesTheSameGeometry) {
  const TriMesh m = noisy_cube();
  TriMesh flipped = m;
  std::swap(flipped.F(7, 1), flipped.F(7, 2));
  const DenoiseResult a = denoise(m, AsoOptions::preset("cad"));
  const DenoiseResult b = denoise(flipped, AsoOptions::preset("cad"));
  EXPECT_EQ(b.reoriented_faces, 1);
  EXPECT_LT(max_row_distance(a.V, b.V), 1e-9);
}

TEST(VertexUpdate, GroundTruthNormalsReproduceFandisk) {
  const fs::path dir = pair_dir("fandisk-0.3");
  if (!fs::exists(dir)) GTEST_SKIP() << "no shared data at " << dir;
  const TriMesh noisy = read_mesh((dir / "noisy.obj").string());
  const TriMesh clean = read_mesh((dir / "clean.obj").string());
  const Topology t = build_topology(noisy.F, static_cast<int>(noisy.V.rows()));
  const Vertices X =
      update_vertices(noisy.V, noisy.F, t, face_normals(clean.V, clean.F), VertexUpdateOptions{}).V;
  EXPECT_LT(normal_error(X, clean.V, clean.F).msae, 1e-5);
  const double ev2 = vertex_error({X, noisy.F}, clean).ev2;
  EXPECT_LT(ev2, 0.02 * mean_edge_length(clean.V, clean.F));
}

// The quality bounds, measured on the published noisy files with the cad preset.
class AsoQuality : public ::testing::TestWithParam<std::pair<const char*, double>> {};

TEST_P(AsoQuality, CadPresetMeetsBound) {
  const auto [name, bound] = GetParam();
  const fs::path dir = pair_dir(name);
  if (!fs::exists(dir)) GTEST_SKIP() << "no shared data at " << dir;
  const TriMesh noisy = read_mesh((dir / "noisy.obj").string());
  const TriMesh clean = read_mesh((dir / "clean.obj").string());
  const DenoiseResult r = denoise(noisy, AsoOptions::preset("cad"));
  const NormalError e = normal_error(r.V, clean.V, clean.F);
  EXPECT_LE(e.msae, bound) << name << ": MSAE " << e.msae << " rad^2";
}

INSTANTIATE_TEST_SUITE_P(SharedPairs, AsoQuality,
                         ::testing::Values(std::make_pair("fandisk-0.3", 9e-3),
                                           std::make_pair("block-0.4", 2e-2)),
                         [](const auto& info) {
                           std::string name = info.param.first;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });
