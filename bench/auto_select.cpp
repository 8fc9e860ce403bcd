// Experiments behind the auto preset's selection stage (select_aso_options, docs/methods/auto.md):
// for each input, every candidate's scores (no ground truth) and, with --truth, its MSAE
// (rad^2) on the whole input against the clean mesh (--truth: of the candidates named, or all), and
// SURE (per vertex, in units of the noise variance) of the SURE criterion's contenders. One CSV
// line per (input, candidate).
//   auto_select DATA_DIR --inputs SPEC,... [--patches N] [--patch-faces N] [--stand-in rule|rule-and-smooth|every]
//               [--methods aso|aso-and-rhm]
//               [--truth LABEL,...]
// SPEC: as bench_support::load_input (pair:, noise:, corpus:, subdiv:).
#include <algorithm>
#include <chrono>
#include <cstdio>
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
using bench_support::split;

namespace {

int run(int argc, char** argv) {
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
    else if (k == "--methods") so.methods = *enum_from_name<SelectMethods>(v);
    else if (k == "--truth") truth = split(v, ',');
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  std::printf("input,faces,noise_level,feature_score,candidate,method,p1,p2,renoise_msae,"
              "correlation,score,chosen,msae,select_seconds,patch_faces,renoise_by_stand_in,"
              "estimate_seconds,method_score,aso_chosen,sure\n");
  for (const auto& spec : specs) {
    const bench_support::Input in = bench_support::load_input(data, spec);
    const auto t0 = std::chrono::steady_clock::now();
    const MeshEstimate e = estimate(in.noisy.V, in.noisy.F);
    const double estimate_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const AsoOptions rule = std::get<AsoOptions>(choose_options(e, "aso").options);
    const Selection s = select_aso_options(in.noisy.V, in.noisy.F, e, rule, so);
    for (const SelectCandidate& c : s.candidates) {
      double msae = -1;
      const bool all = truth.size() == 1 && truth[0] == "all";
      if (all || std::find(truth.begin(), truth.end(), c.label) != truth.end())
        msae = normal_error(denoise(in.noisy, c.options).V, in.clean.V, in.clean.F).msae;
      // The two main parameters: alpha, sigma (aso); sigma-s, radius (rhm); lambda, sigma-s.
      double p1 = 0, p2 = 0;
      if (const auto* a = std::get_if<AsoOptions>(&c.options)) p1 = a->alpha, p2 = a->sigma;
      if (const auto* r = std::get_if<RhmOptions>(&c.options)) p1 = r->sigma_s, p2 = r->radius;
      if (const auto* b = std::get_if<BnfGlobalOptions>(&c.options)) p1 = b->lambda, p2 = b->sigma_s;
      std::string by;  // "label=msae;..." over the stand-ins
      for (size_t k = 0; k < c.renoise.size(); ++k)  // stage 1: ASO's five and bnf-global
        by += (k ? ";" : "") + s.candidates[static_cast<size_t>(s.stand_ins[k])].label + "=" +
              std::to_string(c.renoise[k]);
      std::printf("%s,%d,%.5f,%.5f,%s,%s,%.4g,%.4g,%.6g,%.5f,%.6g,%d,%.6g,%.2f,%d,%s,%.2f,%.6g,%d,%s\n",
                  spec.c_str(),
                  static_cast<int>(in.noisy.F.rows()), e.noise_level, e.feature_score,
                  c.label.c_str(), std::string(method_name(c.options)).c_str(), p1, p2,
                  c.renoise_msae,
                  c.correlation, c.score, &c == &s.candidates[static_cast<size_t>(s.chosen)],
                  msae, s.seconds, s.faces, by.c_str(), estimate_seconds, c.method_score,
                  &c == &s.candidates[static_cast<size_t>(s.aso_chosen)],
                  c.sure_contender ? std::to_string(c.sure).c_str() : "");
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return meshdenoise::bench_support::guarded_main("auto_select", run, argc, argv);
}
