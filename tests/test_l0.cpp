#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"
#include "meshdenoise/l0.h"
#include "meshdenoise/metrics.h"

using namespace meshdenoise;

namespace {

// Square grid of n x n split quads in the plane z = 0, side 1.
TriMesh grid(int n) {
  TriMesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.V.row(j * (n + 1) + i) << double(i) / n, double(j) / n, 0.0;
  m.F.resize(2 * n * n, 3);
  int f = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.F.row(f++) << a, b, c;
      m.F.row(f++) << a, c, d;
    }
  return m;
}

// Closed cube [-0.5, 0.5]^3, each side an n x n grid of split quads, welded, outward winding.
TriMesh cube(int n) {
  std::map<std::array<long, 3>, int> index;
  std::vector<Eigen::RowVector3d> verts;
  std::vector<std::array<int, 3>> faces;
  auto vertex = [&](const Eigen::RowVector3d& p) {
    const std::array<long, 3> key = {std::lround(p.x() * 2 * n), std::lround(p.y() * 2 * n),
                                     std::lround(p.z() * 2 * n)};
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    verts.push_back(p);
    return index[key] = static_cast<int>(verts.size()) - 1;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2) {
      Eigen::RowVector3d normal = Eigen::RowVector3d::Zero(), u = normal, v = normal;
      normal(axis) = side;
      u((axis + 1) % 3) = 1;
      v((axis + 2) % 3) = 1;
      if (side < 0) std::swap(u, v);  // keep u x v = normal
      auto at = [&](int i, int j) {
        return vertex(0.5 * normal + (double(i) / n - 0.5) * u + (double(j) / n - 0.5) * v);
      };
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
          faces.push_back({a, b, c});
          faces.push_back({a, c, d});
        }
    }
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(verts.size()), 3);
  for (size_t i = 0; i < verts.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = verts[i];
  m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    m.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  return m;
}

// Gaussian displacement along the vertex normals, sigma = level x mean edge length.
Vertices add_noise(const TriMesh& m, double level, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, level * mean_edge_length(m.V, m.F));
  const Vectors N = vertex_normals(m.V, m.F);
  Vertices V = m.V;
  for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) += g(rng) * N.row(i);
  return V;
}

Vertices run(const Vertices& V, const Faces& F, L0Options o = {}, L0Report* report = nullptr) {
  o.record_rounds = report != nullptr;
  L0Result r = l0_denoise(V, F, build_topology(F, static_cast<int>(V.rows())), o);
  if (report) *report = std::move(r.report);
  return std::move(r.V);
}

}  // namespace

TEST(L0, OptionsValidate) {
  EXPECT_NO_THROW(L0Options{}.validate());
  auto expect_field = [](L0Options o, const std::string& field) {
    try {
      o.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const InvalidParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  L0Options o;
  o.lambda = 0;
  expect_field(o, "lambda");
  o = {};
  o.lambda = std::nan("");
  expect_field(o, "lambda");
  o = {};
  o.beta_min = 2e3;
  expect_field(o, "beta-min");
  o = {};
  o.beta_max = 1e13;
  expect_field(o, "beta-max");
  o = {};
  o.beta_rate = 1;
  expect_field(o, "beta-rate");
  o = {};
  o.beta_rate = 1.0001;  // 2.4e5 rounds
  expect_field(o, "beta-rate");
  o = {};
  o.regularizer = -1;
  expect_field(o, "regularizer");
  o = {};
  o.cg_tolerance = 0.1;
  expect_field(o, "cg-tolerance");
  o = {};
  o.cg_max_iterations = 0;
  expect_field(o, "cg-max-iterations");
}

TEST(L0, PaperScheduleHasFortyRounds) {
  const TriMesh m = cube(3);
  const Vertices V = add_noise(m, 0.1, 3);
  std::vector<Progress> seen;
  const ProgressCallback cb = [&](const Progress& p) { seen.push_back(p); };
  L0Options o;
  o.record_rounds = true;
  const L0Report report = l0_denoise(V, m.F, build_topology(m.F, static_cast<int>(V.rows())), o, cb).report;
  ASSERT_EQ(seen.size(), 40u);  // beta = 1e-3 * sqrt(2)^k < 1e3: k = 0..39
  for (size_t k = 0; k < seen.size(); ++k) {
    EXPECT_EQ(seen[k].stage, "positions");
    EXPECT_EQ(seen[k].iteration, static_cast<int>(k) + 1);
    EXPECT_EQ(seen[k].max_iterations, 40);
    EXPECT_DOUBLE_EQ(seen[k].residual, report.rounds[k].residual);
  }
  ASSERT_EQ(report.rounds.size(), 40u);
  EXPECT_DOUBLE_EQ(report.rounds.front().beta, 1e-3);
  EXPECT_NEAR(report.rounds.back().beta, 1e-3 * std::pow(2.0, 19.5), 1e-9);
  // a = 0.1 gamma, halved every round; lambda = 0.02 gamma (units of l̄^2).
  EXPECT_NEAR(report.rounds.front().alpha, 0.1 * report.mean_dihedral_angle, 1e-15);
  EXPECT_NEAR(report.rounds[5].alpha, 0.1 * report.mean_dihedral_angle / 32, 1e-15);
  EXPECT_NEAR(report.lambda, 0.02 * report.mean_dihedral_angle, 1e-15);
  EXPECT_EQ(report.operator_edges, 3 * m.F.rows() / 2);  // closed: every edge interior
}

TEST(L0, PlaneStaysPlane) {
  // A tilted plane with in-plane jitter: D vanishes on coplanar quads, the mean dihedral angle is
  // zero, so nothing may move it off its plane.
  TriMesh m = grid(12);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    m.V.row(i) += Eigen::RowVector3d(jitter(rng), jitter(rng), 0);
  const Eigen::Matrix3d Rot =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Vertices V = m.V * Rot.transpose();
  const Eigen::RowVector3d normal = (Eigen::Vector3d(0, 0, 1).transpose() * Rot.transpose());
  const Vertices out = run(V, m.F);
  const double plane = normal.dot(V.row(0));
  for (Eigen::Index i = 0; i < out.rows(); ++i) EXPECT_NEAR(normal.dot(out.row(i)), plane, 1e-9);
  EXPECT_LT((out - V).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(L0, NoisyPlaneGetsFlatter) {
  TriMesh m = grid(16);
  const Vertices V = add_noise(m, 0.1, 11);
  // RMS distance to the plane z = mean z.
  auto spread = [](const Vertices& P) {
    return std::sqrt((P.col(2).array() - P.col(2).mean()).square().mean());
  };
  const double paper = spread(run(V, m.F));
  L0Options strong;
  strong.lambda = 0.2;
  const double ten_times = spread(run(V, m.F, strong));
  // Measured 0.68 and 0.083 of the input's spread: the paper's lambda is weak at this noise.
  EXPECT_LT(paper, 0.8 * spread(V));
  EXPECT_LT(ten_times, 0.15 * spread(V));
}

TEST(L0, CleanCubeStaysCube) {
  const TriMesh m = cube(6);
  const Vertices out = run(m.V, m.F);
  const double l = mean_edge_length(m.V, m.F);
  EXPECT_LT((out - m.V).rowwise().norm().maxCoeff(), 0.05 * l);
  EXPECT_LT(normal_error(out, m.V, m.F).mean_angle_deg, 1.0);
}

TEST(L0, NoisyCubeRecoversItsFaces) {
  const TriMesh m = cube(8);
  const Vertices V = add_noise(m, 0.1, 5);
  const double before = normal_error(V, m.V, m.F).msae;
  const double after = normal_error(run(V, m.F), m.V, m.F).msae;
  EXPECT_LT(after, 0.2 * before) << before << " -> " << after;
}

TEST(L0, RigidMotionAndScaleCommute) {
  const TriMesh m = cube(6);
  const Vertices V = add_noise(m, 0.15, 9);
  const Eigen::Matrix3d Rot =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(-1, 0.5, 2).normalized()).toRotationMatrix();
  const Eigen::RowVector3d shift(250.0, -1300.0, 42.0);
  const double scale = 1000.0;
  const Vertices W = ((V * Rot.transpose()) * scale).rowwise() + shift;
  const Vertices a = run(V, m.F);
  const Vertices b = run(W, m.F);
  const Vertices a_moved = ((a * Rot.transpose()) * scale).rowwise() + shift;
  const double l = mean_edge_length(W, m.F);
  EXPECT_LT((a_moved - b).cwiseAbs().maxCoeff() / l, 1e-6);
}

TEST(L0, Deterministic) {
  const TriMesh m = cube(5);
  const Vertices V = add_noise(m, 0.2, 1);
  const Vertices a = run(V, m.F), b = run(V, m.F);
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0);
}

TEST(L0, CholeskyAgreesWithConjugateGradient) {
  const TriMesh m = cube(6);
  const Vertices V = add_noise(m, 0.2, 2);
  L0Options chol;
  chol.solver = LinearSolver::Cholesky;
  L0Report rc, rg;
  const Vertices a = run(V, m.F, chol, &rc), b = run(V, m.F, {}, &rg);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff() / rc.mean_edge_length, 1e-6);
  for (const L0Round& r : rc.rounds) EXPECT_EQ(r.solver_iterations, 0);
  EXPECT_GT(rg.rounds.back().solver_iterations, 0);
}

TEST(L0, EnergyDecreases) {
  const TriMesh m = cube(8);
  const Vertices V = add_noise(m, 0.2, 4);
  for (const bool update : {true, false}) {
    L0Options o;
    o.fixed_operator = !update;
    L0Report report;
    run(V, m.F, o, &report);
    ASSERT_EQ(report.rounds.size(), 40u);
    // Both half steps minimise the round's penalised energy exactly (CG to 1e-10).
    for (const L0Round& r : report.rounds)
      EXPECT_LE(r.energy_after, r.energy_before * (1 + 1e-9) + 1e-12) << "beta " << r.beta;
    // The L0 energy at the largest beta ends below the input's.
    EXPECT_LT(report.rounds.back().l0_energy, report.initial_l0_energy);
    EXPECT_GT(report.rounds.back().nonzero, 0);
  }
}

TEST(L0, BoundaryNonManifoldDegenerateAndComponents) {
  // Component 1: an open noisy grid (boundary edges). Component 2: a fin of three faces on one
  // edge (non-manifold) plus a degenerate face. Component 3: a noisy closed cube.
  TriMesh g = grid(6);
  g.V = add_noise(g, 0.2, 8);
  TriMesh c = cube(3);
  c.V = add_noise(c, 0.2, 6);
  Vertices fin(6, 3);
  fin << 5, 0, 0, 6, 0, 0, 5.5, 1, 0, 5.5, -1, 0, 5.5, 0, 1, 5.5, 1.0, 0.0;  // 5 duplicates 2
  const int nf = 5;
  Faces finF(nf, 3);
  // Three faces on (0,1); face 3 has zero area; face 4 repeats a vertex (listed at no edge, so
  // (0,4) keeps the one face 2 gives it).
  finF << 0, 1, 2, 1, 0, 3, 0, 1, 4, 2, 1, 5, 0, 0, 4;
  const int ng = static_cast<int>(g.V.rows()), nc = static_cast<int>(c.V.rows());
  Vertices V(ng + nc + fin.rows() + 1, 3);
  V << g.V, c.V.rowwise() + Eigen::RowVector3d(3, 0, 0), fin, Eigen::RowVector3d(9, 9, 9);
  Faces F(g.F.rows() + c.F.rows() + nf, 3);
  F << g.F, c.F.array() + ng, finF.array() + ng + nc;
  L0Report report;
  const Vertices out = run(V, F, {}, &report);
  ASSERT_TRUE(out.allFinite());
  // Non-manifold edges get no row; the fin's edge (1,2) does (faces 0 and 3, four distinct
  // vertices, one triangle of zero area).
  const Topology t = build_topology(F, static_cast<int>(V.rows()));
  EXPECT_EQ(t.num_nonmanifold_edges, 1);
  int interior = 0;
  for (int e = 0; e < t.num_edges(); ++e) interior += t.edge_valence(e) == 2;
  EXPECT_EQ(report.operator_edges, interior);
  // The unreferenced vertex and fin vertices on no operator edge stay put.
  EXPECT_LT((out.row(V.rows() - 1) - V.row(V.rows() - 1)).norm(), 1e-9);
  EXPECT_LT((out.row(ng + nc + 3) - V.row(ng + nc + 3)).norm(), 1e-9);
  // Each denoised component stays near where it was (no coupling through the fin).
  EXPECT_LT((out.topRows(ng) - V.topRows(ng)).rowwise().norm().maxCoeff(), 0.5);
}

TEST(L0, ScaleInvariantEnergies) {
  const TriMesh m = cube(4);
  const Vertices V = add_noise(m, 0.2, 12);
  L0Report a, b;
  run(V, m.F, {}, &a);
  run(V * 1000.0, m.F, {}, &b);
  EXPECT_NEAR(a.mean_dihedral_angle, b.mean_dihedral_angle, 1e-12);
  EXPECT_NEAR(a.initial_l0_energy, b.initial_l0_energy, 1e-9 * a.initial_l0_energy);
  EXPECT_NEAR(a.rounds.back().l0_energy, b.rounds.back().l0_energy,
              1e-6 * a.rounds.back().l0_energy);
}

TEST(L0, TopologyMismatchThrows) {
  const TriMesh m = cube(2);
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  const Vertices fewer = m.V.topRows(m.V.rows() - 1);
  EXPECT_THROW(l0_denoise(fewer, m.F, t, {}), InvalidParameterError);
}

// Published noisy/clean pair (noise as in docs/methods/noise.md). The paper's lambda (the default) is
// weak at this noise level (0.3 l̄): it removes little. Ten times it (the public
// implementation's choice) removes most of the noise.
TEST(L0, FandiskPair) {
  const std::filesystem::path dir =
      std::filesystem::path(MESHDENOISE_DATA_DIR) / "pairs" / "fandisk-0.3";
  if (!std::filesystem::exists(dir / "noisy.obj")) GTEST_SKIP() << dir << " is absent";
  const TriMesh noisy = read_mesh((dir / "noisy.obj").string());
  const TriMesh clean = read_mesh((dir / "clean.obj").string());
  ASSERT_EQ(noisy.F, clean.F);
  const double before = normal_error(noisy.V, clean.V, clean.F).msae;
  const double paper = normal_error(run(noisy.V, noisy.F), clean.V, clean.F).msae;
  L0Options public_lambda;
  public_lambda.lambda = 0.2;
  const double strong = normal_error(run(noisy.V, noisy.F, public_lambda), clean.V, clean.F).msae;
  EXPECT_NEAR(before, 0.302, 0.002);
  EXPECT_LT(paper, 0.9 * before) << "paper lambda: " << before << " -> " << paper;
  EXPECT_LT(strong, before / 20) << "lambda 0.2: " << before << " -> " << strong;
}

TEST(L0, AnUnreferencedVertexFarAwayChangesNothing) {
  // The centroid, and with it |b| and the CG's stopping point, are the referenced vertices':
  // one unreferenced vertex at 1e20 had moved the rest by 29% of the bounding box diagonal.
  const TriMesh m = cube(4);
  const Vertices V = add_noise(m, 0.2, 4);
  const Vertices plain = run(V, m.F);
  const double lbar = mean_edge_length(V, m.F);
  for (const double x : {1e3, 1e8, 1e20}) {
    Vertices W(V.rows() + 1, 3);
    W << V, Eigen::RowVector3d(x, 0, 0);
    const Vertices out = run(W, m.F);
    EXPECT_EQ(out.row(V.rows()), W.row(V.rows())) << x;  // exactly where it was
    // The same up to round-off (the sums' order differs), where it had moved by 0.17 l at 1e8.
    EXPECT_LT((out.topRows(V.rows()) - plain).rowwise().norm().maxCoeff(), 1e-6 * lbar) << x;
  }
}
