// Mesh I/O benchmark: a ~1.1M-face mesh (the shared clean bunny midpoint-subdivided twice, or an
// icosphere when the data is absent) written and read back in every format. Prints seconds per
// write (including fsync) and per read (best of --repeat, warm page cache), file size, and the
// peak resident memory a read adds (measured in a fresh process, `bench_io --read FILE`, from
// just before read_mesh to its peak), against the size of the arrays it returns (V: #V x 3
// doubles, F: #F x 3 ints).
//   bench_io [--data DIR] [--dir OUT_DIR] [--repeat N] [--keep]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "meshdenoise/io.h"
#include "meshdenoise/shapes.h"
#include "bench_support.h"
#include "meshdenoise_tools/huge_page_malloc.h"

using namespace meshdenoise;
namespace fs = std::filesystem;

namespace {


double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// Child mode: one read in a fresh process; prints "seconds peak_kib faces".
int read_once(const std::string& path) {
  const long before = bench_support::status_kib("VmRSS:");
  const auto t0 = std::chrono::steady_clock::now();
  const TriMesh m = read_mesh(path);
  const double s = seconds_since(t0);
  std::printf("%.6f %ld %lld\n", s, bench_support::status_kib("VmHWM:") - before, static_cast<long long>(m.F.rows()));
  return 0;
}

int main(int argc, char** argv) {
  meshdenoise::tools::restart_with_huge_page_malloc(argv);  // as the CLI runs
  if (argc == 3 && std::string(argv[1]) == "--read") return read_once(argv[2]);
  std::string data = MESHDENOISE_DATA_DIR, dir;
  int repeat = 3;
  bool keep = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--data" && i + 1 < argc) data = argv[++i];
    else if (a == "--dir" && i + 1 < argc) dir = argv[++i];
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--keep") keep = true;
    else {
      std::cerr << "usage: bench_io [--data DIR] [--dir OUT_DIR] [--repeat N] [--keep]\n";
      return 2;
    }
  }
  if (dir.empty()) dir = (fs::temp_directory_path() / ("meshdenoise-bench-io-" + std::to_string(::getpid()))).string();
  fs::create_directories(dir);

  TriMesh mesh;
  const fs::path bunny = fs::path(data) / "clean/bunny.obj";
  std::string source;
  if (fs::exists(bunny)) {
    mesh = subdivide_midpoint(subdivide_midpoint(read_mesh(bunny.string())));
    source = "clean/bunny.obj subdivided twice";
  } else {
    mesh = icosphere(8);
    source = "icosphere(8) (no shared data at " + data + ")";
  }
  const double arrays_mib =
      (static_cast<double>(mesh.V.size()) * sizeof(double) + static_cast<double>(mesh.F.size()) * sizeof(int)) /
      (1024.0 * 1024.0);
  std::printf("mesh: %s: %lld vertices, %lld faces; arrays V + F = %.1f MiB\n", source.c_str(),
              static_cast<long long>(mesh.V.rows()), static_cast<long long>(mesh.F.rows()), arrays_mib);
  MeshData md;
  md.V = mesh.V;
  md.F = mesh.F;
  mesh = TriMesh{};

  struct Case {
    const char* label;
    const char* file;
    bool binary;
  };
  const Case cases[] = {{"PLY binary", "m.ply", true}, {"PLY ascii", "a.ply", false},
                        {"OBJ", "m.obj", false},       {"OFF", "m.off", false},
                        {"STL binary (welded)", "m.stl", true}, {"STL ascii (welded)", "a.stl", false}};
  std::printf("\n%-22s %9s %9s %9s %14s %8s\n", "format", "file MiB", "write s", "read s",
              "read peak MiB", "x arrays");
  for (const Case& c : cases) {
    const std::string p = (fs::path(dir) / c.file).string();
    auto t0 = std::chrono::steady_clock::now();
    write_mesh_data(p, md, {.binary = c.binary});
    const double write_s = seconds_since(t0);
    double read_s = 1e300;
    long peak_kib = 0;
    for (int r = 0; r < repeat; ++r) {
      const std::string cmd = "'" + std::string(argv[0]) + "' --read '" + p + "'";
      FILE* child = ::popen(cmd.c_str(), "r");
      double s = 0;
      long kib = 0;
      long long faces = 0;
      if (!child || std::fscanf(child, "%lf %ld %lld", &s, &kib, &faces) != 3 || ::pclose(child) != 0 ||
          faces != md.F.rows()) {
        std::fprintf(stderr, "%s: reading it back failed\n", p.c_str());
        return 1;
      }
      read_s = std::min(read_s, s);
      peak_kib = std::max(peak_kib, kib);
    }
    const double file_mib = static_cast<double>(fs::file_size(p)) / (1024.0 * 1024.0);
    std::printf("%-22s %9.1f %9.3f %9.3f %14.1f %8.2f\n", c.label, file_mib, write_s, read_s,
                peak_kib / 1024.0, peak_kib / 1024.0 / arrays_mib);
    std::fflush(stdout);
    if (!keep) fs::remove(p);
  }
  if (!keep) fs::remove_all(dir);
  else std::printf("files kept in %s\n", dir.c_str());
  return 0;
}
