// Time, CPU time, phases, MSAE and a digest of the result bits of denoise() for chosen methods
// on the shared pairs (docs/results/performance.md, "bnf-global, RHM and L0"). The digest lets a
// refactor be checked for bit-identical results across commits and thread counts.
//   method_timing [--data DIR] [--pairs a,b] [--methods SPEC,...] [--repeat N]
// SPEC is METHOD[:PRESET][:NAME=VALUE...]; without a preset the method's auto choice
// (choose_options, as the CLI's default) is used; PRESET defaults means the method's defaults, as
// in the CLI; NAME=VALUE sets a parameter (e.g. l0:defaults:cg-tolerance=1e-8). Defaults: all pairs, bnf-global,rhm,l0:defaults,l0; repeat 1.
// Prints one markdown row per (pair, spec): fastest wall seconds of denoise() (no I/O, no
// estimate), CPU seconds of that run (all threads), MSAE rad^2 against the clean mesh, digest,
// then the stage's recorded phases.
#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "meshdenoise/choose_options.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/io.h"
#include "meshdenoise/methods.h"
#include "meshdenoise/metrics.h"
#include "bench_support.h"

using namespace meshdenoise;
namespace fs = std::filesystem;

namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// "defaults" is the CLI's name for the method's defaults (the empty preset).
std::string preset_name(const std::string& p) { return p == "defaults" ? std::string() : p; }

}  // namespace

int main(int argc, char** argv) {
  std::string data = MESHDENOISE_DATA_DIR;
  std::vector<std::string> pairs, specs{"bnf-global", "rhm", "l0:defaults", "l0"};
  int repeat = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--data" && has_value) data = argv[++i];
    else if (a == "--pairs" && has_value) pairs = bench_support::split(argv[++i], ',');
    else if (a == "--methods" && has_value) specs = bench_support::split(argv[++i], ',');
    else if (a == "--repeat" && has_value) repeat = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: method_timing [--data DIR] [--pairs a,b] [--methods SPEC,...] "
                           "[--repeat N]\n");
      return 2;
    }
  }
  if (pairs.empty())
    for (const auto& e : fs::directory_iterator(fs::path(data) / "pairs"))
      if (e.is_directory()) pairs.push_back(e.path().filename().string());
  std::sort(pairs.begin(), pairs.end());
  std::printf("| pair | spec | seconds | cpu s | MSAE rad^2 | digest | phases |\n");
  std::printf("|---|---|---:|---:|---:|---|---|\n");
  for (const std::string& pair : pairs) {
    const fs::path dir = fs::path(data) / "pairs" / pair;
    const TriMesh noisy = read_mesh((dir / "noisy.obj").string());
    const TriMesh clean = read_mesh((dir / "clean.obj").string());
    for (const std::string& spec : specs) {
      // METHOD[:PRESET][:name=value...]
      const std::vector<std::string> parts = bench_support::split(spec, ':');
      const std::string& method = parts.at(0);
      const bool preset = parts.size() > 1 && parts[1].find('=') == std::string::npos;
      // Auto keeps the named method (no switch to RHM or bnf-global), as the CLI's --method does.
      SelectOptions pinned;
      pinned.methods = SelectMethods::Aso;
      MethodOptions options = preset ? method_defaults(method, preset_name(parts[1]))
                                     : choose_options(noisy.V, noisy.F, method, pinned).options;
      for (size_t k = preset ? 2 : 1; k < parts.size(); ++k) {
        const auto eq = parts[k].find('=');
        set_parameter_text(options, parts[k].substr(0, eq), parts[k].substr(eq + 1));
      }
      double best = 1e300, best_cpu = 0;
      DenoiseResult r;  // the fastest run's, phases included
      for (int k = 0; k < repeat; ++k) {
        const double c0 = cpu_seconds();
        DenoiseResult run = denoise(noisy, options);
        const double cpu = cpu_seconds() - c0;
        if (run.seconds < best) {
          best = run.seconds;
          best_cpu = cpu;
          r = std::move(run);
        }
      }
      const double msae = normal_error(r.V, clean.V, noisy.F).msae;
      std::string phases;
      for (const auto& [name, s] : r.profile.seconds) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "%s%s %.3f", phases.empty() ? "" : ", ", name.c_str(), s);
        phases += buf;
      }
      for (const auto& [name, n] : r.profile.counts)
        phases += ", " + name + " " + std::to_string(n);
      std::printf("| %s | %s | %.3f | %.3f | %.10g | %016" PRIx64 " | %s |\n", pair.c_str(),
                  spec.c_str(), best, best_cpu, msae, bench_support::digest(r.V), phases.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
