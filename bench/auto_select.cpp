// Experiments behind the auto preset's selection stage (select_aso_options, docs/methods/auto.md):
// for each input, every candidate's scores (no ground truth) and, with --truth, its MSAE
// (rad^2) on the whole input against the clean mesh (--truth: of the candidates named). One CSV line per (input, candidate).
//   auto_select DATA_DIR --inputs SPEC,... [--patches N] [--patch-faces N] [--stand-in rule|rule-and-smooth|every]
//               [--truth LABEL,...]
// SPEC: pair:NAME-LEVEL, noise:MESH:LEVEL:SEED (as auto_eval), or
// corpus:MESH:LEVEL:normal|random:FRACTION:SEED (MESH as auto_corpus: NAME@N, gen-...), or
// subdiv:MESH:LEVEL:S:SEED (MESH midpoint-subdivided S times first, bench_scaling's recipe).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_support.h"
#include "meshdenoise/choose_options.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/select_options.h"

using namespace meshdenoise;
namespace fs = std::filesystem;
using bench_support::split;

namespace {

struct Input {
  TriMesh clean, noisy;
};

Input load(const std::string& data, const std::string& spec) {
  const auto p = split(spec, ':');
  Input in;
  if (p.at(0) == "pair") {
    const fs::path dir = fs::path(data) / "pairs" / p.at(1);
    in.clean = read_mesh((dir / "clean.obj").string());
    in.noisy = read_mesh((dir / "noisy.obj").string());
    return in;
  }
  NoiseOptions o;
  o.level = std::stod(p.at(2));
  if (p[0] == "noise") {
    in.clean = bench_support::read_clean(data, p.at(1));
    o.seed = std::stoull(p.at(3));
  } else if (p[0] == "subdiv") {  // bench_scaling's recipe: midpoint-subdivided, then noise
    in.clean = bench_support::read_clean(data, p.at(1));
    for (int k = std::stoi(p.at(3)); k > 0; --k) in.clean = subdivide_midpoint(in.clean);
    o.seed = std::stoull(p.at(4));
  } else {
    in.clean = bench_support::load_corpus_mesh(data, p.at(1));
    o.direction = p.at(3) == "random" ? NoiseDirection::Random : NoiseDirection::Normal;
    o.fraction = std::stod(p.at(4));
    o.seed = std::stoull(p.at(5));
  }
  in.noisy = TriMesh{add_noise(in.clean.V, in.clean.F, o), in.clean.F};
  return in;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: auto_select DATA_DIR --inputs SPEC,... [options]\n");
    return 2;
  }
  const std::string data = argv[1];
  std::vector<std::string> specs;
  SelectOptions so;
  std::vector<std::string> truth;  // candidates whose whole-input MSAE is measured
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--inputs") specs = split(v, ',');
    else if (k == "--patches") so.patches = std::stoi(v);
    else if (k == "--patch-faces") so.patch_faces = std::stoi(v);
    else if (k == "--stand-in") so.stand_in = *enum_from_name<SelectStandIn>(v);
    else if (k == "--truth") truth = split(v, ',');
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  std::printf("input,faces,noise_level,feature_score,candidate,alpha,sigma,renoise_msae,"
              "correlation,score,chosen,msae,select_seconds,patch_faces,renoise_by_stand_in,"
              "estimate_seconds\n");
  for (const auto& spec : specs) {
    const Input in = load(data, spec);
    const auto t0 = std::chrono::steady_clock::now();
    const MeshEstimate e = estimate(in.noisy.V, in.noisy.F);
    const double estimate_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const AsoOptions rule = std::get<AsoOptions>(choose_options(e, "aso").options);
    const Selection s = select_aso_options(in.noisy.V, in.noisy.F, e, rule, so);
    for (const SelectCandidate& c : s.candidates) {
      double msae = -1;
      if (std::find(truth.begin(), truth.end(), c.label) != truth.end()) msae = normal_error(denoise(in.noisy, c.options).V, in.clean.V, in.clean.F).msae;
      std::string by;  // "label=msae;..." over the stand-ins
      for (size_t k = 0; k < s.stand_ins.size(); ++k)
        by += (k ? ";" : "") + s.candidates[static_cast<size_t>(s.stand_ins[k])].label + "=" +
              std::to_string(c.renoise[k]);
      std::printf("%s,%d,%.5f,%.5f,%s,%.4g,%.4g,%.6g,%.5f,%.6g,%d,%.6g,%.2f,%d,%s,%.2f\n",
                  spec.c_str(),
                  static_cast<int>(in.noisy.F.rows()), e.noise_level, e.feature_score,
                  c.label.c_str(), c.options.alpha, c.options.sigma, c.renoise_msae,
                  c.correlation, c.score, &c == &s.candidates[static_cast<size_t>(s.chosen)],
                  msae, s.seconds, s.faces, by.c_str(), estimate_seconds);
      std::fflush(stdout);
    }
  }
  return 0;
}
