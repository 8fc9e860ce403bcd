#include "meshdenoise/denoise.h"

#include <type_traits>

#include "meshdenoise/errors.h"
#include "meshdenoise/parts.h"
#include "meshdenoise/topology.h"
#include "reorder.h"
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


// What the input held, from its topology (DenoiseResult's counts but orientation and spikes).
void count_input(const VerticesRef& V, const FacesRef& F, const Topology& topo, DenoiseResult& r) {
  r.boundary_edges = topo.num_boundary_edges;
  r.nonmanifold_edges = topo.num_nonmanifold_edges;
  r.components = topo.num_components;
  r.unreferenced_vertices = topo.num_unreferenced_vertices;
  r.degenerate_faces = count_degenerate_faces(V, F, topo);
}

// denoise() on a valid mesh with valid options, its far vertices counted by the caller.
DenoiseResult denoise_checked(const TriMeshRef& mesh, const MethodOptions& options,
                              const ProgressCallback& progress, int far_vertices) {
  const detail::Timer total;
  detail::Timer clock;
  DenoiseResult result;

  // The stages run on the mesh renumbered for locality (reorder.h); calling them on it (already
  // in order) is what calling them on the caller's mesh does after its own renumbering.
  const int nv = static_cast<int>(mesh.V.rows());
  detail::MeshOrder order = detail::locality_order(mesh.V, mesh.F);
  Vertices V = detail::reorder_vertices(mesh.V, order);
  Faces F = detail::reorder_faces(mesh.F, order);
  result.profile.add_seconds("reorder", clock.lap());

  // Filters need consistent winding; the result keeps the caller's F.
  Topology topo = build_topology(F, nv);
  count_input(V, F, topo, result);
  result.far_vertices = far_vertices;
  result.profile.add_seconds("topology", clock.lap());
  Faces oriented;  // the caller's faces, consistently wound, when that needed flips
  if (topo.num_inconsistent_edges > 0) {
    // Oriented in the caller's face order, so that what is flipped does not depend on the
    // renumbering; the order is then that of the reoriented faces (it follows the corners).
    oriented = mesh.F;
    const OrientationReport report =
        orient_consistently(mesh.V, oriented, build_topology(oriented, nv));
    result.reoriented_faces = report.flipped_faces;
    result.non_orientable_components = report.non_orientable_components;
    if (report.flipped_faces > 0) {
      order = detail::locality_order(mesh.V, oriented);
      V = detail::reorder_vertices(mesh.V, order);
      F = detail::reorder_faces(oriented, order);
      topo = build_topology(F, nv);
    }
    result.profile.add_seconds("orient", clock.lap());
  }

  const UnfoldMode unfold_mode = unfold_options(options).mode;
  if (unfold_mode == UnfoldMode::Both) {
    result.unfold_input = unfold(V, F, topo);
    if (result.unfold_input.moved_vertices > 0) {
      // The method then runs as if given the repaired mesh: renumbered from its positions
      // (mostly the order it had, and then V, F and the topology stand).
      const Vertices repaired = detail::vertices_to_input_order(V, order);
      const FacesRef caller_F = result.reoriented_faces > 0 ? FacesRef(oriented) : mesh.F;
      detail::MeshOrder again = detail::locality_order(repaired, caller_F);
      if (again.face_order != order.face_order || again.vertex_order != order.vertex_order) {
        order = std::move(again);
        V = detail::reorder_vertices(repaired, order);
        F = detail::reorder_faces(caller_F, order);
        topo = build_topology(F, nv);
      }
    }
    result.profile.add_seconds("unfold", clock.lap());
  }

  std::vector<char> input_folds;  // UnfoldMode::New keeps them
  if (unfold_mode == UnfoldMode::New) {
    input_folds = folded_faces(V, F, topo);
    result.profile.add_seconds("unfold", clock.lap());
  }
  std::visit(
      [&](const auto& o) {
        const detail::Timer stage;
        auto r = run_stage(V, F, topo, o, progress);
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
          PositionResult p = update_vertices(V, F, topo, result.normals, o.vertex, progress);
          result.V = std::move(p.V);
          result.seconds_vertices = vertices.seconds();
          result.profile.merge(p.profile, "vertices");
        }
      },
      options);

  clock.lap();
  if (unfold_mode != UnfoldMode::Off) {
    result.unfold_output = unfold(result.V, F, topo, input_folds);
    result.profile.add_seconds("unfold", clock.lap());
  }
  result.V = detail::vertices_to_input_order(result.V, order);
  if (result.normals.rows() == F.rows()) {
    result.normals = detail::faces_to_input_order(result.normals, order);
    // Express the filtered normals in the caller's winding.
    if (result.reoriented_faces > 0)
      for (Eigen::Index f = 0; f < F.rows(); ++f)
        if (oriented(f, 1) != mesh.F(f, 1)) result.normals.row(f) *= -1.0;
  }
  result.profile.add_seconds("reorder", clock.lap());
  result.seconds = total.seconds();
  return result;
}

}  // namespace

DenoiseResult denoise(const TriMeshRef& mesh, const MethodOptions& options,
                      const ProgressCallback& progress) {
  validate_mesh(mesh);
  check_has_proper_face(mesh);
  validate(options);
  const detail::Timer total;
  FarHoldOut far = hold_out_far_faces(mesh);
  if (far.held_out()) {
    try {
      check_has_proper_face(far.mesh);
    } catch (const InvalidMeshError&) {
      far.mesh = TriMesh{};  // nothing to denoise without the spikes: the whole mesh as it is
    }
  }
  if (!far.held_out()) return denoise_checked(mesh, options, progress, far.far_vertices);
  // Spikes held out: the rest is denoised as a mesh of its own, then put back in place.
  const MeshPart& near = far.near;
  DenoiseResult r = denoise_checked(far.mesh, options, progress, 0);
  Vertices V = mesh.V;
  for (size_t i = 0; i < near.vertices.size(); ++i)
    V.row(near.vertices[i]) = r.V.row(static_cast<Eigen::Index>(i));
  if (r.normals.rows() > 0) {
    Vectors N = face_normals(V, mesh.F);
    for (size_t i = 0; i < near.faces.size(); ++i)
      N.row(near.faces[i]) = r.normals.row(static_cast<Eigen::Index>(i));
    r.normals = std::move(N);
  }
  r.V = std::move(V);
  count_input(mesh.V, mesh.F, build_topology(mesh.F, static_cast<int>(mesh.V.rows())), r);  // the whole input's
  r.far_vertices = far.far_vertices;
  r.held_out_faces = static_cast<int>(mesh.F.rows()) - static_cast<int>(near.faces.size());
  r.seconds = total.seconds();
  return r;
}

}  // namespace meshdenoise
