// Training corpus of the auto preset (docs/methods/auto.md): seeded noise on clean meshes (the
// shared clean meshes and the generated shapes, never the published noisy pairs), the estimate of
// each noisy input, and the MSAE (rad^2) of one method over a grid of its parameters. One CSV
// line per (input, grid point) on stdout; scripts/fit-auto.py fits the rule from it.
//   auto_corpus DATA_DIR --meshes a,b,... [--method aso] [--grid name=v1,v2,...]...
//               [--point "name=v name=v"]... [--levels 0.05,0.2,...] [--random-levels ...]
//               [--impulsive level:fraction,...] [--seeds N]
// Mesh names: a clean mesh's file stem in DATA_DIR/clean, or gen-cube, gen-icosphere,
// gen-cad_part, gen-plane; NAME@N is a connected patch of about N faces of it (grown from the
// middle face in breadth-first order over shared vertices), to keep the corpus small. Grid: the Cartesian product of the --grid lists, plus every --point,
// each on top of the method's defaults.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_support.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"

using namespace meshdenoise;
namespace fs = std::filesystem;
using bench_support::load_corpus_mesh;
using bench_support::split;

namespace {

struct Input {
  double level, fraction;
  NoiseDirection direction;
  std::uint64_t seed;
};

using Setting = std::vector<std::pair<std::string, std::string>>;

}  // namespace

namespace {

int run(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: auto_corpus DATA_DIR --meshes a,b [options]\n");
    return 2;
  }
  const std::string data = argv[1];
  std::string method = "aso";
  std::vector<std::string> meshes;
  std::vector<std::pair<std::string, std::vector<std::string>>> grid;
  std::vector<Setting> points;
  std::vector<double> levels{0.05, 0.1, 0.2, 0.3, 0.45, 0.6, 0.8}, random_levels{0.2, 0.45, 0.8};
  std::vector<std::pair<double, double>> impulsive{{0.4, 0.2}};
  int seeds = 1;
  auto numbers = [](const std::string& s) {
    std::vector<double> v;
    for (const auto& t : split(s, ',')) v.push_back(std::stod(t));
    return v;
  };
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--meshes") meshes = split(v, ',');
    else if (k == "--method") method = v;
    else if (k == "--grid") {
      const auto eq = v.find('=');
      grid.push_back({v.substr(0, eq), split(v.substr(eq + 1), ',')});
    } else if (k == "--point") {
      Setting s;
      for (const auto& kv : split(v, ' ')) {
        const auto eq = kv.find('=');
        s.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
      }
      points.push_back(s);
    } else if (k == "--levels") levels = numbers(v);
    else if (k == "--random-levels") random_levels = v == "none" ? std::vector<double>{} : numbers(v);
    else if (k == "--impulsive") {
      impulsive.clear();
      if (v != "none")
        for (const auto& t : split(v, ',')) {
          const auto c = t.find(':');
          impulsive.push_back({std::stod(t.substr(0, c)), std::stod(t.substr(c + 1))});
        }
    } else if (k == "--seeds") seeds = std::stoi(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  // The grid: Cartesian product, then the extra points.
  std::vector<Setting> settings{{}};
  for (const auto& [name, values] : grid) {
    std::vector<Setting> next;
    for (const auto& s : settings)
      for (const auto& v : values) {
        Setting t = s;
        t.push_back({name, v});
        next.push_back(t);
      }
    settings = next;
  }
  if (grid.empty()) settings.clear();
  settings.insert(settings.end(), points.begin(), points.end());
  if (settings.empty()) settings.push_back({});

  // Inputs: the seed differs per level so that "several seeds" cover the corpus even at --seeds 1.
  std::vector<Input> inputs;
  std::uint64_t seed0 = 1;
  for (int s = 0; s < seeds; ++s) {
    for (double l : levels) inputs.push_back({l, 1.0, NoiseDirection::Normal, seed0++});
    for (double l : random_levels) inputs.push_back({l, 1.0, NoiseDirection::Random, seed0++});
    for (auto [l, f] : impulsive) inputs.push_back({l, f, NoiseDirection::Normal, seed0++});
  }

  std::printf("mesh,faces,level,direction,fraction,seed,noise_level,feature_score,method,setting,"
              "msae,flipped,seconds\n");
  for (const auto& name : meshes) {
    const TriMesh clean = load_corpus_mesh(data, name);
    for (const Input& in : inputs) {
      NoiseOptions no;
      no.level = in.level;
      no.direction = in.direction;
      no.fraction = in.fraction;
      no.seed = in.seed;
      const TriMesh noisy{add_noise(clean.V, clean.F, no), clean.F};
      const MeshEstimate e = estimate(noisy.V, noisy.F);
      for (const Setting& s : settings) {
        MethodOptions o = method_defaults(method);
        std::string text;
        for (const auto& [k, v] : s) {
          set_parameter_text(o, k, v);
          text += (text.empty() ? "" : " ") + k + "=" + v;
        }
        const DenoiseResult r = denoise(noisy, o);
        const NormalError err = normal_error(r.V, clean.V, clean.F);
        std::printf("%s,%d,%g,%s,%g,%llu,%.5f,%.5f,%s,%s,%.6g,%d,%.3f\n", name.c_str(),
                    static_cast<int>(clean.F.rows()), in.level,
                    in.direction == NoiseDirection::Normal ? "normal" : "random", in.fraction,
                    static_cast<unsigned long long>(in.seed), e.noise_level, e.feature_score,
                    method.c_str(), text.c_str(), err.msae, err.flipped, r.seconds);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return meshdenoise::bench_support::guarded_main("auto_corpus", run, argc, argv);
}
