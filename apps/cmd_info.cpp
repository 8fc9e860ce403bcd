// meshdenoise info IN: what is in a mesh file, what the reader and topology found in it, and
// the estimated noise level and feature score (meshdenoise/estimate.h).
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/io.h"
#include "meshdenoise/select_options.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/unfold.h"

namespace meshdenoise::cli {

namespace {

// From this spread of the components' mean edge lengths on, info says what it costs (measured:
// two spheres 100x apart, the larger one 18x worse than alone; docs/methods/auto.md, Limits).
constexpr double kScaleSpreadNote = 4;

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
    const TriMesh mesh{std::move(data.V), std::move(data.F)};
    const Topology topo = build_topology(mesh.F, static_cast<int>(mesh.V.rows()));
    Faces oriented = mesh.F;  // only to learn whether a consistent orientation exists
    const OrientationReport orient = orient_consistently(mesh.V, oriented, topo);
    const int degenerate = count_degenerate_faces(mesh.V, mesh.F);
    const int thin = count_thin_faces(mesh.V, mesh.F);
    // In the consistent winding, as denoise() judges them.
    const int folded = count_folded_faces(mesh.V, oriented, topo);
    const double edge = mean_edge_length(mesh.V, mesh.F);
    const double diagonal = bounding_box_diagonal(mesh.V, mesh.F);
    const double spread = component_scale_spread(mesh.V, topo, kScaleSpreadMinFaces);
    const int V = static_cast<int>(mesh.V.rows()), F = static_cast<int>(mesh.F.rows());
    // A mesh too small to fit (or with a zero mean edge length) has no estimate: null, not a
    // failure of the whole report.
    std::optional<MeshEstimate> est;
    try {
      est = estimate(mesh.V, mesh.F);
    } catch (const InvalidMeshError&) {
    }

    if (a->json) {
      JsonObject j;
      j.add("file", a->input).add("format", report.format).add("binary", report.binary)
          .add("vertices", V).add("faces", F).add("edges", topo.num_edges())
          .add("boundary_edges", topo.num_boundary_edges)
          .add("nonmanifold_edges", topo.num_nonmanifold_edges)
          .add("inconsistent_edges", topo.num_inconsistent_edges)
          .add("components", topo.num_components)
          .add("component_scale_spread", spread)
          .add("non_orientable_components", orient.non_orientable_components)
          .add("degenerate_faces", degenerate).add("thin_faces", thin)
          .add("folded_faces", folded)
          .add("unreferenced_vertices", topo.num_unreferenced_vertices)
          .add("polygons_read", report.polygons_read).add("non_triangles", report.non_triangles)
          .add("welded_vertices", report.welded_vertices).add("mean_edge_length", edge)
          .add("bbox_diagonal", diagonal);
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
                << "  vertices                " << V << "\n"
                << "  faces                   " << F << " (" << report.polygons_read
                << " polygons read, " << report.non_triangles << " non-triangles triangulated)\n"
                << "  edges                   " << topo.num_edges() << "\n"
                << "  components              " << topo.num_components
                << (spread > kScaleSpreadNote
                        ? " (their mean edge lengths up to " + fmt(spread, 3) +
                              "x apart: noise level and parameters are per mesh, so such parts "
                              "are better denoised one by one)"
                        : std::string())
                << "\n"
                << "  boundary edges          " << topo.num_boundary_edges << "\n"
                << "  non-manifold edges      " << topo.num_nonmanifold_edges << "\n"
                << "  inconsistent edges      " << topo.num_inconsistent_edges << "\n"
                << "  non-orientable comps    " << orient.non_orientable_components << "\n"
                << "  degenerate faces        " << degenerate << "\n"
                << "  thin faces              " << thin
                << (F > 0 && SelectOptions{}.tries_first_order(static_cast<double>(thin) / F)
                        ? " (" + fmt(100.0 * thin / F, 3) +
                              " %: ASO's second-order operator fails on such faces; below noise " +
                              fmt(SelectOptions{}.method_min_noise, 3) +
                              " auto also tries its first-order one)"
                        : std::string())
                << "\n"
                << "  folded faces            " << folded
                << (folded > 0 ? " (turned over their neighbours: --unfold repairs them)" : "")
                << "\n"
                << "  unreferenced vertices   " << topo.num_unreferenced_vertices << "\n";
      if (report.format == "stl")
        std::cout << "  welded vertices         " << report.welded_vertices << "\n";
      std::cout << "  mean edge length        " << fmt(edge, 6) << "\n"
                << "  bbox diagonal           " << fmt(diagonal, 6) << "\n";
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
