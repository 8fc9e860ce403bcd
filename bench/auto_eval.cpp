// Held-out evaluation of the auto preset (docs/results/auto/): MSAE (rad^2) of a method with
// auto parameters (choose_options), with fixed settings (presets, a tuning grid) on the shared
// noisy pairs and on seeded noise added to clean meshes. None of these meshes is in the auto
// corpus (bench/auto_corpus). One CSV line per (input, setting) on stdout.
//   auto_eval DATA_DIR --inputs SPEC,... [--method aso] [--select NAME=VALUE]... --setting "TEXT"...
// SPEC: as bench_support::load_input (pair:NAME-LEVEL, noise:MESH:LEVEL:SEED, ...).
// TEXT: "auto", "auto name=v ...", "rule" (the fitted rule without the trial on patches,
// select_aso_options), "preset=cad", "preset=smooth", or "name=v name=v" on top of the method's defaults; "name*=f" multiplies a real parameter of the
// setting so far (e.g. "auto alpha*=1.25": a neighbour of the auto choice); "name?*=f" does so
// only if the method run has the parameter.
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshdenoise/choose_options.h"
#include "bench_support.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"

using namespace meshdenoise;
using bench_support::split;

namespace {

int run(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: auto_eval DATA_DIR --inputs SPEC,... --setting TEXT...\n");
    return 2;
  }
  const std::string data = argv[1];
  std::string method = "aso";
  std::vector<std::string> specs, settings;
  SelectOptions select;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--inputs") specs = split(v, ',');
    else if (k == "--method") method = v;
    else if (k == "--setting") settings.push_back(v);
    else if (k == "--select") {  // name=value of SelectOptions (the trial's knobs), e.g. select-rhm-margin=1.25
      const auto eq = v.find('=');
      bool found = false;
      for (const auto& p : SelectOptions::parameters())
        if (p.info.name == v.substr(0, eq)) {
          p.set(select, parse_parameter_value(p.info, v.substr(eq + 1), "select"));
          found = true;
        }
      if (!found) {
        std::fprintf(stderr, "unknown select option %s\n", v.c_str());
        return 2;
      }
    }
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  std::printf("mesh,input,level,seed,faces,noise_level,feature_score,method,setting,chosen,msae,"
              "flipped,seconds,msae_input,fraction\n");
  for (const auto& spec : specs) {
    const bench_support::Input in = bench_support::load_input(data, spec);
    // The trial on patches only when a setting starts from it (the estimate always: it is printed).
    bool needs_trial = false;
    for (const auto& text : settings) needs_trial |= text.rfind("auto", 0) == 0;
    const AutoChoice auto_choice = needs_trial ? choose_options(in.noisy.V, in.noisy.F, method, select)
                                               : choose_options(estimate(in.noisy.V, in.noisy.F), method);
    const double msae_input = normal_error(in.noisy.V, in.clean.V, in.clean.F).msae;
    for (const auto& text : settings) {
      auto words = split(text, ' ');
      MethodOptions o = method_defaults(method);
      if (!words.empty() && words[0] == "auto") {
        o = auto_choice.options;
        words.erase(words.begin());
      } else if (!words.empty() && words[0] == "rule") {  // the rule alone, no trial on patches
        o = choose_options(auto_choice.estimate, method).options;
        words.erase(words.begin());
      }
      for (const auto& kv : words) {
        const auto eq = kv.find('=');
        if (kv.substr(0, eq) == "preset") {
          o = method_defaults(method, kv.substr(eq + 1));
        } else if (eq > 0 && kv[eq - 1] == '*') {  // name*=f: scales the value chosen so far
          // name?*=f: the same, skipped when the method run has no such parameter (a neighbour
          // of the auto choice whatever method auto picked: "alpha?*=f radius?*=f").
          const bool optional = eq > 1 && kv[eq - 2] == '?';
          const std::string name = kv.substr(0, eq - (optional ? 2 : 1));
          if (optional && !find_parameter(method_info(method_name(o)), name)) continue;
          const double v = std::get<double>(get_parameter(o, name));
          set_parameter(o, name, v * std::stod(kv.substr(eq + 1)));
        } else {
          set_parameter_text(o, kv.substr(0, eq), kv.substr(eq + 1));
        }
      }
      // The main parameters actually used, for the report.
      std::string chosen;
      // (auto may have switched method: the method run is o's.)
      const std::string ran(method_name(o));
      for (const char* p : {"alpha", "sigma", "lambda", "sigma-s", "radius", "iterations"})
        if (find_parameter(method_info(ran), p)) {
          const ParameterValue v = get_parameter(o, p);
          if (const double* d = std::get_if<double>(&v)) {
            char buf[48];
            std::snprintf(buf, sizeof buf, "%s%s=%.4g", chosen.empty() ? "" : " ", p, *d);
            chosen += buf;
          }
        }
      if (find_parameter(method_info(ran), "norm")) {  // ASO's norm where it is not the paper's
        const std::string norm = std::get<std::string>(get_parameter(o, "norm"));
        if (norm != "l1") chosen += " norm=" + norm;
      }
      const DenoiseResult r = denoise(in.noisy, o);
      const NormalError err = normal_error(r.V, in.clean.V, in.clean.F);
      std::printf("%s,%s,%g,%d,%d,%.5f,%.5f,%s,%s,%s,%.6g,%d,%.3f,%.6g,%g\n", in.mesh.c_str(),
                  in.kind.c_str(), in.level, in.seed, static_cast<int>(in.clean.F.rows()),
                  auto_choice.estimate.noise_level, auto_choice.estimate.feature_score,
                  ran.c_str(), text.c_str(), chosen.c_str(), err.msae, err.flipped, r.seconds,
                  msae_input, in.fraction);
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return meshdenoise::bench_support::guarded_main("auto_eval", run, argc, argv);
}
