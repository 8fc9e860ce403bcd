// meshdenoise bench MANIFEST: runs a benchmark manifest in-process and writes CSV, JSON, a
// Markdown report and comparison sheets; --quick runs the manifest's CI subset and checks it
// against the recorded tolerances.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "cli_common.h"
#include "meshdenoise/errors.h"
#include "meshdenoise_bench/bench.h"

namespace meshdenoise::cli {

namespace bench = tools::bench;

namespace {

namespace fs = std::filesystem;

struct BenchArgs {
  std::string manifest, output = "bench-results", data, check, write_expected;
  std::vector<std::string> only;
  double tolerance = 0.03;
  int jobs = 1, threads = 1, panel = 300;
  bool quick = false, no_sheets = false, quiet = false, dry_run = false;
};

// --data, else $MESHDENOISE_DATA_DIR, else ../shared/data from the working folder, else the
// shared/ beside the repository holding the manifest (tools/bench/manifests/X ->
// ../../../../shared/data).
std::string resolve_data(const BenchArgs& a) {
  if (!a.data.empty()) {
    if (!fs::is_directory(a.data)) throw UsageError("--data '" + a.data + "': not a folder");
    return a.data;
  }
  if (const char* env = std::getenv("MESHDENOISE_DATA_DIR"); env && fs::is_directory(env)) return env;
  if (fs::is_directory("../shared/data")) return "../shared/data";
  const fs::path beside =
      fs::absolute(a.manifest).parent_path() / ".." / ".." / ".." / ".." / "shared" / "data";
  if (fs::is_directory(beside)) return fs::weakly_canonical(beside).string();
  return "../shared/data";  // meshes from it will fail to load with this path in the message
}

std::string command_line(const BenchArgs& a) {
  std::string s = "meshdenoise bench " + a.manifest + " -o " + a.output;
  if (!a.data.empty()) s += " --data " + a.data;
  if (a.quick) s += " --quick";
  for (const auto& o : a.only) s += " --only " + o;
  s += " --jobs " + std::to_string(a.jobs) + " --threads " + std::to_string(a.threads);
  if (a.no_sheets) s += " --no-sheets";
  if (a.panel != 300) s += " --panel-size " + std::to_string(a.panel);
  if (!a.write_expected.empty()) s += " --write-expected " + a.write_expected + " --tolerance " + fmt(a.tolerance);
  return s;
}

}  // namespace

Command register_bench(CLI::App& parent) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* sub = parent.add_subcommand(
      "bench",
      "Run a benchmark manifest (tools/bench/manifests/*.txt): meshes x noise x seeds x methods, "
      "in-process, and write results.csv, summary.csv, results.json, README.md (Markdown "
      "tables beside the paper's numbers) and comparison sheets (PNG) into the output folder.");
  sub->add_option("manifest", a->manifest, "Manifest file, e.g. tools/bench/manifests/table1.txt")
      ->required();
  sub->add_option("-o,--output", a->output, "Output folder (created)");
  sub->add_option("--data", a->data,
                  "Data folder with clean/ and pairs/ (default: $MESHDENOISE_DATA_DIR, else "
                  "../shared/data, else the shared/data beside the manifest's repository)");
  sub->add_flag("--quick", a->quick,
                "Run only the experiments' quick subsets (no sheets) and check the numbers "
                "against the manifest's tolerance file; exit 1 if one is outside");
  sub->add_option("--check", a->check, "Tolerance file to check against (default: the manifest's "
                                       "'expected' file with --quick; none otherwise)");
  sub->add_option("--write-expected", a->write_expected,
                  "Write the runs' MSAE and E_v,2 as a tolerance file instead of checking");
  sub->add_option("--tolerance", a->tolerance,
                  "Relative tolerance written by --write-expected")->check(CLI::Range(0.0, 10.0));
  sub->add_option("--only", a->only, "Run only this experiment (repeatable)");
  sub->add_option("-j,--jobs", a->jobs, "Runs at once (worker threads)")->check(CLI::Range(1, 64));
  sub->add_option("--threads", a->threads, "OpenMP threads per run")->check(CLI::Range(1, 64));
  sub->add_flag("--no-sheets", a->no_sheets, "Skip the comparison sheets");
  sub->add_option("--panel-size", a->panel, "Pixel size of one sheet panel")
      ->check(CLI::Range(64, 1024));
  sub->add_flag("-q,--quiet", a->quiet, "No per-run progress lines on stderr");
  sub->add_flag("--dry-run", a->dry_run,
                "Check the manifest and list its experiments and run counts; run nothing");
  sub->footer(
      "Examples:\n"
      "  meshdenoise bench tools/bench/manifests/table1.txt -o docs/results/table1\n"
      "  meshdenoise bench tools/bench/manifests/table1.txt --quick -o /tmp/quick\n"
      "  meshdenoise bench tools/bench/manifests/studies.txt --only alpha -o /tmp/alpha\n"
      "Timings are the wall time of each denoise() call, by default one run at a time on one\n"
      "thread (--jobs 1 --threads 1); with --jobs 2 two runs share the cores and the report says so.\n"
      "Manifest lines 'method LABEL peer=NAME ...' run CGAL, Open3D, VTK or MeshLab filters beside\n"
      "ours (tools/bench/manifests/peers.txt); a peer whose package is missing is skipped with a line\n"
      "saying why (scripts/install-deps.sh --with-peers installs them).");

  auto run = [a]() -> int {
    const bench::Manifest manifest = bench::read_manifest(a->manifest);
    if (a->dry_run) {
      for (const auto& e : manifest.experiments) {
        if (a->quick && !e.has_quick) continue;
        const auto& meshes = a->quick && e.quick_meshes ? *e.quick_meshes : e.meshes;
        const auto& levels = a->quick && e.quick_levels ? *e.quick_levels : e.levels;
        const auto& seeds = a->quick && e.quick_seeds ? *e.quick_seeds : e.seeds;
        std::size_t runs = 0;
        for (const auto& m : meshes)
          runs += e.methods.size() *
                  (m.rfind("pairs/", 0) == 0 ? 1 : levels.size() * e.directions.size() * seeds.size());
        std::cout << e.name << (e.tune ? " (tune)" : "") << ": " << meshes.size() << " meshes, "
                  << e.methods.size() << " methods, " << runs << " runs"
                  << (e.sheets && !a->quick && !a->no_sheets && bench::sheets_available() ? ", sheets" : "")
                  << "\n";
      }
      std::cout << std::flush;
      return 0;
    }
    bench::RunSettings settings;
    settings.data_dir = resolve_data(*a);
    settings.jobs = a->jobs;
    settings.threads = a->threads;
    settings.quick = a->quick;
    settings.sheets = !a->no_sheets && !a->quick;
    if (settings.sheets && !bench::sheets_available()) {
      settings.sheets = false;  // the numbers do not depend on the renderer
      if (std::any_of(manifest.experiments.begin(), manifest.experiments.end(),
                      [](const bench::Experiment& e) { return e.sheets; }))
        std::cerr << "meshdenoise bench: comparison sheets skipped: meshdenoise was built without "
                     "the renderer (MESHDENOISE_BUILD_RENDER=OFF)\n";
    }
    settings.progress = !a->quiet;
    settings.only = a->only;
    const unsigned cores = std::thread::hardware_concurrency();
    if (cores > 0 && static_cast<unsigned>(a->jobs * a->threads) > cores)
      std::cerr << "meshdenoise: warning: --jobs x --threads = " << a->jobs * a->threads
                << " exceeds the " << cores << " cores: timings will include waiting\n";

    std::string check = a->check;
    if (check.empty() && a->quick) check = manifest.expected;
    if (a->quick && check.empty() && a->write_expected.empty())
      throw UsageError("--quick: manifest '" + a->manifest +
                       "' names no 'expected' tolerance file and --check is not given");

    const std::string command = command_line(*a);
    const bench::Results results = bench::run_benchmark(manifest, settings);
    const auto aggregates = bench::aggregate(results);
    std::vector<std::pair<int, std::string>> sheets;
    if (settings.sheets) sheets = bench::write_sheets(results, a->output, a->panel);
    bench::write_reports(results, aggregates, a->output, command, sheets);

    int failed_runs = 0;
    for (const auto& r : results.runs) failed_runs += !r.error.empty();
    std::cout << "meshdenoise bench: " << results.runs.size() << " runs (" << failed_runs
              << " failed) in " << fmt(results.wall_seconds, 4) << " s; report "
              << (fs::path(a->output) / "README.md").string() << ", " << sheets.size()
              << " sheets" << std::endl;

    int bad = 0;
    if (!a->write_expected.empty()) {
      bench::write_expected(results, a->write_expected, a->tolerance, command);
      std::cout << "wrote tolerances to " << a->write_expected << std::endl;
    } else if (!check.empty()) {
      bad = bench::check_expected(results, check);
    }
    return failed_runs > 0 || bad > 0 ? kExitRuntimeError : 0;
  };
  return {sub, run};
}

}  // namespace meshdenoise::cli
