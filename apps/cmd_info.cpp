// meshdenoise info IN: what is in a mesh file, what the reader and topology found in it, and
// the estimated noise level and feature score (meshdenoise/estimate.h).
#include <iostream>
#include <memory>
#include <optional>
#include <variant>

#include "cli_common.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/inspect.h"
#include "meshdenoise/io.h"
#include "meshdenoise/parts.h"
#include "meshdenoise/select_options.h"

namespace meshdenoise::cli {

namespace {

struct InfoArgs {
  std::string input;
  bool json = false;
};

}  // namespace

Command register_info(CLI::App& parent) {
  auto a = std::make_shared<InfoArgs>();
  CLI::App* sub = parent.add_subcommand(
      "info", "Print counts, topology defects (boundary, non-manifold and inconsistently oriented "
              "edges, components, degenerate faces), sizes and the attributes (colours, normals, "
              "texture coordinates, groups, polygons, other PLY data) of a mesh file, and "
              "estimate its noise level (standard deviation along the normals in mean edge "
              "lengths, the unit of `noise --level`) and feature score (share of edges that stay "
              "sharp).");
  sub->add_option("input", a->input, "Mesh file (.obj, .off, .ply, .stl)")->required();
  sub->add_flag("--json", a->json, "Print one JSON object on stdout");

  sub->footer("Example: meshdenoise info mesh.ply --json");
  auto run = [a]() -> int {
    ReadReport report;
    MeshData data = read_mesh_data(a->input, &report);
    const std::vector<AttributeInfo> attributes = describe_attributes(data);
    const MeshReport r = inspect_mesh(TriMeshRef(data.V, data.F));
    const std::optional<MeshEstimate>& est = r.estimate;
    const int F = r.faces;

    if (a->json) {
      JsonObject j;
      j.add("file", a->input).add("format", report.format).add("binary", report.binary);
      for (const MeshReportField& f : kMeshReportFields)
        std::visit([&](auto member) { j.add(f.key, r.*member); }, f.member);
      j.add("polygons_read", report.polygons_read).add("non_triangles", report.non_triangles)
          .add("welded_vertices", report.welded_vertices);
      add_estimate_fields(j, est ? &*est : nullptr);
      JsonObject attrs;
      for (const AttributeInfo& at : attributes) {
        JsonObject one;
        one.add("type", at.type).add("count", static_cast<std::uint64_t>(at.count));
        attrs.add(at.name, one);
      }
      j.add("attributes", attrs);
      JsonObject notes;
      for (std::size_t i = 0; i < report.notes.size(); ++i)
        notes.add(std::to_string(i), report.notes[i]);
      j.add("notes", notes);
      print_json(j);
    } else {
      std::cout << a->input << ": " << report.format << (report.binary ? " (binary)" : "") << "\n"
                << "  vertices                " << r.vertices << "\n"
                << "  faces                   " << F << " (" << report.polygons_read
                << " polygons read, " << report.non_triangles << " non-triangles triangulated)\n"
                << "  edges                   " << r.edges << "\n"
                << "  components              " << r.components
                << (r.component_scale_spread > kScalePartSpread
                        ? " (their mean edge lengths up to " + fmt(r.component_scale_spread, 3) +
                              "x apart: noise level and parameters are per mesh, so preset auto "
                              "denoises such parts one by one)"
                        : std::string())
                << "\n"
                << "  boundary edges          " << r.boundary_edges << "\n"
                << "  non-manifold edges      " << r.nonmanifold_edges << "\n"
                << "  inconsistent edges      " << r.inconsistent_edges << "\n"
                << "  non-orientable comps    " << r.non_orientable_components << "\n"
                << "  degenerate faces        " << r.degenerate_faces << "\n"
                << "  thin faces              " << r.thin_faces
                << (F > 0 && SelectOptions{}.tries_first_order(static_cast<double>(r.thin_faces) / F)
                        ? " (" + fmt(100.0 * r.thin_faces / F, 3) +
                              " %: ASO's second-order operator fails on such faces; below noise " +
                              fmt(SelectOptions{}.method_min_noise, 3) +
                              " auto also tries its first-order one)"
                        : std::string())
                << "\n"
                << "  folded faces            " << r.folded_faces
                << (r.folded_faces > 0 ? " (turned over their neighbours: --unfold repairs them)" : "")
                << "\n"
                << "  unreferenced vertices   " << r.unreferenced_vertices << "\n"
                << "  far vertices            " << r.far_vertices
                << (r.far_vertices > 0 ? " (every edge over " + fmt(kFarVertexRatio) +
                                             "x the median: spikes; the estimate below and "
                                             "denoise leave out the faces that use them)"
                                       : std::string())
                << "\n";
      if (report.format == "stl")
        std::cout << "  welded vertices         " << report.welded_vertices << "\n";
      std::cout << "  mean edge length        " << fmt(r.mean_edge_length, 6) << "\n"
                << "  bbox diagonal           " << fmt(r.bbox_diagonal, 6) << "\n";
      if (est)
        std::cout << "  noise level             " << fmt(est->noise_level, 3)
                  << " (std along normals / mean edge length)\n"
                  << "  fine detail             " << fmt(100 * est->detail_share, 3)
                  << " % of the fit residual's variance (detail ratio "
                  << fmt(est->detail_ratio, 3) << "; 1 for noise alone)\n"
                  << "  tangential noise        " << fmt(est->tangential_share, 2)
                  << " (0: along the normals, 1: random directions)\n"
                  << "  feature score           " << fmt(est->feature_score, 3)
                  << " (share of edges that stay sharp)\n"
                  << "  estimated on            "
                  << (est->faces_measured < F ? std::to_string(est->faces_measured) +
                                                    " faces of patches spread over the mesh"
                                              : std::string("every face"))
                  << std::endl;
      else
        std::cout << "  noise level             n/a (too few vertices with a neighbourhood to fit)"
                  << std::endl;
      if (attributes.empty()) {
        std::cout << "  attributes              none (positions and faces only)\n";
      } else {
        std::cout << "  attributes\n";
        for (const AttributeInfo& at : attributes)
          std::cout << "    " << at.name << ": " << at.type << ", " << at.count << "\n";
      }
      for (const std::string& n : report.notes) std::cout << "  not kept: " << n << "\n";
      std::cout << std::flush;
    }
    return 0;
  };
  return {sub, run};
}

}  // namespace meshdenoise::cli
