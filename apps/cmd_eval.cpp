// meshdenoise eval RESULT --reference CLEAN: the paper's error metrics (docs/methods/metrics.md).
// MSAE compares face normals face by face, so result and reference must share connectivity.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"

namespace meshdenoise::cli {

namespace {

struct EvalArgs {
  std::string result, reference;
  bool json = false;
};

void check_same_connectivity(const TriMesh& r, const TriMesh& g, const EvalArgs& a) {
  const std::string both = "result '" + a.result + "' and reference '" + a.reference + "'";
  if (r.V.rows() != g.V.rows())
    throw MismatchError(both + " do not share connectivity: " + std::to_string(r.V.rows()) +
                        " vs " + std::to_string(g.V.rows()) + " vertices");
  if (r.F.rows() != g.F.rows())
    throw MismatchError(both + " do not share connectivity: " + std::to_string(r.F.rows()) +
                        " vs " + std::to_string(g.F.rows()) + " faces");
  for (Eigen::Index f = 0; f < r.F.rows(); ++f) {
    if (r.F.row(f) != g.F.row(f))
      throw MismatchError(both + " do not share connectivity: face " + std::to_string(f) +
                          " differs");
  }
}

}  // namespace

Command register_eval(CLI::App& parent) {
  auto a = std::make_shared<EvalArgs>();
  CLI::App* sub = parent.add_subcommand(
      "eval",
      "Compare a denoised mesh with its clean reference (same vertices and faces): MSAE (mean "
      "squared face-normal angle, rad^2), mean angle (degrees), flipped faces, and E_v,2 (mesh "
      "units and relative to the reference's bounding-box diagonal).");
  sub->add_option("result", a->result, "Denoised mesh")->required();
  sub->add_option("-r,--reference", a->reference, "Clean reference mesh with the same faces")
      ->required();
  sub->add_flag("--json", a->json, "Print one JSON object on stdout");

  sub->footer("Example: meshdenoise eval denoised.obj --reference clean.obj --json");
  auto run = [a]() -> int {
    const TriMesh result = read_mesh(a->result);
    const TriMesh reference = read_mesh(a->reference);
    check_same_connectivity(result, reference, *a);
    const NormalError ne = normal_error(result.V, reference.V, reference.F);
    const VertexError ve = vertex_error(result, reference);
    const double diagonal = bounding_box_diagonal(reference.V, reference.F);

    if (a->json) {
      JsonObject j;
      j.add("result", a->result).add("reference", a->reference).add("msae", ne.msae)
          .add("mean_angle_deg", ne.mean_angle_deg).add("flipped", ne.flipped).add("ev2", ve.ev2)
          .add("ev2_bbox", ve.ev2_bbox).add("bbox_diagonal", diagonal)
          .add("vertices", static_cast<int>(result.V.rows()))
          .add("faces", static_cast<int>(result.F.rows()));
      print_json(j);
    } else {
      std::cout << a->result << " against " << a->reference << " (" << result.V.rows()
                << " vertices, " << result.F.rows() << " faces)\n"
                << "  MSAE        " << fmt(ne.msae, 5) << " rad^2 (" << fmt(ne.msae * 1e3, 4)
                << " x 1e-3 rad^2)\n"
                << "  mean angle  " << fmt(ne.mean_angle_deg, 4) << " degrees\n"
                << "  flipped     " << ne.flipped << " faces (normal angle > 90 degrees)\n"
                << "  E_v,2       " << fmt(ve.ev2, 5) << " mesh units; " << fmt(ve.ev2_bbox, 5)
                << " of the bbox diagonal (" << fmt(ve.ev2_bbox * 1e3, 4) << " x 1e-3)"
                << std::endl;
    }
    return 0;
  };
  return {sub, run};
}

}  // namespace meshdenoise::cli
