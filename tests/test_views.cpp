// The read-only views (VerticesRef, FacesRef, TriMeshRef in meshdenoise/mesh.h): row-major and
// strided memory is read in place, and every function gives the bits it gives on the owning
// column-major arrays.
#include <gtest/gtest.h>

#include <vector>

#include "meshdenoise/denoise.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/shapes.h"
#include "test_support.h"

namespace meshdenoise {
namespace {

using RowVertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowFaces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

using Free = Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>;

bool same_bits(const Vertices& a, const Vertices& b) {
  return a.rows() == b.rows() && (a.array() == b.array()).all();
}

// Row-major memory (numpy's C order) as the column-major view the library takes: no copy.
VerticesRef view(const RowVertices& m) {
  return Eigen::Map<const Vertices, 0, Free>(m.data(), m.rows(), 3, Free(1, 3));
}
FacesRef view(const RowFaces& m) {
  return Eigen::Map<const Faces, 0, Free>(m.data(), m.rows(), 3, Free(1, 3));
}

TEST(Views, BindRowMajorAndStridedMemoryWithoutACopy) {
  const TriMesh m = cube(2);
  const RowVertices rows = m.V;
  const VerticesRef a = view(rows);
  EXPECT_EQ(a.data(), rows.data());  // viewed, not copied into the Ref's temporary
  EXPECT_EQ(a.innerStride(), 3);
  EXPECT_TRUE((a.array() == m.V.array()).all());
  // Every other column of a #V x 6 row-major buffer.
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> wide(m.V.rows(), 6);
  for (int j = 0; j < 3; ++j) wide.col(2 * j) = m.V.col(j);
  const VerticesRef b = Eigen::Map<const Vertices, 0, Free>(wide.data(), m.V.rows(), 3, Free(2, 6));
  EXPECT_EQ(b.data(), wide.data());
  EXPECT_TRUE((b.array() == m.V.array()).all());
  const RowFaces frows = m.F;
  const TriMeshRef both{a, view(frows)};
  EXPECT_EQ(both.V.data(), rows.data());
  EXPECT_EQ(both.F.data(), frows.data());
  const TriMeshRef owned(m);
  EXPECT_EQ(owned.V.data(), m.V.data());
  EXPECT_EQ(owned.F.data(), m.F.data());
  // An Eigen RowMajor type is not a match for Eigen::Ref: it binds to a temporary copy.
  const VerticesRef copied(rows);
  EXPECT_NE(copied.data(), rows.data());
}

TEST(Views, EveryMethodGivesTheSameBitsOnARowMajorView) {
  const TriMesh noisy = test::with_noise(cad_part(6), 3, 0.3);
  const RowVertices V = noisy.V;
  const RowFaces F = noisy.F;
  for (const MethodInfo& info : methods()) {
    const MethodOptions options = method_defaults(info.name);
    const DenoiseResult owned = denoise(noisy, options);
    const DenoiseResult viewed = denoise(TriMeshRef{view(V), view(F)}, options);
    EXPECT_TRUE(same_bits(owned.V, viewed.V)) << info.name;
    EXPECT_EQ(owned.iterations, viewed.iterations) << info.name;
    EXPECT_EQ(owned.residual, viewed.residual) << info.name;
  }
}

TEST(Views, MetricsAndEstimateGiveTheSameBitsOnARowMajorView) {
  const TriMesh clean = cad_part(6);
  const TriMesh noisy = test::with_noise(clean, 4, 0.3);
  const RowVertices V = noisy.V, C = clean.V;
  const RowFaces F = noisy.F;
  EXPECT_EQ(normal_error(noisy.V, clean.V, clean.F).msae, normal_error(view(V), view(C), view(F)).msae);
  EXPECT_EQ(vertex_error(noisy, clean).ev2,
            vertex_error(TriMeshRef{view(V), view(F)}, TriMeshRef{view(C), view(F)}).ev2);
  EXPECT_EQ(mean_edge_length(noisy.V, noisy.F), mean_edge_length(view(V), view(F)));
  EXPECT_EQ(estimate(noisy.V, noisy.F).noise_level, estimate(view(V), view(F)).noise_level);
  EXPECT_TRUE(same_bits(add_noise(noisy.V, noisy.F, {}), add_noise(view(V), view(F), {})));
}

}  // namespace
}  // namespace meshdenoise
