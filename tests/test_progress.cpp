// The progress callback may throw to cancel (progress.h): the exception leaves denoise() and the
// stage functions unchanged, no further callbacks follow, and later calls give the same results
// as if nothing had happened. The Python module relies on this to cancel from a raising callable.
#include <gtest/gtest.h>

#include <string>

#include "meshdenoise/denoise.h"
#include "meshdenoise/methods.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/vertex_update.h"
#include "test_support.h"

namespace meshdenoise {
namespace {

struct Cancelled {
  std::string stage;
};

TriMesh noisy_cube() { return test::with_noise(cube(5), 3); }

// Throws at the `at`-th call of stage `stage` (any stage if empty); counts every call.
struct Canceller {
  std::string stage;
  int at = 1;
  int calls = 0, matching = 0;
  ProgressCallback callback() {
    return [this](const Progress& p) {
      ++calls;
      if (!stage.empty() && p.stage != stage) return;
      if (++matching == at) throw Cancelled{std::string(p.stage)};
    };
  }
};

TEST(Progress, ThrowingCallbackCancelsEveryMethodAndLeavesNoTrace) {
  const TriMesh mesh = noisy_cube();
  for (const MethodInfo& m : methods()) {
    SCOPED_TRACE(std::string(m.name));
    const MethodOptions options = method_defaults(m.name);
    const DenoiseResult before = denoise(mesh, options);
    for (int at : {1, 2}) {
      Canceller c{"", at};
      try {
        denoise(mesh, options, c.callback());
        FAIL() << "no exception";
      } catch (const Cancelled&) {
      }
      EXPECT_EQ(c.calls, at);  // nothing runs after the throw
    }
    const DenoiseResult after = denoise(mesh, options);
    EXPECT_EQ(after.V, before.V);
    EXPECT_EQ(after.normals, before.normals);
    EXPECT_EQ(after.iterations, before.iterations);
  }
}

TEST(Progress, ThrowingInTheVertexStageCancels) {
  const TriMesh mesh = noisy_cube();
  for (const MethodInfo& m : methods()) {
    const MethodOptions options = method_defaults(m.name);
    bool has_vertex_stage = false;
    denoise(mesh, options, [&](const Progress& p) { has_vertex_stage |= p.stage == "vertices"; });
    if (!has_vertex_stage) continue;
    SCOPED_TRACE(std::string(m.name));
    Canceller c{"vertices", 3};
    try {
      denoise(mesh, options, c.callback());
      FAIL() << "no exception";
    } catch (const Cancelled& e) {
      EXPECT_EQ(e.stage, "vertices");
    }
    EXPECT_EQ(c.matching, 3);
  }
}

TEST(Progress, ThrowingCancelsUpdateVerticesOfBothSchemes) {
  const TriMesh mesh = noisy_cube();
  const Topology topo = build_topology(mesh.F, static_cast<int>(mesh.V.rows()));
  const Vectors targets = face_normals(cube(5).V, mesh.F);
  for (VertexUpdateScheme scheme : {VertexUpdateScheme::Zhang2018, VertexUpdateScheme::Sun2007}) {
    VertexUpdateOptions o;
    o.scheme = scheme;
    const PositionResult before = update_vertices(mesh.V, mesh.F, topo, targets, o);
    Canceller c{"", 2};
    EXPECT_THROW(update_vertices(mesh.V, mesh.F, topo, targets, o, c.callback()), Cancelled);
    EXPECT_EQ(c.calls, 2);
    EXPECT_EQ(update_vertices(mesh.V, mesh.F, topo, targets, o).V, before.V);
  }
}

}  // namespace
}  // namespace meshdenoise
