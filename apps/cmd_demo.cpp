// meshdenoise demo: the whole pipeline on a generated CAD-like part. Noise 0.3 x mean edge length
// along the vertex normals (seed 1), ASO with preset cad, errors before and after, and the files.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "meshdenoise/aso.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"

namespace meshdenoise::cli {

namespace {

constexpr double kNoiseLevel = 0.3;
constexpr std::uint64_t kSeed = 1;
constexpr const char* kPreset = "cad";
constexpr const char* kShapeName = "cad_part";

struct DemoArgs {
  std::string output = "meshdenoise-demo.obj";
  int resolution = 40;  // cad_part's default: 11558 faces
  bool json = false, quiet = false;
};

// OUT with a suffix before the extension: demo.obj -> demo-noisy.obj.
std::string sibling(const std::string& path, const std::string& suffix) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

struct Errors {
  NormalError normal;
  VertexError vertex;
};

std::string row(const std::string& label, const std::string& before, const std::string& after) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "  %-22s %12s %12s\n", label.c_str(), before.c_str(), after.c_str());
  return buf;
}

Errors errors(const TriMesh& mesh, const TriMesh& clean) {
  return {normal_error(mesh.V, clean.V, clean.F), vertex_error(mesh, clean)};
}

}  // namespace

Command register_demo(CLI::App& parent) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* sub = parent.add_subcommand(
      "demo",
      "Generate a CAD-like part, add Gaussian noise of 0.3 x mean edge length along the vertex "
      "normals (seed 1), denoise it with ASO (preset cad) and print the errors before and after. "
      "Writes OUT (the result), OUT-noisy and OUT-clean beside it.");
  sub->add_option("-o,--output", a->output, "Denoised result; the noisy input and the clean "
                                            "shape are written beside it");
  sub->add_option("--resolution", a->resolution,
                  "Segments per box edge of the generated part (shapes.h cad_part), in [4, 1000]; "
                  "about 7.2 x resolution^2 faces");
  sub->add_flag("--json", a->json, "Print one JSON object on stdout");
  sub->add_flag("-q,--quiet", a->quiet, "No summary, no progress display");

  sub->footer("Example: meshdenoise demo -o /tmp/demo.obj --resolution 20");
  auto run = [a]() -> int {
    check_output_extension(a->output);
    const std::string noisy_path = sibling(a->output, "-noisy");
    const std::string clean_path = sibling(a->output, "-clean");

    TriMesh clean;
    validate_as_usage([&] { clean = cad_part(a->resolution); });
    NoiseOptions noise;
    noise.level = kNoiseLevel;
    noise.direction = NoiseDirection::Normal;
    noise.seed = kSeed;
    const TriMesh noisy{add_noise(clean.V, clean.F, noise), clean.F};

    const MethodOptions options = AsoOptions::preset(kPreset);
    DenoiseResult result;
    {
      ProgressDisplay progress(!a->quiet && !a->json);
      result = denoise(noisy, options, progress.callback());
    }
    const TriMesh denoised{result.V, clean.F};
    const Errors before = errors(noisy, clean), after = errors(denoised, clean);

    {
      const SignalsHeld held;  // Ctrl-C takes effect once the files are complete
      write_mesh(clean_path, clean);
      write_mesh(noisy_path, noisy);
      write_mesh(a->output, denoised);
    }

    const MainParameters p = main_parameters(options, noisy.V, noisy.F);
    if (a->json) {
      JsonObject j;
      j.add("shape", kShapeName).add("resolution", a->resolution)
          .add("vertices", static_cast<int>(clean.V.rows()))
          .add("faces", static_cast<int>(clean.F.rows())).add("noise_level", kNoiseLevel)
          .add("noise_direction", "normal").add("seed", kSeed).add("method", "aso")
          .add("preset", kPreset).add("alpha", p.alpha).add("sigma", p.sigma)
          .add("penalty", p.penalty).add("alpha_bbox", p.alpha_bbox)
          .add("iterations", result.iterations).add("residual", result.residual)
          .add("seconds", result.seconds).add("seconds_normals", result.seconds_normals)
          .add("seconds_vertices", result.seconds_vertices)
          .add("msae_before", before.normal.msae).add("msae_after", after.normal.msae)
          .add("mean_angle_deg_before", before.normal.mean_angle_deg)
          .add("mean_angle_deg_after", after.normal.mean_angle_deg)
          .add("flipped_before", before.normal.flipped).add("flipped_after", after.normal.flipped)
          .add("ev2_bbox_before", before.vertex.ev2_bbox).add("ev2_bbox_after", after.vertex.ev2_bbox)
          .add("clean", clean_path).add("noisy", noisy_path).add("output", a->output);
      print_json(j);
    } else if (!a->quiet) {
      std::cout << "meshdenoise demo: generated " << kShapeName << " (" << clean.V.rows()
                << " vertices, " << clean.F.rows() << " faces)\n"
                << "  noise: Gaussian, level " << fmt(kNoiseLevel)
                << " x mean edge length, along vertex normals, seed " << kSeed << "\n"
                << "  denoised with ASO, preset " << kPreset << ": alpha " << fmt(*p.alpha)
                << " (unit bbox diagonal: " << fmt(*p.alpha_bbox) << "), sigma " << fmt(*p.sigma)
                << ", penalty " << fmt(*p.penalty) << "; " << result.iterations
                << " iterations\n"
                << row("", "noisy", "denoised")
                << row("MSAE (rad^2)", fmt(before.normal.msae, 4), fmt(after.normal.msae, 4))
                << row("mean angle (degrees)", fmt(before.normal.mean_angle_deg, 4),
                       fmt(after.normal.mean_angle_deg, 4))
                << row("flipped faces", std::to_string(before.normal.flipped),
                       std::to_string(after.normal.flipped))
                << row("E_v,2 / bbox diagonal", fmt(before.vertex.ev2_bbox, 4),
                       fmt(after.vertex.ev2_bbox, 4))
                << "  time " << fmt(result.seconds, 3) << " s (normals "
                << fmt(result.seconds_normals, 3) << " s, vertices "
                << fmt(result.seconds_vertices, 3) << " s), without I/O\n"
                << "  wrote " << noisy_path << " (noisy input), " << a->output << " (result), "
                << clean_path << " (clean)\n"
                << "  try: meshdenoise eval " << a->output << " --reference " << clean_path
                << std::endl;
    }
    return 0;
  };
  return {sub, run};
}

}  // namespace meshdenoise::cli
