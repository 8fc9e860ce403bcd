// Running a benchmark: load the meshes once, make each noisy input once (seeded, shared between
// experiments), then execute the runs in-process on `jobs` worker threads, largest first.
#include <omp.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>
#include <tuple>

#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise_bench/bench.h"
#include "meshdenoise_bench/peers.h"
#include "meshdenoise_tools/common.h"
#include "meshdenoise_tools/json.h"

namespace meshdenoise::tools::bench {

namespace fs = std::filesystem;

bool Case::operator<(const Case& o) const {
  return std::tie(mesh, published, level, direction, fraction, seed) <
         std::tie(o.mesh, o.published, o.level, o.direction, o.fraction, o.seed);
}

std::string level_text(const Case& c) { return c.published ? "published" : fmt(c.level, 3); }

std::string dim_value(Dim dim, const Experiment&, const Case& c, const MethodSpec& m) {
  switch (dim) {
    case Dim::Mesh: return c.mesh;
    case Dim::Level: return level_text(c);
    case Dim::Direction: return c.direction;
    case Dim::Method: return m.label;
  }
  return "";
}

namespace {

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

TriMesh procedural(const std::string& token) {
  // shape:NAME:PARAMETER
  const std::string spec = token.substr(6);
  const auto colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  const int p = colon == std::string::npos ? -1 : std::atoi(spec.substr(colon + 1).c_str());
  try {
    if (name == "cube") return cube(p > 0 ? p : 12);
    if (name == "cad_part") return cad_part(p > 0 ? p : 40);
    if (name == "icosphere") return icosphere(p >= 0 ? p : 4);
    if (name == "plane") return plane_grid(p > 0 ? p : 32);
  } catch (const InvalidParameterError& e) {
    throw UsageError("mesh '" + token + "': " + e.what());
  }
  throw UsageError("mesh '" + token + "': unknown shape (cube, cad_part, icosphere, plane)");
}

// data/folder/name.{obj,off,ply,stl}; folder "" for names that carry theirs ("scans/angel").
std::string find_clean(const std::string& data, const std::string& name, const std::string& folder) {
  const std::string rel = folder.empty() ? name : folder + "/" + name;
  for (const char* ext : {".obj", ".off", ".ply", ".stl"}) {
    const fs::path p = fs::path(data) / (rel + ext);
    if (fs::exists(p)) return p.string();
  }
  throw IoError("mesh '" + name + "': no " + rel + ".{obj,off,ply,stl} in data folder '" + data + "'");
}

std::string kind_of(const Manifest& m, const std::string& mesh) {
  const std::string base = mesh_base_name(mesh);
  const auto it = m.kind.find(base);
  if (it != m.kind.end()) return it->second;
  if (mesh.rfind("shape:", 0) == 0) return base == "icosphere" ? "smooth" : "cad";
  throw UsageError("manifest '" + m.path + "': mesh '" + base +
                   "' is in neither the cad nor the smooth list (needed for preset=kind)");
}

// Relative cost of a run, for largest-first scheduling (measured roughly on fandisk).
double cost(const Run& r, const Results& res) {
  const MethodSpec& spec = res.effective[r.experiment].methods[r.method];
  const std::string& m = spec.method;
  const double w = !spec.peer.empty() ? 0.2
                   : m == "aso" ? 1.0 : m == "rhm" ? 1.2 : m == "l0" ? 1.3 : m == "tv" ? 0.3 : 0.1;
  return w * static_cast<double>(res.cases[r.case_index].clean->F.rows());
}

}  // namespace

Results run_benchmark(const Manifest& manifest, const RunSettings& settings) {
  Results res;
  res.manifest = &manifest;
  res.settings = settings;
  const auto start = std::chrono::steady_clock::now();

  for (std::size_t i = 0; i < manifest.experiments.size(); ++i) {
    Experiment e = manifest.experiments[i];
    const bool selected = settings.only.empty() ||
        std::find(settings.only.begin(), settings.only.end(), e.name) != settings.only.end();
    if (settings.quick) {
      if (e.quick_meshes) e.meshes = *e.quick_meshes;
      if (e.quick_levels) e.levels = *e.quick_levels;
      if (e.quick_seeds) e.seeds = *e.quick_seeds;
    }
    if (!settings.sheets) e.sheets = false;
    res.effective.push_back(e);
    if (selected && (!settings.quick || e.has_quick)) res.experiments.push_back(static_cast<int>(i));
  }
  for (const auto& name : settings.only)
    if (std::none_of(manifest.experiments.begin(), manifest.experiments.end(),
                     [&](const Experiment& e) { return e.name == name; }))
      throw UsageError("--only: manifest '" + manifest.path + "' has no experiment '" + name + "'");
  if (res.experiments.empty())
    throw UsageError("manifest '" + manifest.path + "': no experiment selected" +
                     (settings.quick ? " (none has a quick subset)" : ""));

  // Clean meshes, once each.
  std::map<std::string, std::pair<std::shared_ptr<const TriMesh>, std::shared_ptr<const TriMesh>>> meshes;
  auto load = [&](const std::string& token) {
    auto it = meshes.find(token);
    if (it != meshes.end()) return it->second;
    std::shared_ptr<const TriMesh> clean, noisy;
    if (token.rfind("shape:", 0) == 0) {
      clean = std::make_shared<const TriMesh>(procedural(token));
    } else if (token.rfind("scans/", 0) == 0) {
      // A raw scan: no ground truth, so the run's metrics are left NaN (sheets only).
      noisy = std::make_shared<const TriMesh>(read_mesh(find_clean(settings.data_dir, token, "")));
      clean = noisy;
    } else if (token.rfind("pairs/", 0) == 0) {
      const fs::path dir = fs::path(settings.data_dir) / token;
      clean = std::make_shared<const TriMesh>(read_mesh((dir / "clean.obj").string()));
      noisy = std::make_shared<const TriMesh>(read_mesh((dir / "noisy.obj").string()));
      if (noisy->V.rows() != clean->V.rows() || noisy->F != clean->F)
        throw MismatchError("pair '" + dir.string() + "': noisy and clean do not share connectivity");
    } else {
      clean = std::make_shared<const TriMesh>(read_mesh(find_clean(settings.data_dir, token, "clean")));
    }
    return meshes[token] = {clean, noisy};
  };

  std::map<Case, int> case_index;
  for (const int ei : res.experiments) {
    const Experiment& e = res.effective[ei];
    for (const auto& token : e.meshes) {
      const auto [clean, published] = load(token);
      const std::string kind = kind_of(manifest, token);
      for (const double level : published ? std::vector<double>{NAN} : e.levels)
        for (const auto& dir : published ? std::vector<std::string>{clean == published ? "scan" : "published"}
                                         : e.directions)
          for (const auto seed : published ? std::vector<std::uint64_t>{0} : e.seeds) {
            Case c;
            c.mesh = token;
            c.published = static_cast<bool>(published);
            c.truth = clean != published;
            c.level = published ? 0 : level;
            c.direction = dir;
            c.fraction = published ? 1 : e.fraction;
            c.seed = seed;
            auto it = case_index.find(c);
            if (it == case_index.end()) {
              c.clean = clean;
              c.kind = kind;
              if (published) {
                c.noisy = published;
              } else {
                NoiseOptions o;
                o.level = level;
                o.direction = dir == "random" ? NoiseDirection::Random : NoiseDirection::Normal;
                o.fraction = c.fraction;
                o.seed = seed;
                try {
                  o.validate();
                } catch (const InvalidParameterError& err) {
                  throw UsageError("experiment " + e.name + ": noise level " + fmt(level) + ": " + err.what());
                }
                c.noisy = std::make_shared<const TriMesh>(TriMesh{add_noise(clean->V, clean->F, o), clean->F});
              }
              it = case_index.emplace(c, static_cast<int>(res.cases.size())).first;
              res.cases.push_back(c);
            }
            const bool first_seed = published || seed == e.seeds.front();
            for (std::size_t m = 0; m < e.methods.size(); ++m) {
              Run r;
              r.experiment = ei;
              r.case_index = it->second;
              r.method = static_cast<int>(m);
              r.keep_result = e.sheets && first_seed;
              res.runs.push_back(std::move(r));
            }
          }
    }
  }

  // Peers that cannot run here are left out, each with one line saying why.
  auto peer_of = [&](const Run& r) -> const std::string& {
    return res.effective[r.experiment].methods[r.method].peer;
  };
  std::map<std::string, int> skipped;  // peer -> index into res.skipped, -1 when it runs
  std::erase_if(res.runs, [&](const Run& r) {
    const std::string& peer = peer_of(r);
    if (peer.empty()) return false;
    auto it = skipped.find(peer);
    if (it == skipped.end()) {
      const std::string why = peer_missing(peer_info(peer));
      it = skipped.emplace(peer, why.empty() ? -1 : static_cast<int>(res.skipped.size())).first;
      if (!why.empty()) {
        res.skipped.push_back({peer, why, 0});
        std::fprintf(stderr, "meshdenoise bench: peer %s skipped: %s\n", peer.c_str(), why.c_str());
      }
    }
    if (it->second < 0) return false;
    ++res.skipped[it->second].runs;
    return true;
  });
  if (res.runs.empty()) throw UsageError("manifest '" + manifest.path + "': every selected run was skipped");

  // Options are built up front so that a bad parameter stops the benchmark before it starts.
  std::vector<MethodOptions> options(res.runs.size());
  std::vector<Params> peer_params(res.runs.size());
  for (std::size_t i = 0; i < res.runs.size(); ++i) {
    const Run& r = res.runs[i];
    const Experiment& e = res.effective[r.experiment];
    const std::string context = "experiment " + e.name + " method " + e.methods[r.method].label;
    if (!peer_of(r).empty())
      peer_params[i] = peer_parameters(peer_info(peer_of(r)), e.methods[r.method].params, context);
    else
      options[i] = build_method(e.methods[r.method], res.cases[r.case_index].kind, context);
  }
  // Exchange files of the peers in other processes: one folder per input, removed at the end.
  const fs::path scratch = fs::temp_directory_path() /
                           ("meshdenoise-bench-" + std::to_string(static_cast<long>(getpid())));

  std::vector<int> order(res.runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return cost(res.runs[a], res) > cost(res.runs[b], res);
  });

  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{0};
  std::mutex print_mutex;
  const int total = static_cast<int>(res.runs.size());
  auto worker = [&]() {
    omp_set_num_threads(settings.threads);  // per thread: the library's parallel loops
    for (std::size_t k; (k = next++) < order.size();) {
      Run& r = res.runs[order[k]];
      const Case& c = res.cases[r.case_index];
      const Experiment& e = res.effective[r.experiment];
      try {
        const std::string& peer = e.methods[r.method].peer;
        Vertices V;
        if (!peer.empty()) {
          const PeerInfo& info = peer_info(peer);
          PeerRun out = run_peer(info, peer_params[order[k]], *c.noisy,
                                 (scratch / ("case-" + std::to_string(r.case_index))).string());
          r.cpu_seconds = out.cpu_seconds;  // the filter call's, as the peer's runner measured it
          r.seconds = out.seconds;
          JsonObject j;
          j.add("peer", peer);
          for (const auto& [key, value] : peer_params[order[k]]) j.add(key, std::stod(value));
          r.parameters_json = j.str();
          V = std::move(out.V);
        } else {
          const double cpu0 = thread_cpu_seconds();
          DenoiseResult out = denoise(*c.noisy, options[order[k]]);
          r.cpu_seconds = thread_cpu_seconds() - cpu0;
          r.seconds = out.seconds;
          r.seconds_normals = out.seconds_normals;
          r.seconds_vertices = out.seconds_vertices;
          r.iterations = out.iterations;
          r.parameters_json = method_parameters_json(options[order[k]]).str();
          V = std::move(out.V);
        }
        if (c.truth) {
          const NormalError ne = normal_error(V, c.clean->V, c.clean->F);
          const VertexError ve = vertex_error(TriMesh{V, c.clean->F}, *c.clean);
          r.msae = ne.msae;
          r.mean_angle_deg = ne.mean_angle_deg;
          r.flipped = ne.flipped;
          r.ev2 = ve.ev2;
          r.ev2_bbox = ve.ev2_bbox;
        } else {
          r.msae = r.mean_angle_deg = r.ev2 = r.ev2_bbox = NAN;
        }
        if (r.keep_result) r.V = std::move(V);
      } catch (const std::exception& ex) {
        r.error = ex.what();
      }
      r.done = true;
      const int n = ++finished;
      if (settings.progress) {
        std::lock_guard<std::mutex> lock(print_mutex);
        if (r.error.empty())
          std::fprintf(stderr, "[%d/%d] %s %s %s %s seed %llu %s: MSAE %.4g e-3, E_v,2/bbox %.4g e-3, %.2f s\n",
                       n, total, e.name.c_str(), c.mesh.c_str(), level_text(c).c_str(),
                       c.direction.c_str(), static_cast<unsigned long long>(c.seed),
                       e.methods[r.method].label.c_str(), r.msae * 1e3, r.ev2_bbox * 1e3, r.seconds);
        else
          std::fprintf(stderr, "[%d/%d] %s %s %s: FAILED: %s\n", n, total, e.name.c_str(),
                       c.mesh.c_str(), e.methods[r.method].label.c_str(), r.error.c_str());
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, settings.jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  std::error_code ec;
  fs::remove_all(scratch, ec);
  res.wall_seconds = seconds_since(start);
  return res;
}

}  // namespace meshdenoise::tools::bench
