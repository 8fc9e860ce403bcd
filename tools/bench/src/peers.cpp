// The peer table (names, documented defaults, ranges), parameter checking, availability probes
// and the connectivity check. The runners are peer_cgal.cpp (in-process) and peer_process.cpp
// (Python driver, meshlabserver).
#include "meshdenoise_bench/peers.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "meshdenoise/errors.h"
#include "meshdenoise_tools/common.h"

namespace meshdenoise::tools::bench {

namespace fs = std::filesystem;

const std::vector<PeerInfo>& peers() {
  static const std::vector<PeerInfo> table = {
      {"cgal-bilateral", "cgal", "CGAL::bilateral_smooth_point_set (Point_set_processing_3)",
       "libcgal-dev",
       "sharpness_angle: the function's documented default; k and the iteration count: the CGAL "
       "manual's example (bilateral_smooth_point_set_example.cpp), the API has no default",
       {{"k", "k", true, 120, 2, 1000, "neighbours of the implicit surface patch fit"},
        {"sharpness-angle", "sharpness_angle", false, 30, 1, 89, "degrees; larger is smoother"},
        {"iterations", "iterations", true, 3, 1, 200,
         "calls of the function; vertex normals from the faces before each"}}},
      {"cgal-smooth-shape", "cgal", "CGAL::Polygon_mesh_processing::smooth_shape", "libcgal-dev",
       "number_of_iterations: the documented default; time: the CGAL manual's example "
       "(shape_smoothing_example.cpp, which also fixes the border vertices), the API has no default",
       {{"time", "time", false, 1e-4, 1e-9, 10, "time step of the curvature flow (mesh units^2)"},
        {"iterations", "number_of_iterations", true, 1, 1, 1000, "implicit steps"}}},
      {"open3d-taubin", "open3d", "open3d.geometry.TriangleMesh.filter_smooth_taubin",
       "python3-open3d", "Open3D 0.16 API documentation (the signature's defaults)",
       {{"iterations", "number_of_iterations", true, 1, 1, 10000, "lambda/mu pairs"},
        {"lambda", "lambda_filter", false, 0.5, 0.01, 1, "shrinking step"},
        {"mu", "mu", false, -0.53, -1, -0.01, "inflating step"}}},
      {"open3d-laplacian", "open3d", "open3d.geometry.TriangleMesh.filter_smooth_laplacian",
       "python3-open3d", "Open3D 0.16 API documentation (the signature's defaults)",
       {{"iterations", "number_of_iterations", true, 1, 1, 10000, "Laplacian steps"},
        {"lambda", "lambda_filter", false, 0.5, 0.01, 1, "step (inverse-distance weights)"}}},
      {"open3d-simple", "open3d", "open3d.geometry.TriangleMesh.filter_smooth_simple",
       "python3-open3d", "Open3D 0.16 API documentation (the signature's defaults)",
       {{"iterations", "number_of_iterations", true, 1, 1, 10000, "neighbour-average steps"}}},
      {"vtk-sinc", "vtk", "vtkWindowedSincPolyDataFilter, FeatureEdgeSmoothing off",
       "python3-vtk9", "VTK 9.1 class defaults (vtkWindowedSincPolyDataFilter)",
       {{"iterations", "NumberOfIterations", true, 20, 1, 1000, "degree of the filter polynomial"},
        {"pass-band", "PassBand", false, 0.1, 1e-5, 2, "pass band; smaller is smoother"}}},
      {"vtk-sinc-features", "vtk", "vtkWindowedSincPolyDataFilter, FeatureEdgeSmoothing on",
       "python3-vtk9", "VTK 9.1 class defaults (vtkWindowedSincPolyDataFilter)",
       {{"iterations", "NumberOfIterations", true, 20, 1, 1000, "degree of the filter polynomial"},
        {"pass-band", "PassBand", false, 0.1, 1e-5, 2, "pass band; smaller is smoother"},
        {"feature-angle", "FeatureAngle", false, 45, 0, 180, "degrees: a sharper edge is a feature"},
        {"edge-angle", "EdgeAngle", false, 15, 0, 180, "degrees: a feature polyline bending more "
                                                        "is a corner"}}},
      {"meshlab-twostep", "meshlab", "MeshLab 2020.09 'TwoStep Smooth' (filter_unsharp)",
       "meshlab xvfb", "MeshLab 2020.09 filter defaults (filter_unsharp, TwoStep Smooth)",
       {{"steps", "stepSmoothNum", true, 3, 1, 1000, "normal smoothing + vertex fitting rounds"},
        {"feature-angle", "normalThr", false, 60, 0, 90, "degrees: normals closer are averaged"},
        {"normal-steps", "stepNormalNum", true, 20, 1, 1000, "normal smoothing iterations"},
        {"fit-steps", "stepFitNum", true, 20, 1, 1000, "vertex fitting iterations"}}},
      {"meshlab-taubin", "meshlab", "MeshLab 2020.09 'Taubin Smooth' (filter_unsharp)",
       "meshlab xvfb", "MeshLab 2020.09 filter defaults (filter_unsharp, Taubin Smooth)",
       {{"lambda", "lambda", false, 0.5, 0.01, 1, "shrinking step"},
        {"mu", "mu", false, -0.53, -1, -0.01, "inflating step"},
        {"steps", "stepSmoothNum", true, 10, 1, 10000, "lambda/mu pairs"}}},
  };
  return table;
}

const PeerInfo& peer_info(const std::string& name) {
  std::string names;
  for (const PeerInfo& p : peers()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + std::string(p.name);
  }
  throw UsageError("peer '" + name + "' is not one of " + names);
}

Params peer_parameters(const PeerInfo& peer, const Params& given, const std::string& context) {
  Params out;
  for (const PeerParameter& p : peer.parameters) out.emplace_back(p.name, fmt(p.value, 6));
  for (const auto& [key, text] : given) {
    const PeerParameter* p = nullptr;
    std::string names;
    for (const PeerParameter& q : peer.parameters) {
      if (key == q.name) p = &q;
      names += (names.empty() ? "" : ", ") + std::string(q.name);
    }
    const std::string what = context + ": peer " + peer.name + " parameter '" + key + "'";
    if (!p) throw UsageError(what + " is not one of " + names);
    std::size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(text, &used);
    } catch (...) {
      used = 0;
    }
    if (used != text.size() || !std::isfinite(v)) throw UsageError(what + ": '" + text + "' is not a number");
    if (p->integer && v != std::floor(v)) throw UsageError(what + ": '" + text + "' is not an integer");
    if (v < p->min || v > p->max)
      throw UsageError(what + ": " + text + " is outside [" + fmt(p->min) + ", " + fmt(p->max) + "]");
    for (auto& [k, value] : out)
      if (k == key) value = text;
  }
  return out;
}

double peer_value(const Params& parameters, const std::string& key) {
  for (const auto& [k, v] : parameters)
    if (k == key) return std::stod(v);
  throw Error("peer parameter '" + key + "' missing");
}

void check_same_connectivity(const TriMesh& input, const TriMesh& out, const std::string& peer) {
  const std::string who = "peer " + peer + ": ";
  if (out.V.rows() != input.V.rows())
    throw MismatchError(who + "returned " + std::to_string(out.V.rows()) + " vertices for " +
                        std::to_string(input.V.rows()));
  if (out.F.rows() != input.F.rows())
    throw MismatchError(who + "returned " + std::to_string(out.F.rows()) + " faces for " +
                        std::to_string(input.F.rows()));
  for (Eigen::Index f = 0; f < input.F.rows(); ++f)
    if (out.F.row(f) != input.F.row(f))
      throw MismatchError(who + "face " + std::to_string(f) + " differs from the input's (vertex "
                          "order or connectivity changed)");
  if (!out.V.allFinite()) throw MismatchError(who + "returned non-finite coordinates");
}

std::string peer_python() {
  const char* env = std::getenv("MESHDENOISE_PEER_PYTHON");
  return env && *env ? env : "/usr/bin/python3";
}

std::string peers_dir() {
  const char* env = std::getenv("MESHDENOISE_PEERS_DIR");
  return env && *env ? env : MESHDENOISE_BENCH_PEERS_DIR;
}

namespace {

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const auto end = std::min(dirs.find(':', start), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(start, end - start)) / program;
    std::error_code ec;
    if (end > start && fs::is_regular_file(candidate, ec) &&
        (fs::status(candidate, ec).permissions() & fs::perms::owner_exec) != fs::perms::none)
      return true;
    start = end + 1;
  }
  return false;
}

std::string probe(const std::string& tool) {
  if (tool == "cgal") return "";  // built in (CGAL is a required dependency)
  if (tool == "meshlab") {
    if (!on_path("meshlabserver")) return "meshlabserver is not on PATH (Debian package meshlab)";
    if (!on_path("xvfb-run")) return "xvfb-run is not on PATH (Debian package xvfb)";
    return "";
  }
  const std::string python = peer_python();
  if (!fs::exists(python)) return "the Python interpreter '" + python + "' does not exist";
  const std::string driver = (fs::path(peers_dir()) / "peer_driver.py").string();
  if (!fs::exists(driver)) return "the driver '" + driver + "' does not exist";
  const std::string module = tool == "open3d" ? "open3d (Debian package python3-open3d)"
                                              : "vtk (Debian package python3-vtk9)";
  const std::string command = "'" + python + "' '" + driver + "' check " + tool + " >/dev/null 2>&1";
  return std::system(command.c_str()) == 0 ? "" : "Python module " + module + " is not importable by " + python;
}

}  // namespace

std::string peer_missing(const PeerInfo& peer) {
  static std::mutex mutex;
  static std::map<std::string, std::string> known;  // tool + interpreter -> reason
  std::lock_guard<std::mutex> lock(mutex);
  const std::string key = std::string(peer.tool) + "|" + peer_python() + "|" + peers_dir() + "|" +
                          (std::getenv("PATH") ? std::getenv("PATH") : "");
  auto it = known.find(key);
  if (it == known.end()) it = known.emplace(key, probe(peer.tool)).first;
  return it->second;
}

PeerRun run_peer(const PeerInfo& peer, const Params& parameters, const TriMesh& noisy,
                 const std::string& scratch) {
  PeerRun out;
  if (std::string(peer.tool) == "cgal") {
    out = run_cgal_peer(peer, parameters, noisy);
  } else {
    out = run_process_peer(peer, parameters, noisy, scratch);
  }
  check_same_connectivity(noisy, TriMesh{out.V, out.F}, peer.name);
  return out;
}

}  // namespace meshdenoise::tools::bench
