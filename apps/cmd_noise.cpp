// meshdenoise noise IN -o OUT --level K [--direction normal|random] [--impulsive FRACTION]
// [--seed S]: seeded synthetic noise (docs/methods/noise.md), reproducible on every machine.
#include <iostream>
#include <map>
#include <memory>

#include "cli_common.h"
#include "meshdenoise/io.h"
#include "meshdenoise/noise.h"

namespace meshdenoise::cli {

namespace {

struct NoiseArgs {
  std::string input, output;
  double level = NoiseOptions{}.level;
  std::string direction = "normal";
  double fraction = NoiseOptions{}.fraction;
  std::uint64_t seed = NoiseOptions{}.seed;
  bool json = false, quiet = false, binary = false;
};

}  // namespace

Command register_noise(CLI::App& parent) {
  auto a = std::make_shared<NoiseArgs>();
  CLI::App* sub = parent.add_subcommand(
      "noise",
      "Add seeded zero-mean Gaussian noise of standard deviation K x mean edge length, along the "
      "vertex normals or random directions, to all vertices or a random fraction (impulsive).");
  sub->add_option("input", a->input, "Clean input mesh (.obj, .off, .ply, .stl)")->required();
  sub->add_option("-o,--output", a->output, "Noisy output mesh; format by extension")->required();
  sub->add_option("--level", a->level,
                  "K: standard deviation in units of the mean edge length (paper: 0.2 to 0.9)")
      ->required()->default_str("");
  sub->add_option("--direction", a->direction,
                  "normal: along the area-weighted vertex normal; random: uniformly random "
                  "unit direction")
      ->check(CLI::IsMember({"normal", "random"}));
  sub->add_option("--impulsive", a->fraction,
                  "Fraction in (0, 1] of vertices displaced, chosen at random (1 = all: Gaussian "
                  "noise)");
  sub->add_option("--seed", a->seed, "Seed of the generator (same seed, same noise everywhere)")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            // CLI11 would wrap "-1" around to 2^64 - 1.
            return value.find('-') != std::string::npos ? "must be a non-negative integer" : "";
          },
          ""));
  sub->add_flag("--json", a->json, "Print one JSON object on stdout");
  sub->add_flag("-q,--quiet", a->quiet, "No summary");
  sub->add_flag("--binary", a->binary, "Write binary PLY/STL instead of ascii");

  sub->footer("Example: meshdenoise noise clean.obj -o noisy.obj --level 0.3 --seed 2");
  auto run = [a]() -> int {
    NoiseOptions options;
    options.level = a->level;
    options.direction = a->direction == "random" ? NoiseDirection::Random : NoiseDirection::Normal;
    options.fraction = a->fraction;
    options.seed = a->seed;
    validate_as_usage([&] { options.validate(); });
    check_output_extension(a->output);

    ReadReport report;
    MeshData data = read_mesh_data(a->input, &report);
    print_warnings(a->input, report.notes);
    const TriMesh mesh{data.V, data.F};
    const double edge = mean_edge_length(mesh.V, mesh.F);
    // Only the positions change: attributes and polygons go through, stored normals recomputed.
    data.V = add_noise(mesh.V, mesh.F, options);
    recompute_normals(data);
    WriteOptions wo;
    wo.binary = a->binary;
    std::vector<std::string> dropped;
    {
      const SignalsHeld held;  // Ctrl-C takes effect once the file is complete
      write_mesh_data(a->output, data, wo, &dropped);
    }
    print_dropped(a->output, dropped);

    if (a->json) {
      JsonObject j;
      j.add("input", a->input).add("output", a->output).add("level", options.level)
          .add("direction", a->direction).add("fraction", options.fraction)
          .add("seed", options.seed).add("mean_edge_length", edge)
          .add("standard_deviation", options.level * edge)
          .add("vertices", static_cast<int>(mesh.V.rows()))
          .add("faces", static_cast<int>(mesh.F.rows()));
      print_json(j);
    } else if (!a->quiet) {
      std::cout << "noise level " << fmt(options.level) << " x mean edge length (standard deviation "
                << fmt(options.level * edge) << ") along "
                << (options.direction == NoiseDirection::Normal ? "vertex normals" : "random directions")
                << ", " << (options.fraction < 1 ? fmt(options.fraction * 100) + "% of" : "all")
                << " vertices, seed " << options.seed << "\n"
                << "  " << a->input << " -> " << a->output << " (" << mesh.V.rows()
                << " vertices, " << mesh.F.rows() << " faces)" << std::endl;
    }
    return 0;
  };
  return {sub, run};
}

}  // namespace meshdenoise::cli
