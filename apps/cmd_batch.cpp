// meshdenoise batch INPUT... -o OUTDIR [--jobs N] [method options]: denoise many files. Inputs are
// mesh files, folders (their .obj/.off/.ply/.stl files, sorted) or text files listing paths (one a
// line, relative to the list). Each output is written atomically, then a sidecar OUTPUT.json
// records method, parameters and result; a re-run skips files whose output and sidecar exist with
// the same method and parameters (resume). A failing file is reported and the others go on; the
// exit code is 1 if any failed. The conventions are md.batch's (python/meshdenoise/_batch.py).
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "cli_common.h"
#include "cli_parameters.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"

namespace meshdenoise::cli {

namespace {

namespace fs = std::filesystem;

struct State {
  std::vector<std::string> inputs;
  std::string output_dir, extension;
  int jobs = 1;
  bool json = false, quiet = false, binary = false, no_resume = false;
  MethodArguments method;
};

bool is_mesh(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
}

std::vector<std::string> expand_inputs(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& input : inputs) {
    const fs::path p(input);
    if (fs::is_directory(p)) {
      std::vector<std::string> found;
      for (const auto& entry : fs::directory_iterator(p))
        if (entry.is_regular_file() && is_mesh(entry.path())) found.push_back(entry.path().string());
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (is_mesh(p)) {
      files.push_back(input);
    } else {
      std::ifstream list(p);
      if (!list) throw IoError(input + ": cannot open the list of inputs");
      for (std::string line; std::getline(list, line);) {
        line.erase(0, line.find_first_not_of(" \t"));
        line.erase(line.find_last_not_of(" \t\r") + 1);
        if (line.empty() || line[0] == '#') continue;
        const fs::path q(line);
        files.push_back(q.is_absolute() ? line : (p.parent_path() / q).string());
      }
    }
  }
  return files;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return in ? s.str() : std::string();
}

struct Job {
  std::string input, output;
  JsonObject status;
  bool failed = false;
};

}  // namespace

Command register_batch(CLI::App& parent) {
  auto st = std::make_shared<State>();
  CLI::App* sub = parent.add_subcommand(
      "batch", "Denoise many files: per-file status, failures reported per file, resume on re-run");
  sub->add_option("inputs", st->inputs, "Mesh files, folders of them, or text files listing paths")
      ->required();
  sub->add_option("-o,--output", st->output_dir, "Output folder (created if missing)")->required();
  sub->add_option("--jobs", st->jobs, "Files denoised at once (each uses the library's OpenMP "
                                      "threads; set OMP_NUM_THREADS=1 with several jobs)")
      ->check(CLI::Range(1, 64));
  sub->add_option("--extension", st->extension, "Output format, e.g. .ply (default: the input's)");
  sub->add_flag("--binary", st->binary, "Write binary PLY/STL instead of ascii");
  sub->add_flag("--no-resume", st->no_resume, "Denoise every file even if its output is up to date");
  sub->add_flag("--json", st->json, "Print the summary as one JSON object instead of status lines");
  sub->add_flag("-q,--quiet", st->quiet, "No status lines");
  st->method.add_to(sub);

  auto run = [st]() -> int {
    const State& a = *st;
    const MethodOptions options = a.method.build();
    const std::string preset = a.method.preset();
    const std::string method(method_name(options));
    const std::string parameters = method_parameters_json(options).str();
    if (!a.extension.empty()) check_output_extension("x" + a.extension, "--extension");
    const std::vector<std::string> files = expand_inputs(a.inputs);
    fs::create_directories(a.output_dir);

    std::vector<Job> jobs(files.size());
    for (std::size_t i = 0; i < files.size(); ++i) {
      fs::path name = fs::path(files[i]).filename();
      if (!a.extension.empty()) name.replace_extension(a.extension);
      jobs[i].input = files[i];
      jobs[i].output = (fs::path(a.output_dir) / name).string();
    }
    std::mutex print;
    auto report = [&](const Job& j, const std::string& line) {
      if (a.json || a.quiet) return;
      std::lock_guard<std::mutex> lock(print);
      std::cout << line << std::endl;
      (void)j;
    };
    auto process = [&](Job& j) {
      j.status.add("input", j.input).add("output", j.output);
      const std::string sidecar = j.output + ".json";
      const std::string previous = a.no_resume ? "" : read_file(sidecar);
      if (fs::exists(j.output) &&
          previous.find("\"method\": " + json_escape(method)) != std::string::npos &&
          previous.find("\"parameters\": " + parameters) != std::string::npos) {
        j.status.add("status", "skipped");
        report(j, "skipped  " + j.input + " (" + j.output + " is up to date)");
        return;
      }
      try {
        // Lossless as `denoise`: attributes and polygons go through, normals are recomputed.
        MeshData data = read_mesh_data(j.input);
        const TriMesh mesh{data.V, data.F};
        const DenoiseResult r = denoise(mesh, options);
        WriteOptions wo;
        wo.binary = a.binary;
        data.V = r.V;
        recompute_normals(data);
        std::vector<std::string> dropped;
        write_mesh_data(j.output, data, wo, &dropped);
        JsonObject record;
        record.add("input", j.input).add("output", j.output).add("method", method);
        if (preset.empty()) record.add_null("preset"); else record.add("preset", preset);
        record.add("parameters", method_parameters_json(options))
            .add("vertices", static_cast<int>(mesh.V.rows())).add("faces", static_cast<int>(mesh.F.rows()))
            .add("iterations", r.iterations).add("residual", r.residual).add("seconds", r.seconds);
        const std::string tmp = sidecar + ".tmp";
        { std::ofstream(tmp) << record.str() << "\n"; }
        fs::rename(tmp, sidecar);
        std::string dropped_text;
        for (const auto& d : dropped) dropped_text += (dropped_text.empty() ? "" : "; ") + d;
        j.status.add("status", "done").add("iterations", r.iterations).add("residual", r.residual)
            .add("seconds", r.seconds).add("dropped", dropped_text);
        report(j, "done     " + j.input + " -> " + j.output + " (" + std::to_string(r.iterations) +
                      " iterations, " + fmt(r.seconds, 3) + " s)");
      } catch (const std::exception& e) {  // per-file failure: reported, the batch goes on
        j.failed = true;
        j.status.add("status", "failed").add("error", e.what());
        report(j, "FAILED   " + j.input + ": " + e.what());
      }
    };

    const auto start = std::chrono::steady_clock::now();
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t i; (i = next++) < jobs.size();) process(jobs[i]);
    };
    std::vector<std::thread> threads;
    for (int t = 1; t < std::min<int>(a.jobs, static_cast<int>(jobs.size())); ++t) threads.emplace_back(worker);
    worker();
    for (auto& t : threads) t.join();

    int done = 0, skipped = 0, failed = 0;
    std::vector<JsonObject> statuses;
    for (const Job& j : jobs) {
      const std::string s = j.status.str();
      if (j.failed) ++failed;
      else if (s.find("\"status\": \"skipped\"") != std::string::npos) ++skipped;
      else ++done;
      statuses.push_back(j.status);
    }
    JsonObject summary;
    summary.add("files", statuses).add("done", done).add("skipped", skipped).add("failed", failed)
        .add("seconds", seconds_since(start)).add("method", method)
        .add("parameters", method_parameters_json(options));
    { std::ofstream((fs::path(a.output_dir) / "batch-summary.json").string()) << summary.str() << "\n"; }
    if (a.json) print_json(summary);
    else if (!a.quiet)
      std::cout << done << " done, " << skipped << " skipped, " << failed << " failed" << std::endl;
    return failed > 0 ? kExitRuntimeError : 0;
  };
  return {sub, run};
}

}  // namespace meshdenoise::cli
