// Fold repair on hand-built meshes: which faces count as folded, what moves and what stays, and
// what it does inside denoise() on random-direction noise.
#include <gtest/gtest.h>

#include <limits>

#include "meshdenoise/aso.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/unfold.h"
#include "test_support.h"

using namespace meshdenoise;
using namespace meshdenoise::test;

namespace {

// plane_grid(6): vertex (3, 3), index 24, pushed by 1.5 grid spacings along x, across its
// neighbour (4, 3): the faces of its fan beyond that neighbour turn over.
TriMesh folded_grid() {
  TriMesh m = plane_grid(6);
  m.V(24, 0) += 1.5 / 6;
  return m;
}

// An icosphere with random-direction noise: it folds faces (tangential moves).
TriMesh random_noisy_sphere(int subdivisions, double level) {
  const TriMesh clean = icosphere(subdivisions);
  NoiseOptions n;
  n.level = level;
  n.direction = NoiseDirection::Random;
  return {add_noise(clean.V, clean.F, n), clean.F};
}

double signed_area_z(const TriMesh& m, int f) {
  const Eigen::RowVector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
  return (b - a).cross(c - a).z();
}

}  // namespace

TEST(Unfold, FoldedFacesAreTheTurnedOverOnesOfAPlanarFan) {
  const TriMesh m = folded_grid();
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  const std::vector<char> folded = folded_faces(m.V, m.F, t);
  int count = 0;
  // A planar fan's summed cross products are twice its outline's area: +z at every vertex, so a
  // face is folded exactly when its own area is negative.
  for (int f = 0; f < m.F.rows(); ++f) {
    EXPECT_EQ(folded[f] != 0, signed_area_z(m, f) < 0) << f;
    count += folded[f];
  }
  EXPECT_GT(count, 0);
  EXPECT_EQ(count_folded_faces(m.V, m.F, t), count);
}

TEST(Unfold, MovesTheFoldsCornersInTheirPlaneUntilNoneIsLeft) {
  TriMesh m = folded_grid();
  const TriMesh before = m;
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  const UnfoldReport r = unfold(m.V, m.F, t);
  EXPECT_GT(r.folded_before, 0);
  EXPECT_EQ(r.folded_after, 0);
  ASSERT_EQ(r.rounds, 1);  // one round unfolds this fan, so what moved is known exactly
  EXPECT_GT(r.moved_vertices, 0);
  for (int f = 0; f < m.F.rows(); ++f) EXPECT_GT(signed_area_z(m, f), 0) << f;
  std::vector<char> corner(m.V.rows(), 0);
  for (int f = 0; f < before.F.rows(); ++f)
    if (signed_area_z(before, f) < 0)
      for (int k = 0; k < 3; ++k) corner[before.F(f, k)] = 1;
  for (int i = 0; i < m.V.rows(); ++i) {
    EXPECT_EQ(m.V(i, 2), 0.0) << i;  // tangential: the plane's normal is exactly +z
    const bool on_boundary = i % 7 == 0 || i % 7 == 6 || i < 7 || i >= 42;
    if (on_boundary || !corner[i])
      EXPECT_EQ(m.V.row(i), before.V.row(i)) << i;  // pinned, or never a corner of a fold
  }
  // The pushed vertex went to its ring's centroid: its grid point, the ring being unmoved then.
  EXPECT_NEAR(m.V(24, 0), plane_grid(6).V(24, 0), 1e-15);
  EXPECT_NEAR(m.V(24, 1), plane_grid(6).V(24, 1), 1e-15);
}

TEST(Unfold, LeavesAMeshWithoutFoldsBitForBit) {
  const TriMesh clean = cad_part(12);
  TriMesh m = with_noise(clean, 5, 0.1);
  const Vertices before = m.V;
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  ASSERT_EQ(folded_faces(m.V, m.F, t), std::vector<char>(m.F.rows(), 0));
  const UnfoldReport r = unfold(m.V, m.F, t);
  EXPECT_EQ(r.folded_before, 0);
  EXPECT_EQ(r.moved_vertices, 0);
  EXPECT_TRUE((m.V.array() == before.array()).all());
}

TEST(Unfold, DenoiseRepairsWhatRandomDirectionNoiseFoldsAndReportsIt) {
  const TriMesh clean = icosphere(4);
  const TriMesh noisy = random_noisy_sphere(4, 0.4);
  AsoOptions off = AsoOptions::preset("cad");
  AsoOptions output = off, both = off;
  output.unfold.mode = UnfoldMode::Output;
  both.unfold.mode = UnfoldMode::Both;
  const DenoiseResult a = denoise(noisy, off), b = denoise(noisy, output), c = denoise(noisy, both);
  EXPECT_EQ(a.unfold_output.folded_before, 0);  // off: not even counted
  EXPECT_EQ(b.unfold_input.folded_before, 0);
  EXPECT_GT(c.unfold_input.folded_before, 0);
  const Topology t = build_topology(clean.F, static_cast<int>(clean.V.rows()));
  const int left = count_folded_faces(a.V, clean.F, t);
  ASSERT_GT(left, 0) << "the method alone leaves folds: the case tests nothing otherwise";
  EXPECT_EQ(b.unfold_output.folded_before, left);
  EXPECT_LT(b.unfold_output.folded_after, left / 4 + 1);
  const double e_off = normal_error(a.V, clean.V, clean.F).msae;
  const double e_out = normal_error(b.V, clean.V, clean.F).msae;
  const double e_both = normal_error(c.V, clean.V, clean.F).msae;
  EXPECT_LT(e_out, 0.8 * e_off) << e_off;
  EXPECT_LT(e_both, 0.8 * e_off) << e_off;
}

TEST(Unfold, SameBitsOnOneAndTwoThreads) {
  TriMesh one = random_noisy_sphere(3, 0.5);
  TriMesh two = one;
  const Topology t = build_topology(one.F, static_cast<int>(one.V.rows()));
  UnfoldReport r1, r2;
  {
    const ScopedThreads s(1);
    r1 = unfold(one.V, one.F, t);
  }
  {
    const ScopedThreads s(2);
    r2 = unfold(two.V, two.F, t);
  }
  ASSERT_GT(r1.folded_before, 0);
  EXPECT_EQ(r1.moved_vertices, r2.moved_vertices);
  EXPECT_TRUE((one.V.array() == two.V.array()).all());
}

TEST(Unfold, SameBitsUnderAnyNumbering) {
  TriMesh a = random_noisy_sphere(3, 0.5);
  // b: vertices and faces in reverse order, each face's corners kept in order.
  const int nv = static_cast<int>(a.V.rows()), nf = static_cast<int>(a.F.rows());
  TriMesh b{a.V.colwise().reverse(), a.F.colwise().reverse()};
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) b.F(f, k) = nv - 1 - b.F(f, k);
  const UnfoldReport ra = unfold(a.V, a.F, build_topology(a.F, nv));
  const UnfoldReport rb = unfold(b.V, b.F, build_topology(b.F, nv));
  ASSERT_GT(ra.moved_vertices, 0);
  EXPECT_EQ(ra.moved_vertices, rb.moved_vertices);
  EXPECT_EQ(ra.folded_after, rb.folded_after);
  EXPECT_TRUE((a.V.array() == b.V.colwise().reverse().array()).all());
}

TEST(Unfold, BoundaryVerticesStayWhereTheFoldTouchesTheBorder) {
  // plane_grid(6): vertex (3, 1), index 10, pushed across its neighbour (3, 0) on the border:
  // the faces between them turn over, and the border vertices among their corners stay.
  TriMesh m = plane_grid(6);
  m.V(10, 1) -= 1.4 / 6;
  const TriMesh before = m;
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  std::vector<int> border_corners;
  const std::vector<char> folded = folded_faces(m.V, m.F, t);
  for (int f = 0; f < m.F.rows(); ++f)
    if (folded[f])
      for (int k = 0; k < 3; ++k)
        if (m.F(f, k) < 7) border_corners.push_back(m.F(f, k));
  ASSERT_FALSE(border_corners.empty()) << "the fold must touch the border for this test";
  const UnfoldReport r = unfold(m.V, m.F, t);
  EXPECT_GT(r.moved_vertices, 0);
  for (int i : border_corners) EXPECT_EQ(m.V.row(i), before.V.row(i)) << i;
  EXPECT_NE(m.V.row(10), before.V.row(10));  // the interior corner moved
}

TEST(Unfold, NonFiniteCoordinatesAreAnError) {
  TriMesh m = folded_grid();
  m.V(3, 0) = std::numeric_limits<double>::quiet_NaN();
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  EXPECT_THROW(unfold(m.V, m.F, t), InvalidMeshError);
  EXPECT_THROW(folded_faces(m.V, m.F, t), InvalidMeshError);
}

TEST(Unfold, KeptFoldsStayAndAreNotCounted) {
  TriMesh m = folded_grid();
  const Vertices before = m.V;
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  const std::vector<char> folded = folded_faces(m.V, m.F, t);
  const UnfoldReport r = unfold(m.V, m.F, t, folded);
  EXPECT_EQ(r.folded_before, 0);
  EXPECT_EQ(r.moved_vertices, 0);
  EXPECT_TRUE((m.V.array() == before.array()).all());
  // An empty mask keeps nothing: the plain repair, bit for bit.
  TriMesh a = folded_grid(), b = folded_grid();
  const UnfoldReport ra = unfold(a.V, a.F, t), rb = unfold(b.V, b.F, t, std::vector<char>());
  EXPECT_GT(ra.moved_vertices, 0);
  EXPECT_EQ(ra.moved_vertices, rb.moved_vertices);
  EXPECT_TRUE((a.V.array() == b.V.array()).all());
  EXPECT_THROW(unfold(m.V, m.F, t, std::vector<char>(3, 0)), InvalidParameterError);
}

TEST(Unfold, NewRepairsTheMethodsFoldsAndKeepsTheInputsOwn) {
  // Random-direction noise folds faces of the input; ASO keeps them (the vertex stage cannot
  // turn them back) and folds some others. `new` repairs only the others.
  const TriMesh noisy = random_noisy_sphere(4, 0.4);
  const Topology t = build_topology(noisy.F, static_cast<int>(noisy.V.rows()));
  const std::vector<char> own = folded_faces(noisy.V, noisy.F, t);
  AsoOptions off = AsoOptions::preset("cad"), fresh = off;
  fresh.unfold.mode = UnfoldMode::New;
  const DenoiseResult a = denoise(noisy, off), b = denoise(noisy, fresh);
  const std::vector<char> after_off = folded_faces(a.V, noisy.F, t);
  const std::vector<char> after_new = folded_faces(b.V, noisy.F, t);
  int made = 0, kept = 0;
  for (int f = 0; f < noisy.F.rows(); ++f) {
    made += after_off[f] && !own[f];
    kept += after_off[f] && own[f];
  }
  ASSERT_GT(made, 0) << "the method must fold faces of its own for this test";
  ASSERT_GT(kept, 0) << "the method must keep some of the input's folds for this test";
  EXPECT_EQ(b.unfold_input.folded_before, 0);  // the input is not repaired
  EXPECT_EQ(b.unfold_output.folded_before, made);
  EXPECT_EQ(b.unfold_output.folded_after, 0);
  for (int f = 0; f < noisy.F.rows(); ++f)
    if (after_new[f]) EXPECT_TRUE(own[f]) << f;  // what is left folded was folded in the input
}
