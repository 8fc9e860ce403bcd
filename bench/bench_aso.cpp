// ASO pipeline benchmark without I/O: bunny-0.2 (69K faces) and a ~1.1M-face mesh made by
// midpoint-subdividing it twice. Prints per-stage seconds and peak resident memory.
//   bench_aso [--data DIR] [google-benchmark flags]
// The 1.1M case is the easy one: it subdivides the *noisy* bunny, so the noise sits at the
// coarse scale and every group of four child faces is coplanar; ASO converges in about 18 ALM
// iterations there. A scan has its noise at the finest scale and runs all 70: bench_scaling
// measures that case (clean bunny subdivided, then noise), per stage and size.
#include <benchmark/benchmark.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "meshdenoise/denoise.h"
#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "bench_support.h"
#include "meshdenoise_tools/huge_page_malloc.h"

using namespace meshdenoise;
namespace fs = std::filesystem;

namespace {

std::string g_data = MESHDENOISE_DATA_DIR;


const TriMesh* bunny() {
  static TriMesh mesh;
  static bool loaded = false;
  if (!loaded) {
    const fs::path p = fs::path(g_data) / "pairs/bunny-0.2/noisy.obj";
    if (!fs::exists(p)) return nullptr;
    mesh = read_mesh(p.string());
    loaded = true;
  }
  return &mesh;
}

void run(benchmark::State& state, const TriMesh& mesh, const AsoOptions& o) {
  DenoiseResult r;
  for (auto _ : state) {
    r = denoise(mesh, o);
    benchmark::DoNotOptimize(r.V.data());
  }
  state.counters["faces"] = static_cast<double>(mesh.F.rows());
  state.counters["s_total"] = r.seconds;
  state.counters["s_normals"] = r.seconds_normals;
  state.counters["s_vertices"] = r.seconds_vertices;
  state.counters["alm_iters"] = r.iterations;
  state.counters["peak_MiB"] = bench_support::status_kib("VmHWM:") / 1024.0;
}

void BM_AsoBunny(benchmark::State& state, const char* preset) {
  const TriMesh* m = bunny();
  if (!m) {
    state.SkipWithError("bunny-0.2 not found; pass --data DIR");
    return;
  }
  run(state, *m, AsoOptions::preset(preset));
}

void BM_AsoMillionFaces(benchmark::State& state) {
  const TriMesh* m = bunny();
  if (!m) {
    state.SkipWithError("bunny-0.2 not found; pass --data DIR");
    return;
  }
  static const TriMesh big = subdivide_midpoint(subdivide_midpoint(*m));
  run(state, big, AsoOptions::preset("smooth"));
}

// The demo's input: cad_part with noise 0.3 x mean edge length along the normals, seed 1.
void BM_AsoCadPart(benchmark::State& state) {
  TriMesh m = cad_part();
  NoiseOptions n;
  n.level = 0.3;
  m.V = add_noise(m.V, m.F, n);
  run(state, m, AsoOptions::preset("cad"));
}

}  // namespace

BENCHMARK_CAPTURE(BM_AsoBunny, smooth, "smooth")->Unit(benchmark::kSecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_AsoBunny, cad, "cad")->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_AsoCadPart)->Unit(benchmark::kSecond)->Iterations(3);
BENCHMARK(BM_AsoMillionFaces)->Unit(benchmark::kSecond)->Iterations(1);

int main(int argc, char** argv) {
  meshdenoise::tools::restart_with_huge_page_malloc(argv);  // as the CLI runs
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--data") == 0) {
      g_data = argv[i + 1];
      for (int j = i; j + 2 < argc; ++j) argv[j] = argv[j + 2];
      argc -= 2;
      break;
    }
  benchmark::AddCustomContext("heap", meshdenoise::tools::heap_pages());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
