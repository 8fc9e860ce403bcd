// Accuracy and cost of estimate() (docs/methods/estimate.md): noise levels read back from seeded
// synthetic noise (add_noise, as `meshdenoise noise`) on the generated shapes and the shared
// clean meshes, feature score and class, readings on the published noisy pairs and the raw scans
// (report only: nothing is tuned on them), and the time on a large mesh. Prints markdown.
//   estimate_accuracy [DATA_DIR] [--seeds N] [--quick] [--no-timing]
// Without DATA_DIR (or when it has no clean/ folder) only the generated shapes are measured;
// --quick measures the generated shapes only.
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "meshdenoise/denoise.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/io.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"

using namespace meshdenoise;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}


struct Named {
  std::string name;
  std::string kind;  // "cad" or "smooth": what the shape is (data README), for the class table
  TriMesh mesh;
};

// The shared clean meshes' kinds as data/README.md lists them (CAD / CAD-like vs organic).
std::string kind_of(const std::string& stem) {
  static const std::vector<std::string> cad{"fandisk", "block",        "joint",
                                            "casting", "part",         "cube",
                                            "sharp_sphere", "anchor_dense", "mech-holes-shark",
                                            "blade",   "cheese"};
  return std::find(cad.begin(), cad.end(), stem) != cad.end() ? "cad" : "smooth";
}

// The cad/smooth rule that was evaluated and not adopted (docs/methods/estimate.md).
constexpr double kCadScore = 0.02;
const char* class_of(const MeshEstimate& e) { return e.feature_score > kCadScore ? "cad" : "smooth"; }

// Allowed error: 20 % of the true level, 0.02 absolute below 0.1.
double tolerance(double truth) { return truth < 0.1 ? 0.02 : 0.2 * truth; }

const std::vector<double> kLevels{0.05, 0.1, 0.2, 0.3, 0.5, 0.8};

struct Cell {
  double truth = 0, mean = 0, worst = 0;  // worst: signed error of largest magnitude
  bool ok = true;
  double score = 0;      // mean feature score over the seeds
  int class_right = 0;   // seeds whose class matches the kind
};

struct MeshResult {
  const Named* mesh = nullptr;
  MeshEstimate clean;
  std::map<std::pair<int, double>, Cell> cells;  // (direction 0 normal / 1 random, level)
};

MeshResult measure(const Named& m, int seeds) {
  MeshResult r;
  r.mesh = &m;
  r.clean = estimate(m.mesh.V, m.mesh.F);
  for (int dir = 0; dir < 2; ++dir)
    for (const double level : kLevels) {
      Cell c;
      c.truth = dir == 0 ? level : level / std::sqrt(3.0);
      for (int s = 1; s <= seeds; ++s) {
        NoiseOptions o;
        o.level = level;
        o.direction = dir == 0 ? NoiseDirection::Normal : NoiseDirection::Random;
        o.seed = static_cast<std::uint64_t>(s);
        const MeshEstimate e = estimate(add_noise(m.mesh.V, m.mesh.F, o), m.mesh.F);
        c.mean += e.noise_level / seeds;
        c.score += e.feature_score / seeds;
        c.class_right += class_of(e) == m.kind;
        const double err = e.noise_level - c.truth;
        if (std::abs(err) > std::abs(c.worst)) c.worst = err;
        c.ok = c.ok && std::abs(err) <= tolerance(c.truth);
      }
      r.cells[{dir, level}] = c;
    }
  return r;
}

void print_accuracy(const std::vector<MeshResult>& results, int seeds) {
  std::printf("## Noise level: estimated vs true (%d seeds per cell)\n\n", seeds);
  std::printf("true = level for normal-direction noise, level/sqrt(3) for random-direction "
              "noise. Each cell: mean estimate over the seeds, and in brackets the worst "
              "relative error; `*` marks a cell outside the target (20 %%, or 0.02 absolute "
              "below 0.1). `clean` is the reading without noise (target < 0.03).\n\n");
  std::printf("| mesh | clean |");
  for (const char* d : {"N", "R"})
    for (const double l : kLevels) std::printf(" %s %.2f |", d, l);
  std::printf("\n|---|---|");
  for (size_t i = 0; i < 2 * kLevels.size(); ++i) std::printf("---|");
  std::printf("\n");
  int cells = 0, bad = 0;
  std::vector<std::string> outside;
  for (const auto& r : results) {
    const bool clean_ok = r.clean.noise_level < 0.03;
    ++cells;
    if (!clean_ok) {
      ++bad;
      outside.push_back(r.mesh->name + " clean");
    }
    std::printf("| %s | %.3f%s |", r.mesh->name.c_str(), r.clean.noise_level, clean_ok ? "" : "*");
    for (int dir = 0; dir < 2; ++dir)
      for (const double l : kLevels) {
        const Cell& c = r.cells.at({dir, l});
        ++cells;
        if (!c.ok) {
          ++bad;
          char buf[64];
          std::snprintf(buf, sizeof buf, " %s %.2f", dir == 0 ? "N" : "R", l);
          outside.push_back(r.mesh->name + buf);
        }
        std::printf(" %.3f (%+.0f%%)%s |", c.mean, 100 * c.worst / c.truth, c.ok ? "" : "*");
      }
    std::printf("\n");
  }
  std::printf("\n%d of %d cells within the target.", cells - bad, cells);
  if (!outside.empty()) {
    std::printf(" Outside:");
    for (size_t i = 0; i < outside.size(); ++i)
      std::printf("%s %s", i ? "," : "", outside[i].c_str());
    std::printf(".");
  }
  std::printf("\n");

  // Per level and direction over all meshes: median and worst relative error.
  std::printf("\n| direction | level | true | median rel. error | worst rel. error | cells ok |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (int dir = 0; dir < 2; ++dir)
    for (const double l : kLevels) {
      std::vector<double> rel;
      double worst = 0;
      int ok = 0;
      for (const auto& r : results) {
        const Cell& c = r.cells.at({dir, l});
        rel.push_back((c.mean - c.truth) / c.truth);
        if (std::abs(c.worst) > std::abs(worst)) worst = c.worst / c.truth;
        ok += c.ok;
      }
      std::sort(rel.begin(), rel.end());
      std::printf("| %s | %.2f | %.3f | %+.1f%% | %+.0f%% | %d / %zu |\n",
                  dir == 0 ? "normal" : "random", l, dir == 0 ? l : l / std::sqrt(3.0),
                  100 * rel[rel.size() / 2], 100 * worst, ok, results.size());
    }
}

void print_features(const std::vector<MeshResult>& results, int seeds) {
  std::printf("\n## Feature score, and the rule cad = score > %.2f (normal-direction noise, mean "
              "over %d seeds)\n\n",
              kCadScore, seeds);
  std::printf("kind: what the shape is (data README; generated shapes by construction). Each "
              "cell: feature score, then the class the rule gives (c = cad, s = smooth, `c/s` "
              "when seeds disagree); `*` marks a class different from the kind.\n\n");
  std::printf("| mesh | kind | clean |");
  for (const double l : kLevels) std::printf(" N %.2f |", l);
  std::printf("\n|---|---|---|");
  for (size_t i = 0; i < kLevels.size(); ++i) std::printf("---|");
  std::printf("\n");
  std::map<double, int> right;
  int clean_right = 0;
  for (const auto& r : results) {
    const bool cr = class_of(r.clean) == r.mesh->kind;
    clean_right += cr;
    std::printf("| %s | %s | %.3f %c%s |", r.mesh->name.c_str(), r.mesh->kind.c_str(),
                r.clean.feature_score, class_of(r.clean)[0], cr ? "" : "*");
    for (const double l : kLevels) {
      const Cell& c = r.cells.at({0, l});
      right[l] += c.class_right;
      const char* cls = c.class_right == seeds ? (r.mesh->kind == "cad" ? "c" : "s")
                        : c.class_right == 0   ? (r.mesh->kind == "cad" ? "s" : "c")
                                               : "c/s";
      std::printf(" %.3f %s%s |", c.score, cls, c.class_right == seeds ? "" : "*");
    }
    std::printf("\n");
  }
  std::printf("\nRule right: clean %d / %zu", clean_right, results.size());
  for (const double l : kLevels)
    std::printf(", N %.2f %d / %zu", l, right[l], results.size() * static_cast<size_t>(seeds));
  std::printf(" (meshes x seeds).\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string data;
  int seeds = 3;
  bool quick = false, timing = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc) seeds = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--no-timing")) timing = false;
    else data = argv[i];
  }
  const bool have_data = !data.empty() && fs::is_directory(fs::path(data) / "clean");

  std::vector<Named> meshes{{"gen:plane_grid(40)", "smooth", plane_grid(40)},
                            {"gen:icosphere(4)", "smooth", icosphere(4)},
                            {"gen:cube(16)", "cad", cube(16)},
                            {"gen:cad_part(40)", "cad", cad_part(40)}};
  if (have_data && !quick) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(fs::path(data) / "clean"))
      files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& p : files)
      meshes.push_back({p.stem().string(), kind_of(p.stem().string()), read_mesh(p.string())});
  }
  std::vector<MeshResult> results;
  for (const auto& m : meshes) results.push_back(measure(m, seeds));
  print_accuracy(results, seeds);
  print_features(results, seeds);

  std::printf("\n## Impulsive noise (level 0.5 on a fraction of the vertices, seed 1)\n\n");
  std::printf("| mesh | fraction | estimated | level x sqrt(fraction) |\n|---|---|---|---|\n");
  for (const size_t k : {size_t{2}, size_t{3}})
    for (const double fraction : {0.01, 0.05, 0.2, 0.5}) {
      NoiseOptions o;
      o.level = 0.5;
      o.fraction = fraction;
      const TriMesh& m = meshes[k].mesh;
      const MeshEstimate e = estimate(add_noise(m.V, m.F, o), m.F);
      std::printf("| %s | %.2f | %.3f | %.3f |\n", meshes[k].name.c_str(), fraction,
                  e.noise_level, 0.5 * std::sqrt(fraction));
    }

  if (have_data) {
    std::printf("\n## Published pairs and raw scans (report only)\n\n");
    std::printf("| mesh | nominal level | noisy reads | its clean reads | feature score |\n");
    std::printf("|---|---|---|---|---|\n");
    std::vector<fs::path> pairs, scans;
    for (const auto& entry : fs::directory_iterator(fs::path(data) / "pairs"))
      pairs.push_back(entry.path());
    for (const auto& entry : fs::directory_iterator(fs::path(data) / "scans"))
      scans.push_back(entry.path());
    std::sort(pairs.begin(), pairs.end());
    std::sort(scans.begin(), scans.end());
    for (const auto& p : pairs) {
      const std::string name = p.filename().string();
      const TriMesh noisy = read_mesh((p / "noisy.obj").string());
      const TriMesh clean = read_mesh((p / "clean.obj").string());
      const MeshEstimate e = estimate(noisy.V, noisy.F), c = estimate(clean.V, clean.F);
      std::printf("| pairs/%s | %s | %.3f | %.3f | %.3f |\n", name.c_str(),
                  name.substr(name.rfind('-') + 1).c_str(), e.noise_level, c.noise_level,
                  e.feature_score);
    }
    for (const auto& p : scans) {
      const TriMesh scan = read_mesh(p.string());
      const MeshEstimate e = estimate(scan.V, scan.F);
      std::printf("| scans/%s | - | %.3f | - | %.3f |\n", p.filename().c_str(),
                  e.noise_level, e.feature_score);
    }
  }

  if (timing) {
    TriMesh base = have_data ? read_mesh((fs::path(data) / "pairs/bunny-0.2/noisy.obj").string())
                             : cad_part(200);
    const std::string name = have_data ? "bunny-0.2 noisy" : "cad_part(200)";
    std::printf("\n## Time (without I/O; median of 3 runs)\n\n| mesh | faces | seconds |\n|---|---|---|\n");
    const auto median3 = [](auto&& run) {
      std::vector<double> t;
      for (int k = 0; k < 3; ++k) {
        const auto t0 = Clock::now();
        run();
        t.push_back(seconds(t0));
      }
      std::sort(t.begin(), t.end());
      return t[1];
    };
    for (int level = 0; level < 3; ++level) {
      const double t = median3([&] { (void)estimate(base.V, base.F); });
      std::printf("| estimate: %s%s | %lld | %.3f |\n", name.c_str(),
                  level ? (", subdivided x" + std::to_string(level)).c_str() : "",
                  static_cast<long long>(base.F.rows()), t);
      if (have_data && level != 1) {  // the large one once: it takes a minute
        const auto run = [&] { (void)denoise(base, AsoOptions::preset("smooth")); };
        double d = 0;
        if (level == 0) {
          d = median3(run);
        } else {
          const auto t0 = Clock::now();
          run();
          d = seconds(t0);
        }
        std::printf("| denoise (ASO, preset smooth)%s: same mesh | %lld | %.3f |\n",
                    level ? ", 1 run" : "", static_cast<long long>(base.F.rows()), d);
      }
      if (level < 2) base = subdivide_midpoint(base);
    }
  }
  return 0;
}
