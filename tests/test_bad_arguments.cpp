// Public functions given arrays that do not fit together throw the library's errors, not crash.
#include <gtest/gtest.h>

#include <cmath>

#include "meshdenoise/aso.h"
#include "meshdenoise/bilateral.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/l0.h"
#include "meshdenoise/rhm.h"
#include "meshdenoise/vertex_update.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise/neighborhoods.h"
#include "meshdenoise/operators.h"
#include "meshdenoise/parts.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"

using namespace meshdenoise;

TEST(BadArguments, FaceIndicesOutOfRangeThrowNamingTheFace) {
  const TriMesh m = icosphere(1);
  for (const int bad : {-1, static_cast<int>(m.V.rows()), 1 << 30}) {
    Faces F = m.F;
    F(7, 1) = bad;
    const std::string message = "face 7 references vertex " + std::to_string(bad);
    auto expect = [&](auto&& call, const char* what) {
      try {
        call();
        ADD_FAILURE() << what << " did not throw for index " << bad;
      } catch (const InvalidMeshError& e) {
        EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << what << ": " << e.what();
      }
    };
    expect([&] { face_normals(m.V, F); }, "face_normals");
    expect([&] { face_areas(m.V, F); }, "face_areas");
    expect([&] { face_centroids(m.V, F); }, "face_centroids");
    expect([&] { vertex_normals(m.V, F); }, "vertex_normals");
    expect([&] { mean_edge_length(m.V, F); }, "mean_edge_length");
    expect([&] { bounding_box_diagonal(m.V, F); }, "bounding_box_diagonal");
    expect([&] { count_degenerate_faces(m.V, F); }, "count_degenerate_faces");
    expect([&] { count_thin_faces(m.V, F); }, "count_thin_faces");
    expect([&] { count_far_vertices(m.V, F); }, "count_far_vertices");
    expect([&] { validate_mesh(TriMeshRef{m.V, F}); }, "validate_mesh");
  }
  // No vertices at all.
  EXPECT_THROW(face_normals(Vertices(0, 3), m.F), InvalidMeshError);
  EXPECT_THROW(mean_edge_length(Vertices(0, 3), m.F), InvalidMeshError);
}

TEST(BadArguments, ATopologyOfAnotherMeshIsRefused) {
  const TriMesh a = icosphere(1), b = icosphere(2);
  const Topology tb = build_topology(b.F, static_cast<int>(b.V.rows()));
  Faces F = a.F;
  EXPECT_THROW(orient_consistently(a.V, F, tb), InvalidParameterError);
  EXPECT_THROW(mean_centroid_distance(a.V, a.F, tb), InvalidParameterError);
  EXPECT_THROW(face_vertex_rings(a.F, tb), InvalidParameterError);
  EXPECT_THROW(FaceOperator(RegularizerOperator::SecondOrder, a.V, a.F, tb), InvalidParameterError);
  const Topology ta = build_topology(a.F, static_cast<int>(a.V.rows()));
  FaceOperator op(RegularizerOperator::SecondOrder, a.V, a.F, ta);
  EXPECT_THROW(op.set_weights(Eigen::VectorXd::Ones(3)), InvalidParameterError);
  op.set_weights(Eigen::VectorXd::Ones(ta.num_edges()));  // the right length is taken
  EXPECT_THROW(edge_weights(ta, Vectors::Zero(3, 3), 0.5), InvalidParameterError);
  EXPECT_THROW(edge_weights(ta, face_normals(a.V, a.F), 0.0), InvalidParameterError);
  EXPECT_EQ(edge_weights(ta, face_normals(a.V, a.F), INFINITY).size(), ta.num_edges());
}

TEST(BadArguments, PartIdsOutsideTheMeshAreRefused) {
  const TriMesh m = icosphere(1);
  MeshPart p{{0, 1}, {0, 1, 2, 3}};
  p.vertices.push_back(static_cast<int>(m.V.rows()) + 5);
  EXPECT_THROW(part_mesh(m, p), InvalidParameterError);
  MeshPart q{{0, static_cast<int>(m.F.rows())}, {}};
  EXPECT_THROW(part_mesh(m, q), InvalidParameterError);
  EXPECT_THROW(denoise_parts(m, {q}, {method_defaults("aso")}), InvalidParameterError);
}

TEST(BadArguments, StageFunctionsRefuseNonFiniteCoordinatesAndUpdateVerticesNonUnitTargets) {
  const TriMesh m = icosphere(2);
  const Topology t = build_topology(m.F, static_cast<int>(m.V.rows()));
  Vertices bad = m.V;
  bad(5, 2) = std::nan("");
  const Vectors N = face_normals(m.V, m.F);
  EXPECT_THROW(aso_filter_normals(bad, m.F, t, AsoOptions{}), InvalidMeshError);
  EXPECT_THROW(bnf_local_filter_normals(bad, m.F, t, BnfLocalOptions{}), InvalidMeshError);
  EXPECT_THROW(bnf_global_filter_normals(bad, m.F, t, BnfGlobalOptions{}), InvalidMeshError);
  EXPECT_THROW(l0_denoise(bad, m.F, t, L0Options{}), InvalidMeshError);
  EXPECT_THROW(rhm_denoise(bad, m.F, t, RhmOptions{}), InvalidMeshError);
  EXPECT_THROW(update_vertices(bad, m.F, t, N, VertexUpdateOptions{}), InvalidMeshError);
  // Targets: unit or zero. x1000 had given an all-NaN result, x2 had moved a clean mesh.
  for (const double s : {2.0, 1000.0, 0.5}) {
    Vectors T = N;
    T.row(3) *= s;
    EXPECT_THROW(update_vertices(m.V, m.F, t, T, VertexUpdateOptions{}), InvalidParameterError) << s;
  }
  Vectors T = N;
  T.row(3).setZero();  // no target for that face
  T.row(4) *= 1 + 1e-6;  // unit within round-off of a float32 normal
  EXPECT_NO_THROW(update_vertices(m.V, m.F, t, T, VertexUpdateOptions{}));
}
