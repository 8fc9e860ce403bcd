#include "meshdenoise/denoise.h"

#include <type_traits>

#include "meshdenoise/errors.h"
#include "meshdenoise/topology.h"
#include "timer.h"

namespace meshdenoise {
namespace {

// The stage function of each method: one line per method.
NormalFilterResult run_stage(const VerticesRef& V, const FacesRef& F, const Topology& t,
                             const AsoOptions& o, const ProgressCallback& p) {
  return aso_filter_normals(V, F, t, o, p);
}
NormalFilterResult run_stage(const VerticesRef& V, const FacesRef& F, const Topology& t,
                             const TvOptions& o, const ProgressCallback& p) {
  return tv_filter_normals(V, F, t, o, p);
}
NormalFilterResult run_stage(const VerticesRef& V, const FacesRef& F, const Topology& t,
                             const BnfLocalOptions& o, const ProgressCallback& p) {
  return bnf_local_filter_normals(V, F, t, o, p);
}
NormalFilterResult run_stage(const VerticesRef& V, const FacesRef& F, const Topology& t,
                             const BnfGlobalOptions& o, const ProgressCallback& p) {
  return bnf_global_filter_normals(V, F, t, o, p);
}
PositionResult run_stage(const VerticesRef& V, const FacesRef& F, const Topology& t,
                         const L0Options& o, const ProgressCallback& p) {
  return l0_denoise(V, F, t, o, p);
}
PositionResult run_stage(const VerticesRef& V, const FacesRef& F, const Topology& t,
                         const RhmOptions& o, const ProgressCallback& p) {
  return rhm_denoise(V, F, t, o, p);
}

}  // namespace

DenoiseResult denoise(const TriMeshRef& mesh, const MethodOptions& options,
                      const ProgressCallback& progress) {
  validate_mesh(mesh);
  validate(options);
  const detail::Timer total;
  detail::Timer clock;
  DenoiseResult result;

  // Filters need consistent winding; the result keeps the caller's F.
  Faces F = mesh.F;
  const int nv = static_cast<int>(mesh.V.rows());
  Topology topo = build_topology(F, nv);
  result.profile.add_seconds("topology", clock.lap());
  if (topo.num_inconsistent_edges > 0) {
    const OrientationReport report = orient_consistently(mesh.V, F, topo);
    result.reoriented_faces = report.flipped_faces;
    result.non_orientable_components = report.non_orientable_components;
    if (report.flipped_faces > 0) topo = build_topology(F, nv);
    result.profile.add_seconds("orient", clock.lap());
  }

  std::visit(
      [&](const auto& o) {
        const detail::Timer stage;
        auto r = run_stage(mesh.V, F, topo, o, progress);
        result.iterations = r.iterations;
        result.residual = r.residual;
        if constexpr (std::is_base_of_v<PositionResult, decltype(r)>) {
          result.V = std::move(r.V);
          result.seconds_vertices = stage.seconds();
          result.profile.merge(r.profile, "vertices");
        } else {  // a normal filter, then the method's vertex stage
          result.normals = std::move(r.normals);
          result.seconds_normals = stage.seconds();
          result.profile.merge(r.profile, "normals");
          const detail::Timer vertices;
          PositionResult p = update_vertices(mesh.V, F, topo, result.normals, o.vertex, progress);
          result.V = std::move(p.V);
          result.seconds_vertices = vertices.seconds();
          result.profile.merge(p.profile, "vertices");
        }
      },
      options);

  // Express the filtered normals in the caller's winding.
  if (result.reoriented_faces > 0 && result.normals.rows() == F.rows())
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      if (F(f, 1) != mesh.F(f, 1)) result.normals.row(f) *= -1.0;
  result.seconds = total.seconds();
  return result;
}

}  // namespace meshdenoise
