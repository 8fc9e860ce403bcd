#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/inspect.h"

#include "test_support.h"

using namespace meshdenoise;

namespace {
// A unit square of two faces that traverse their shared edge the same way, an unreferenced
// vertex, and a separate collinear (degenerate) face.
TriMesh defective_mesh() {
  TriMesh m;
  m.V.resize(8, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 5, 5, 5, 3, 0, 0, 4, 0, 0, 5, 0, 0;
  m.F.resize(3, 3);
  m.F << 0, 1, 2, 1, 2, 3, 5, 6, 7;
  return m;
}
}  // namespace

TEST(InspectMesh, ExactOnAHandBuiltDefectiveMesh) {
  const MeshReport r = inspect_mesh(defective_mesh());
  EXPECT_EQ(r.vertices, 8);
  EXPECT_EQ(r.faces, 3);
  EXPECT_EQ(r.edges, 8);
  EXPECT_EQ(r.boundary_edges, 7);
  EXPECT_EQ(r.nonmanifold_edges, 0);
  EXPECT_EQ(r.inconsistent_edges, 1);
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.component_scale_spread, 1);  // neither component has kScaleSpreadMinFaces faces
  EXPECT_EQ(r.non_orientable_components, 0);
  EXPECT_EQ(r.degenerate_faces, 1);
  EXPECT_EQ(r.thin_faces, 1);  // the degenerate one; the square's halves have quality 0.87
  EXPECT_EQ(r.unreferenced_vertices, 1);
  EXPECT_EQ(r.far_vertices, 0);
  EXPECT_DOUBLE_EQ(r.mean_edge_length, (8 + std::sqrt(2.0)) / 8);
  EXPECT_DOUBLE_EQ(r.bbox_diagonal, std::sqrt(26.0));  // of the referenced vertices
  EXPECT_FALSE(r.estimate.has_value());                // too small to fit
}

TEST(InspectMesh, EstimateIsTheLibrarysOwn) {
  const TriMesh m = test::with_noise(icosphere(3), 4, 0.3);
  const MeshReport r = inspect_mesh(m);
  ASSERT_TRUE(r.estimate.has_value());
  const MeshEstimate e = estimate(m.V, m.F);
  for (const EstimateField& f : kEstimateFields)
    std::visit([&](auto member) { EXPECT_EQ((*r.estimate).*member, e.*member) << f.key; }, f.member);
  EXPECT_EQ(r.folded_faces, 0);
}

TEST(InspectMesh, KeysAreUniqueAcrossBothTables) {
  std::set<std::string> keys;
  for (const MeshReportField& f : kMeshReportFields) EXPECT_TRUE(keys.insert(std::string(f.key)).second) << f.key;
  for (const EstimateField& f : kEstimateFields) EXPECT_TRUE(keys.insert(std::string(f.key)).second) << f.key;
}

TEST(InspectMesh, InvalidMeshThrows) {
  TriMesh m = defective_mesh();
  m.F(0, 0) = 99;
  EXPECT_THROW(inspect_mesh(m), InvalidMeshError);
}

TEST(InspectMesh, DenoiseReportsTheSameCountsOfItsInput) {
  const TriMesh m = defective_mesh();
  const MeshReport r = inspect_mesh(m);
  const DenoiseResult d = denoise(m, method_defaults("aso"));
  EXPECT_EQ(d.boundary_edges, r.boundary_edges);  // 7
  EXPECT_EQ(d.nonmanifold_edges, r.nonmanifold_edges);
  EXPECT_EQ(d.components, r.components);  // 2
  EXPECT_EQ(d.degenerate_faces, r.degenerate_faces);  // 1
  EXPECT_EQ(d.unreferenced_vertices, r.unreferenced_vertices);  // 1
  EXPECT_EQ(d.reoriented_faces, 1);  // the square's second half
  EXPECT_TRUE(d.V.allFinite());
}

TEST(InspectMesh, FarVerticesAreSpikes) {
  TriMesh m = icosphere(2);
  EXPECT_EQ(count_far_vertices(m.V, m.F), 0);
  m.V.row(5) *= 1e4;  // a stray point joined into the surface
  EXPECT_EQ(count_far_vertices(m.V, m.F), 1);
  EXPECT_EQ(inspect_mesh(m).far_vertices, 1);
  EXPECT_EQ(denoise(m, method_defaults("aso")).far_vertices, 1);
  m.V.row(5) /= 1e4 / 3;  // at radius 3: edges about 10x the median, under kFarVertexRatio
  EXPECT_EQ(count_far_vertices(m.V, m.F), 0);
}
