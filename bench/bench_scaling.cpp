// ASO scaling benchmark: the fine-noise recipe of issue 11 at 70K, 280K, 1.1M and 4.4M faces.
// Each size is the clean bunny of pairs/bunny-0.2 (or, without the data folder, cad_part(96),
// ~69K faces) split 1-to-4 through its edge midpoints s = 0..3 times, then add_noise at level 0.3
// x mean edge length along the normals, seed 1: noise at the finest scale, which is what a scan
// has and what makes ASO run all its iterations (the subdivided *noisy* bunny of bench_aso is
// the easy case: coplanar groups of four faces, it converges early).
// Every (size, threads) case runs denoise() in a forked child, so its peak memory is its own:
// `peak MiB` is VmHWM from the start of denoise() (input mesh included) to its end.
// Prints one markdown table: per-stage seconds from DenoiseResult::profile, total, ALM
// iterations, user CPU seconds, peak memory.
//   bench_scaling [--data DIR] [--max-faces N] [--threads 1,2] [--preset smooth|cad|auto]
//                 [--set NAME=VALUE]... [--repeat R] [--phases]
// --max-faces caps the largest size (default 1.2e6: 70K, 280K, 1.1M; 5e6 adds 4.4M);
// --set changes one ASO parameter (e.g. cg-preconditioner=jacobi); --repeat runs each case R
// times and keeps the fastest; --phases prints every profile entry, the MSAE to 17 digits and
// an FNV-1a hash of the result's bytes (equal hashes: the same bits, for practical purposes).
// MSAE (rad^2) is that of the result against the subdivided clean mesh.
// --preset auto measures the default path of `meshdenoise denoise` instead: choose_options
// (estimate, rule, trial on patches; its seconds in the "auto" column, outside "total s", as
// the CLI's seconds_auto is outside its seconds), then denoise() with the method it chose.
#include <omp.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "meshdenoise/choose_options.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/io.h"
#include "meshdenoise/methods.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"
#include "bench_support.h"
#include "meshdenoise_tools/huge_page_malloc.h"

using namespace meshdenoise;
namespace fs = std::filesystem;

namespace {

void reset_hwm() {  // Linux >= 4.0: "5" resets VmHWM to the current RSS
  std::ofstream("/proc/self/clear_refs") << "5";
}

double cpu_user_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec);
}

struct CaseResult {
  long faces = 0, vertices = 0;
  int iterations = 0;
  std::string method = "aso";
  double seconds = 0, user = 0, peak_mib = 0, msae = 0;
  unsigned long long v_hash = 0;  // of the result's bytes: two builds agree bit for bit
  std::vector<std::pair<std::string, double>> phases;
};

std::string serialise(const CaseResult& r) {
  std::ostringstream s;
  s.precision(17);
  s << r.faces << ' ' << r.vertices << ' ' << r.iterations << ' ' << r.seconds << ' ' << r.user
    << ' ' << r.peak_mib << ' ' << r.msae << ' ' << r.v_hash << ' ' << r.method << ' '
    << r.phases.size();
  for (auto [name, sec] : r.phases) {
    for (char& c : name) c = c == ' ' ? '_' : c;  // the format is space-separated
    s << ' ' << name << ' ' << sec;
  }
  return s.str();
}

CaseResult parse(const std::string& text) {
  std::istringstream s(text);
  CaseResult r;
  size_t n = 0;
  s >> r.faces >> r.vertices >> r.iterations >> r.seconds >> r.user >> r.peak_mib >> r.msae >>
      r.v_hash >> r.method >> n;
  for (size_t i = 0; i < n; ++i) {
    std::string name;
    double sec = 0;
    s >> name >> sec;
    r.phases.emplace_back(name, sec);
  }
  return r;
}

// With `automatic`, the default path of `meshdenoise denoise` (no flags): choose_options, then
// denoise() with what it chose (any method); its seconds are a phase "auto", outside `seconds`.
CaseResult run_case(const TriMesh& mesh, const Vertices& clean, const MethodOptions& o,
                    bool automatic) {
  reset_hwm();
  const double user0 = cpu_user_seconds();
  MethodOptions chosen = o;
  double seconds_auto = 0;
  if (automatic) {
    const auto t0 = std::chrono::steady_clock::now();
    chosen = choose_options(mesh.V, mesh.F).options;
    seconds_auto = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const DenoiseResult d = denoise(mesh, chosen);
  CaseResult r;
  r.method = std::string(method_name(chosen));
  if (automatic) r.phases.emplace_back("auto", seconds_auto);
  r.user = cpu_user_seconds() - user0;
  r.peak_mib = static_cast<double>(bench_support::status_kib("VmHWM:")) / 1024.0;
  r.faces = static_cast<long>(mesh.F.rows());
  r.vertices = static_cast<long>(mesh.V.rows());
  r.iterations = d.iterations;
  r.seconds = d.seconds;
  r.msae = normal_error(d.V, clean, mesh.F).msae;
  r.v_hash = bench_support::digest(d.V);
#ifndef BENCH_SCALING_NO_PROFILE
  for (const auto& [name, sec] : d.profile.seconds) r.phases.emplace_back(name, sec);
  for (const auto& [name, n] : d.profile.counts)
    r.phases.emplace_back("count:" + name, static_cast<double>(n));
#else
  r.phases.emplace_back("normals", d.seconds_normals);
  r.phases.emplace_back("vertices", d.seconds_vertices);
#endif
  return r;
}

// Runs f() in a forked child and returns what it printed; the child's memory is its own.
CaseResult in_child(const TriMesh& mesh, const Vertices& clean, const MethodOptions& o,
                    bool automatic, int threads) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    omp_set_num_threads(threads);
    const std::string text = serialise(run_case(mesh, clean, o, automatic)) + "\n";
    const ssize_t written = write(fd[1], text.data(), text.size());
    _exit(written == static_cast<ssize_t>(text.size()) ? 0 : 1);
  }
  close(fd[1]);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = read(fd[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<size_t>(n));
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || text.empty())
    throw std::runtime_error("benchmark child failed");
  return parse(text);
}

double phase(const CaseResult& r, const std::string& name) {
  double s = 0;
  for (const auto& [n, sec] : r.phases)
    if (n.rfind("count:", 0) != 0 && (n == name || n.rfind(name + "/", 0) == 0)) s += sec;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  meshdenoise::tools::restart_with_huge_page_malloc(argv);  // as the CLI runs
  // The parent stays on one thread: libgomp's thread pool does not survive fork(), so a child
  // whose parent had started worker threads hangs in its first parallel region of more than one
  // thread (CHOLMOD's supernodal factorisation opens such regions whatever the child's count).
  omp_set_num_threads(1);
  std::string data = MESHDENOISE_DATA_DIR, preset = "smooth";
  double max_faces = 1.2e6;
  std::vector<int> threads = {1, 2};
  int repeat = 1;
  bool all_phases = false;
  std::vector<std::string> settings;  // --set NAME=VALUE
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--data") data = next();
    else if (a == "--max-faces") max_faces = std::stod(next());
    else if (a == "--preset") preset = next();
    else if (a == "--repeat") repeat = std::max(1, std::stoi(next()));
    else if (a == "--phases") all_phases = true;
    else if (a == "--set") settings.push_back(next());
    else if (a == "--threads") {
      threads.clear();
      std::stringstream s(next());
      for (std::string t; std::getline(s, t, ',');) threads.push_back(std::stoi(t));
    } else {
      std::cerr << "usage: bench_scaling [--data DIR] [--max-faces N] [--threads 1,2] "
                   "[--preset smooth|cad|auto] [--set NAME=VALUE]... [--repeat R] [--phases]\n";
      return 2;
    }
  }
  const fs::path clean = fs::path(data) / "pairs/bunny-0.2/clean.obj";
  TriMesh base;
  std::string source;
  if (fs::exists(clean)) {
    base = read_mesh(clean.string());
    source = "pairs/bunny-0.2/clean.obj";
  } else {
    base = cad_part(96);
    source = "cad_part(96) (no data folder at " + data + ")";
  }
  const bool automatic = preset == "auto";
  if (automatic && !settings.empty()) {
    std::cerr << "bench_scaling: --set does not combine with --preset auto\n";
    return 2;
  }
  MethodOptions options = method_defaults("aso", automatic ? "smooth" : preset);
  std::string set_text;
  for (const std::string& kv : settings) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos) {
      std::cerr << "bench_scaling: --set expects NAME=VALUE, got '" << kv << "'\n";
      return 2;
    }
    set_parameter_text(options, kv.substr(0, eq), kv.substr(eq + 1));
    set_text += " " + kv;
  }
  validate(options);
  std::cout << "# bench_scaling: " << source << ", s midpoint subdivisions, add_noise level 0.3 "
            << "normal seed 1, "
            << (automatic ? "preset auto (choose_options, then the chosen method; the auto "
                            "column is choose_options' seconds, outside total s)"
                          : "ASO preset " + preset)
            << set_text << "; heap on " << meshdenoise::tools::heap_pages() << "\n";
  std::cout << "| faces | threads | method | iters | auto | topology | operator | assembly | solve "
               "| shrinkage | weights | normals | vertex factor | vertex iterations | vertices "
               "| total s | user s | peak MiB | us/face | MSAE |\n"
            << "|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
               "---:|---:|---:|---:|\n";
  TriMesh m = base;
  for (int s = 0; static_cast<double>(m.F.rows()) <= max_faces; ++s) {
    NoiseOptions n;
    n.level = 0.3;
    n.seed = 1;
    TriMesh noisy{add_noise(m.V, m.F, n), m.F};
    for (int t : threads) {
      CaseResult best;
      for (int k = 0; k < repeat; ++k) {
        const CaseResult r = in_child(noisy, m.V, options, automatic, t);
        if (k == 0 || r.seconds < best.seconds) best = r;
      }
      const CaseResult& r = best;
      char line[1024];
      std::snprintf(line, sizeof line,
                    "| %ld | %d | %s | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | "
                    "%.3f | %.3f | %.3f | %.3f | %.3f | %.2f | %.0f | %.2f | %.6g |",
                    r.faces, t, r.method.c_str(), r.iterations, phase(r, "auto"),
                    phase(r, "topology") + phase(r, "reorder"),
                    phase(r, "normals/operator"), phase(r, "normals/assembly"),
                    phase(r, "normals/solve"), phase(r, "normals/shrinkage"),
                    phase(r, "normals/weights"), phase(r, "normals"),
                    phase(r, "vertices/factor"), phase(r, "vertices/iterations"),
                    phase(r, "vertices"), r.seconds, r.user, r.peak_mib,
                    1e6 * r.seconds / static_cast<double>(r.faces), r.msae);
      std::cout << line << std::endl;
      if (all_phases) {
        std::printf("|   msae %.17g\n|   result hash %016llx\n", r.msae, r.v_hash);
        std::fflush(stdout);
        for (const auto& [name, sec] : r.phases) std::cout << "|   " << name << " " << sec << "\n";
      }
    }
    if (static_cast<double>(m.F.rows()) * 4 > max_faces) break;
    m = subdivide_midpoint(m);
  }
  return 0;
}
