// Helpers shared by the benchmark programs.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshdenoise/io.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"

namespace meshdenoise::bench_support {

/// A field of /proc/self/status in KiB ("VmHWM:" peak resident set, "VmRSS:" current), or -1.
inline long status_kib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(in, line))
    if (line.compare(0, n, key) == 0) return std::stol(line.substr(n));
  return -1;
}

/// The non-empty fields of s between separators.
inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// FNV-1a over the bytes of V: equal digests mean the same bits, for practical purposes.
inline std::uint64_t digest(const Vertices& V) {
  std::uint64_t h = 1469598103934665603ull;
  const auto* p = reinterpret_cast<const unsigned char*>(V.data());
  for (size_t i = 0; i < static_cast<size_t>(V.size()) * sizeof(double); ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

/// DATA/clean/NAME.{obj,off,ply}, read; throws std::runtime_error naming it when none exists.
inline TriMesh read_clean(const std::string& data, const std::string& name) {
  for (const char* ext : {".obj", ".off", ".ply"}) {
    const std::filesystem::path p = std::filesystem::path(data) / "clean" / (name + ext);
    if (std::filesystem::exists(p)) return read_mesh(p.string());
  }
  throw std::runtime_error("no mesh " + name + " in " + data + "/clean");
}

/// The faces reached first by a breadth-first walk over shared vertices from face #F/2,
/// reindexed (the corpus's patches: NAME@N).
inline TriMesh patch(const TriMesh& m, int faces) {
  const int nf = static_cast<int>(m.F.rows());
  if (faces >= nf) return m;
  return connected_patch(m.V, m.F, build_topology(m.F, static_cast<int>(m.V.rows())), nf / 2, faces);
}

/// A corpus mesh by name: a clean mesh's file stem in DATA/clean, or gen-cube, gen-icosphere,
/// gen-cad_part, gen-plane (generated at a size comparable to the small shared meshes);
/// NAME@N is patch(NAME, N).
inline TriMesh load_corpus_mesh(const std::string& data, const std::string& name) {
  const auto at = name.find('@');
  if (at != std::string::npos)
    return patch(load_corpus_mesh(data, name.substr(0, at)), std::stoi(name.substr(at + 1)));
  if (name == "gen-cube") return cube(10);
  if (name == "gen-icosphere") return icosphere(3);
  if (name == "gen-cad_part") return cad_part(20);
  if (name == "gen-plane") return plane_grid(40);
  return read_clean(data, name);
}

/// A held-out or corpus input of auto_eval and auto_select, from its spec:
/// pair:NAME-LEVEL (DATA/pairs/NAME-LEVEL), noise:MESH:LEVEL:SEED (normal-direction noise on
/// DATA/clean/MESH.*), impulsive:MESH:LEVEL:FRACTION:SEED (the same on a random FRACTION of the
/// vertices), corpus:MESH:LEVEL:normal|random:FRACTION:SEED (MESH as load_corpus_mesh) or subdiv:MESH:LEVEL:S:SEED (MESH midpoint-subdivided S times first,
/// bench_scaling's recipe).
struct Input {
  std::string mesh, kind;  // kind: the spec's first field
  double level = 0;
  double fraction = 1;  // share of the vertices the noise moved (impulsive, corpus)
  int seed = 0;
  TriMesh clean, noisy;
};

inline Input load_input(const std::string& data, const std::string& spec) {
  const auto p = split(spec, ':');
  Input in;
  in.kind = p.at(0);
  if (in.kind == "pair") {
    const auto dash = p.at(1).rfind('-');
    in.mesh = p[1].substr(0, dash);
    in.level = std::stod(p[1].substr(dash + 1));
    const std::filesystem::path dir = std::filesystem::path(data) / "pairs" / p[1];
    in.clean = read_mesh((dir / "clean.obj").string());
    in.noisy = read_mesh((dir / "noisy.obj").string());
    return in;
  }
  in.mesh = p.at(1);
  in.level = std::stod(p.at(2));
  NoiseOptions o;
  o.level = in.level;
  if (in.kind == "noise") {
    in.clean = read_clean(data, in.mesh);
    in.seed = std::stoi(p.at(3));
  } else if (in.kind == "impulsive") {
    in.clean = read_clean(data, in.mesh);
    o.fraction = in.fraction = std::stod(p.at(3));
    in.seed = std::stoi(p.at(4));
  } else if (in.kind == "subdiv") {
    in.clean = read_clean(data, in.mesh);
    for (int k = std::stoi(p.at(3)); k > 0; --k) in.clean = subdivide_midpoint(in.clean);
    in.seed = std::stoi(p.at(4));
  } else if (in.kind == "corpus") {
    in.clean = load_corpus_mesh(data, in.mesh);
    o.direction = p.at(3) == "random" ? NoiseDirection::Random : NoiseDirection::Normal;
    o.fraction = in.fraction = std::stod(p.at(4));
    in.seed = std::stoi(p.at(5));
  } else {
    throw std::runtime_error("unknown input kind in '" + spec + "'");
  }
  o.seed = static_cast<std::uint64_t>(in.seed);
  in.noisy = TriMesh{add_noise(in.clean.V, in.clean.F, o), in.clean.F};
  return in;
}

// main() of a bench tool: runs `run`, and a bad setting or input ends the run with
// "TOOL: error: message" and exit code 1, not std::terminate.
inline int guarded_main(const char* tool, int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return 1;
  }
}

}  // namespace meshdenoise::bench_support
