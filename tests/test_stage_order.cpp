// The stage functions and denoise() compute on the same internal (locality) order: called one by
// one on a mesh whose faces and vertices are shuffled, they give denoise()'s results bit for bit,
// in the caller's order, also when faces need reorienting.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "meshdenoise/aso.h"
#include "meshdenoise/bilateral.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/l0.h"
#include "meshdenoise/rhm.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/vertex_update.h"
#include "test_support.h"

using namespace meshdenoise;

namespace {

// A noisy icosphere with faces and vertices in a seeded random order (far from the internal one).
TriMesh shuffled_sphere(bool flip_some) {
  TriMesh out = test::shuffled(test::with_noise(icosphere(3), 7), 11);
  if (flip_some)
    for (Eigen::Index f = 0; f < out.F.rows(); f += 5) std::swap(out.F(f, 1), out.F(f, 2));
  return out;
}

template <class Options, class Filter>
void expect_stages_equal_denoise(const TriMesh& m, const Options& o, Filter filter) {
  const DenoiseResult whole = denoise(m, o);
  Faces F = m.F;
  const int nv = static_cast<int>(m.V.rows());
  orient_consistently(m.V, F, build_topology(F, nv));
  const Topology topo = build_topology(F, nv);
  const NormalFilterResult n = filter(m.V, F, topo, o);
  Vectors normals = n.normals;  // denoise() reports them in the caller's winding
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (F(f, 1) != m.F(f, 1)) normals.row(f) *= -1.0;
  EXPECT_TRUE(normals == whole.normals);
  EXPECT_EQ(n.iterations, whole.iterations);
  EXPECT_EQ(n.residual, whole.residual);
  const PositionResult v = update_vertices(m.V, F, topo, n.normals, o.vertex);
  EXPECT_TRUE(v.V == whole.V);
}

}  // namespace

TEST(StageOrder, NormalFiltersAndVertexUpdateEqualDenoise) {
  for (bool flip : {false, true}) {
    const TriMesh m = shuffled_sphere(flip);
    expect_stages_equal_denoise(m, AsoOptions::preset("cad"),
                                [](const Vertices& V, const Faces& F, const Topology& t,
                                   const AsoOptions& o) { return aso_filter_normals(V, F, t, o); });
    expect_stages_equal_denoise(m, BnfGlobalOptions{},
                                [](const Vertices& V, const Faces& F, const Topology& t,
                                   const BnfGlobalOptions& o) {
                                  return bnf_global_filter_normals(V, F, t, o);
                                });
  }
}

TEST(StageOrder, PositionMethodsEqualDenoise) {
  const TriMesh m = shuffled_sphere(false);
  const Topology topo = build_topology(m.F, static_cast<int>(m.V.rows()));
  EXPECT_TRUE(rhm_denoise(m.V, m.F, topo, RhmOptions{}).V == denoise(m, RhmOptions{}).V);
  EXPECT_TRUE(l0_denoise(m.V, m.F, topo, L0Options{}).V == denoise(m, L0Options{}).V);
}
