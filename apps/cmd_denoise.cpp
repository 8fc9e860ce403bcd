// meshdenoise denoise IN -o OUT [--method ...] [options]: one call of meshdenoise::denoise().
// The method options come from the library's parameter tables (cli_parameters.h); options that
// do not apply to the chosen method are a usage error rather than silently ignored; explicit
// options override the preset. The default preset, auto, chooses the parameters from the mesh
// (choose_options), after reading it, and may switch ASO for RHM or bnf-global unless pinned by
// --method or a method option; the arguments are checked before that.
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "cli_parameters.h"
#include "meshdenoise/choose_options.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"
#include "meshdenoise/parts.h"

namespace meshdenoise::cli {

namespace {

struct State {
  std::string input, output;
  MethodArguments method;
  bool json = false, quiet = false, binary = false, keep_normals = false, strip = false;
};

JsonObject unfold_json(const UnfoldReport& r) {
  JsonObject j;
  j.add("folded_faces", r.folded_before).add("folded_faces_left", r.folded_after)
      .add("moved_vertices", r.moved_vertices).add("rounds", r.rounds);
  return j;
}

}  // namespace

Command register_denoise(CLI::App& parent) {
  auto st = std::make_shared<State>();
  CLI::App* sub = parent.add_subcommand(
      "denoise",
      "Denoise a mesh. Default: ASO with preset auto (parameters chosen from the mesh's "
      "estimated noise level and feature score; with no --method and no method option, auto "
      "may run RHM (flat-faced parts at moderate and high noise) or bnf-global (smooth shapes "
      "at low noise) instead where it does better, and --json's method says so). Options that do "
      "not apply to the chosen method are an error; explicit options override the preset.");
  sub->add_option("input", st->input, "Noisy input mesh (.obj, .off, .ply, .stl)")->required();
  sub->add_option("-o,--output", st->output, "Denoised output mesh; format by extension")
      ->required();
  sub->add_flag("--json", st->json, "Print one JSON object with results and parameters on stdout");
  sub->add_flag("-q,--quiet", st->quiet, "No summary, no progress display");
  sub->add_flag("--binary", st->binary, "Write binary PLY/STL instead of ascii");
  sub->add_flag("--keep-normals", st->keep_normals,
                "Write the input's stored normals unchanged (default: recomputed from the result, "
                "area-weighted)");
  sub->add_flag("--strip", st->strip,
                "Write the bare triangle mesh: positions and triangles only, no attributes or "
                "polygons");
  st->method.add_to(sub, /*with_auto=*/true);
  sub->footer(
      "Examples:\n"
      "  meshdenoise denoise noisy.obj -o clean.obj\n"
      "  meshdenoise denoise noisy.obj -o clean.obj --method l0 --json\n"
      "  meshdenoise denoise scan.ply -o out.ply --preset smooth --alpha 6\n"
      "  meshdenoise denoise noisy.off -o out.off --method bnf-local --sigma-s 0.3 --json\n"
      "Everything in the file but the positions is written through unchanged (colours, texture\n"
      "coordinates, groups, materials, polygons, unknown PLY data); what the output format cannot\n"
      "hold is named on stderr.\n"
      "alpha, sigma and the penalty are at unit mean edge length (scale and resolution\n"
      "independent); --json reports alpha_bbox, the paper's convention (unit bbox diagonal).");

  auto run = [st]() -> int {
    const State& a = *st;
    MethodOptions options = a.method.build();  // checks the arguments before any I/O
    const std::string preset = a.method.preset();
    check_output_extension(a.output);

    ReadReport report;
    MeshData data = read_mesh_data(a.input, &report);
    print_warnings(a.input, report.notes);
    const TriMesh mesh{std::move(data.V), std::move(data.F)};
    std::optional<AutoChoice> choice;  // the first (largest) part's where auto split the mesh
    std::vector<MeshPart> parts;       // under auto, parts of one scale each (parts.h)
    std::vector<AutoChoice> choices;   // one per part
    std::vector<MethodOptions> part_options;
    std::vector<TriMesh> part_meshes;  // where there are several
    double seconds_auto = 0;
    if (a.method.is_auto()) {
      const auto t0 = std::chrono::steady_clock::now();
      SelectOptions select;  // the library's default: auto may switch method where another wins
      if (a.method.method_pinned()) select.methods = SelectMethods::Aso;
      parts = scale_parts(mesh);
      if (parts.size() > 1)
        for (const MeshPart& part : parts) part_meshes.push_back(part_mesh(mesh, part));
      for (size_t i = 0; i < parts.size(); ++i) {
        const TriMeshRef ref = parts.size() > 1 ? TriMeshRef(part_meshes[i]) : TriMeshRef(mesh);
        choices.push_back(choose_options(ref.V, ref.F, a.method.method(), select));
        part_options.push_back(a.method.build(choices.back().options));
      }
      seconds_auto = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      choice = choices.front();
      options = part_options.front();
    }
    // Of the first part where auto split the mesh (alpha_bbox is in that part's diagonal).
    const TriMeshRef first = parts.size() > 1 ? TriMeshRef(part_meshes.front()) : TriMeshRef(mesh);
    const MainParameters p = main_parameters(options, first.V, first.F);
    DenoiseResult result;
    std::vector<PartResult> part_results;
    {
      ProgressDisplay progress(!a.quiet && !a.json);
      result = parts.size() > 1
                   ? denoise_parts(mesh, parts, part_options, progress.callback(), &part_results)
                   : denoise(mesh, options, progress.callback());
    }
    if (result.far_vertices > 0 && !a.json)  // --json has far_vertices and held_out_faces
      print_warnings(a.input, {std::to_string(result.far_vertices) + " far vertices (every edge over " +
                               fmt(kFarVertexRatio) + "x the median edge length: spikes); their " +
                               std::to_string(result.held_out_faces) +
                               " faces were held out and left as they were"});
    WriteOptions wo;
    wo.binary = a.binary;
    const SignalsHeld held;  // Ctrl-C from here on takes effect once the file is complete
    if (a.strip) {
      write_mesh(a.output, TriMesh{result.V, mesh.F}, wo);
    } else {
      data.V = result.V;
      data.F = mesh.F;
      if (!a.keep_normals) recompute_normals(data);
      std::vector<std::string> dropped;
      write_mesh_data(a.output, data, wo, &dropped);
      print_dropped(a.output, dropped);
    }

    if (a.json) {
      JsonObject j;
      j.add("method", std::string(method_name(options)));
      if (!preset.empty()) j.add("preset", preset); else j.add_null("preset");
      j.add("input", a.input).add("output", a.output)
          .add("vertices", static_cast<int>(mesh.V.rows())).add("faces", static_cast<int>(mesh.F.rows()))
          .add("seconds", result.seconds).add("seconds_normals", result.seconds_normals)
          .add("seconds_vertices", result.seconds_vertices).add("iterations", result.iterations)
          .add("residual", result.residual).add("alpha", p.alpha).add("sigma", p.sigma)
          .add("penalty", p.penalty).add("alpha_bbox", p.alpha_bbox)
          .add("parameters", method_parameters_json(options));
      for (const DenoiseCountField& c : kDenoiseCountFields) j.add(c.key, result.*c.member);
      // Per-stage wall seconds and counts (StageProfile's names: "normals/solve", ...).
      JsonObject stages, counts;
      for (const auto& [name, seconds] : result.profile.seconds) stages.add(name, seconds);
      for (const auto& [name, n] : result.profile.counts) counts.add(name, static_cast<double>(n));
      j.add("stage_seconds", stages).add("stage_counts", counts);
      const UnfoldMode unfold = unfold_options(options).mode;
      if (unfold == UnfoldMode::Both) j.add("unfold_input", unfold_json(result.unfold_input));
      else j.add_null("unfold_input");
      if (unfold != UnfoldMode::Off) j.add("unfold_output", unfold_json(result.unfold_output));
      else j.add_null("unfold_output");
      if (choice) {
        JsonObject e;
        add_estimate_fields(e, &choice->estimate);
        if (choice->estimate.samples > 0) j.add("estimate", e);
        else j.add_null("estimate");  // too small to measure: auto used the defaults
        j.add("auto_reason", choice->reason).add("seconds_auto", seconds_auto);
      } else {
        j.add_null("estimate").add_null("auto_reason").add_null("seconds_auto");
      }
      if (parts.size() > 1) {
        std::vector<JsonObject> items;
        for (size_t i = 0; i < parts.size(); ++i) {
          const PartResult& pr = part_results[i];
          JsonObject part, e;
          add_estimate_fields(e, &choices[i].estimate);
          part.add("faces", pr.faces).add("vertices", pr.vertices)
              .add("method", std::string(method_name(pr.options)))
              .add("parameters", method_parameters_json(pr.options))
              .add("iterations", pr.result.iterations).add("seconds", pr.result.seconds);
          if (choices[i].estimate.samples > 0) part.add("estimate", e);
          else part.add_null("estimate");
          part.add("auto_reason", choices[i].reason);
          items.push_back(part);
        }
        j.add("parts", items);
      } else {
        j.add_null("parts");
      }
      print_json(j);
    } else if (!a.quiet) {
      std::cout << "denoised " << a.input << " -> " << a.output << " with "
                << method_name(options) << (preset.empty() ? "" : " (preset " + preset + ")") << "\n";
      if (parts.size() > 1) {
        std::cout << "  " << parts.size() << " parts of mean edge lengths more than "
                  << fmt(kScalePartSpread) << "x apart, each denoised with its own auto choice; "
                     "the first (largest) one's is printed below\n";
        for (size_t i = 0; i < parts.size(); ++i)
          std::cout << "  part " << i + 1 << ": " << part_results[i].faces << " faces, "
                    << method_name(part_options[i]) << ", " << part_results[i].result.iterations
                    << " iterations\n";
      }
      if (choice) std::cout << "  auto: " << choice->reason << "\n";
      if (p.alpha) {
        std::cout << "  alpha " << fmt(*p.alpha) << " (paper convention, unit bbox diagonal: "
                  << fmt(*p.alpha_bbox) << ")";
        if (p.sigma) std::cout << ", sigma " << fmt(*p.sigma);
        if (p.penalty) std::cout << ", penalty " << fmt(*p.penalty);
        std::cout << "\n";
      }
      std::cout << "  " << mesh.V.rows() << " vertices, " << mesh.F.rows() << " faces; "
                << result.iterations << " iterations, residual " << fmt(result.residual) << "\n"
                << "  time " << fmt(result.seconds, 3) << " s (normals "
                << fmt(result.seconds_normals, 3) << " s, vertices "
                << fmt(result.seconds_vertices, 3) << " s), without I/O\n";
      if (result.boundary_edges > 0 || result.nonmanifold_edges > 0 || result.components > 1 ||
          result.degenerate_faces > 0 || result.unreferenced_vertices > 0)
        std::cout << "  input: " << result.components << " components, " << result.boundary_edges
                  << " boundary edges, " << result.nonmanifold_edges << " non-manifold edges, "
                  << result.degenerate_faces << " degenerate faces, "
                  << result.unreferenced_vertices << " unreferenced vertices (all handled)\n";
      if (result.far_vertices > 0)
        std::cout << "  " << result.far_vertices << " far vertices: their " << result.held_out_faces
                  << " faces held out, left as they were\n";
      if (result.reoriented_faces > 0 || result.non_orientable_components > 0)
        std::cout << "  " << result.reoriented_faces
                  << " faces processed with reversed winding for consistent orientation; "
                  << result.non_orientable_components << " non-orientable components\n";
      for (const auto& [what, r] : {std::pair{"input", &result.unfold_input},
                                    std::pair{"result", &result.unfold_output}})
        if (r->folded_before > 0)
          std::cout << "  " << r->folded_before << " folded faces in the " << what << ", "
                    << r->folded_after << " left after moving " << r->moved_vertices
                    << " vertices tangentially (unfold)\n";
      std::cout << std::flush;
    }
    return 0;
  };
  return {sub, run};
}

}  // namespace meshdenoise::cli
