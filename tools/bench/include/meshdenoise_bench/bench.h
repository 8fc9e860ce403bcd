// The benchmark harness behind `meshdenoise bench`. A manifest (tools/bench/manifests/*.txt, format
// in tools/bench/manifests/README.md) lists experiments; each is meshes x noise levels x directions
// x seeds x labelled methods. Runs execute in-process on a small pool of worker threads; the
// report writes CSV, JSON, Markdown tables and, with the renderer, comparison sheets. Errors in
// the manifest or settings are tools::UsageError; missing data is IoError.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "meshdenoise/denoise.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise_render/view.h"

namespace meshdenoise::tools::bench {

/// Table axes. Seeds are never an axis: they are aggregated (mean and spread).
enum class Dim { Mesh, Level, Direction, Method };

using Params = std::vector<std::pair<std::string, std::string>>;  // key=value in manifest order

/// One labelled method after grid expansion.
struct MethodSpec {
  std::string label;  ///< column/row label: the manifest label, plus "key=value" of grid points
  std::string group;  ///< the manifest label (tuning groups grid points by it)
  std::string method; ///< library name: aso, bnf-local, bnf-global, tv, l0, rhm; or the peer's
  std::string peer;   ///< non-empty for `peer=NAME` (meshdenoise_bench/peers.h): method = peer name
  Params params;      ///< all parameters, grid values substituted
  std::string grid;   ///< "alpha=2 sigma=0.6" for grid points, empty for the base method
  /// The base of a grid line (its single-valued parameters only): run by tune experiments as
  /// the preset to compare against, dropped by table experiments.
  bool implicit_base = false;
};

/// Published numbers to print beside ours (docs/methods/paper-table1.md): MSAE x 1e-3 rad^2, E_v,2 x 1e-3,
/// seconds.
struct PaperValue {
  double msae = 0, ev2 = 0, seconds = 0;
};

struct Experiment {
  std::string name, title, note;
  bool tune = false;  ///< kind tune: grid search per method group, best against base
  std::vector<std::string> meshes;  ///< "block" (clean/), "pairs/fandisk-0.3", "shape:cube:8"
  std::vector<double> levels{0.2};
  std::vector<std::string> directions{"normal"};
  std::vector<std::uint64_t> seeds{1};
  double fraction = 1;  ///< of the vertices displaced (NoiseOptions::fraction): < 1 is impulsive
  std::vector<MethodSpec> methods;
  std::vector<Dim> rows{Dim::Mesh}, columns{Dim::Method};
  std::map<std::pair<std::string, std::string>, PaperValue> paper;  ///< (row key, column key)
  bool sheets = false;
  // --quick overrides; an experiment without any is skipped by --quick.
  bool has_quick = false;
  std::optional<std::vector<std::string>> quick_meshes;
  std::optional<std::vector<double>> quick_levels;
  std::optional<std::vector<std::uint64_t>> quick_seeds;
};

/// Camera of a mesh's sheet: full view and zoomed detail.
struct SheetView {
  render::ViewSpec full, detail;
};

struct Manifest {
  std::string path, title;
  std::map<std::string, std::string> kind;  ///< mesh base name -> "cad" or "smooth"
  std::map<std::string, SheetView> views;   ///< by mesh base name
  double max_error_deg = 20;                ///< top of the sheets' error colour scale
  std::string expected;                     ///< tolerance file for --quick (resolved path)
  std::vector<Experiment> experiments;
};

/// Parses a manifest. Throws UsageError naming file, line and problem.
Manifest read_manifest(const std::string& path);

/// "block" for "block", "pairs/block-0.4" and "scans/block"; "shape:cube:8" -> "cube".
std::string mesh_base_name(const std::string& mesh);
/// Options of a method spec on a mesh of that kind ("cad" or "smooth": aso preset=kind).
/// Throws UsageError for unknown keys or values (context names the manifest line).
MethodOptions build_method(const MethodSpec& spec, const std::string& kind,
                           const std::string& context);

// ------------------------------------------------------------------------------------ running

/// A noisy input: mesh x level x direction x seed, or a published pair (level NaN, seed 0), or a
/// raw scan without ground truth (clean == noisy, truth false).
struct Case {
  std::string mesh;  ///< manifest token
  bool published = false;
  double level = 0;
  std::string direction;  ///< "normal", "random" or "published"
  double fraction = 1;    ///< of the vertices displaced (1: Gaussian noise on all)
  bool truth = true;      ///< false for a raw scan ("scans/NAME", direction "scan"): no metrics
  std::uint64_t seed = 0;
  std::shared_ptr<const TriMesh> clean, noisy;
  std::string kind;  ///< cad / smooth
  bool operator<(const Case& o) const;
};

struct Run {
  int experiment = 0;
  int case_index = 0;  ///< into Results::cases
  int method = 0;      ///< into the experiment's methods
  bool keep_result = false;  ///< keep V for the sheets
  // Filled by the worker:
  bool done = false;
  std::string error;  ///< non-empty if the run threw
  double msae = 0, mean_angle_deg = 0, ev2 = 0, ev2_bbox = 0;
  int flipped = 0, iterations = 0;
  double seconds = 0, seconds_normals = 0, seconds_vertices = 0;
  double cpu_seconds = 0;  ///< CPU time of the worker thread during denoise() (all of the
                           ///< run's work when threads = 1; less than seconds when it waited);
                           ///< for a peer, the CPU time of its filter call (PeerRun)
  std::string parameters_json;  ///< method_parameters_json of the options actually used
  Vertices V;                   ///< when keep_result
};

struct RunSettings {
  std::string data_dir;
  int jobs = 1;     ///< runs at once
  int threads = 1;  ///< OpenMP threads per run
  bool quick = false;
  bool sheets = true;
  bool progress = true;
  std::vector<std::string> only;  ///< experiment names; empty = all
};

/// A peer left out because it cannot run here (peer_missing), with the reason.
struct SkippedPeer {
  std::string peer, reason;
  int runs = 0;  ///< runs not made
};

struct Results {
  const Manifest* manifest = nullptr;
  RunSettings settings;
  std::vector<int> experiments;  ///< indices into manifest->experiments that ran
  std::vector<Experiment> effective;  ///< experiments with --quick overrides applied (all)
  std::vector<Case> cases;
  std::vector<Run> runs;
  std::vector<SkippedPeer> skipped;
  double wall_seconds = 0;
};

/// Loads meshes, makes the noise, runs everything. Throws IoError for missing data.
Results run_benchmark(const Manifest& manifest, const RunSettings& settings);

// ------------------------------------------------------------------------------------ reports

/// Aggregate of one (experiment, case without seed, method) over seeds.
struct Stat {
  int n = 0;
  double mean = 0, sd = 0;  ///< sample standard deviation (n - 1); 0 for n = 1
};
struct Aggregate {
  int experiment = 0, method = 0;
  std::string mesh, direction;
  bool published = false;
  double level = 0;
  int vertices = 0, faces = 0;
  Stat msae, mean_angle, ev2_bbox, ev2, seconds, cpu_seconds, flipped;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> errors;
};
std::vector<Aggregate> aggregate(const Results& results);

/// Writes results.csv, summary.csv, results.json, README.md (tables, sheets) into dir.
/// sheets: (experiment index, path relative to dir) from write_sheets.
void write_reports(const Results& results, const std::vector<Aggregate>& aggregates,
                   const std::string& dir, const std::string& command,
                   const std::vector<std::pair<int, std::string>>& sheets);

/// True when the harness was built with the renderer (CMake MESHDENOISE_BUILD_RENDER).
bool sheets_available();
/// Renders the comparison sheets into dir/sheets: one per experiment with sheets, mesh, level
/// and direction, at the experiment's first seed. Returns (experiment index, path relative to dir).
/// Throws Error when !sheets_available().
std::vector<std::pair<int, std::string>> write_sheets(const Results& results,
                                                      const std::string& dir, int panel_size);

/// Compares the runs with a tolerance file; prints a report on stdout. Returns the number of
/// values outside their tolerance (missing runs count). Throws IoError if the file is unreadable.
int check_expected(const Results& results, const std::string& path);
/// Writes a tolerance file from the runs (MSAE and E_v,2/bbox, relative tolerance rel).
void write_expected(const Results& results, const std::string& path, double rel,
                    const std::string& command);

/// Short display strings.
std::string level_text(const Case& c);
std::string dim_value(Dim dim, const Experiment& e, const Case& c, const MethodSpec& m);

}  // namespace meshdenoise::tools::bench
