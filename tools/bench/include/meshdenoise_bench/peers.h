// Peers: other projects' smoothing filters run on the benchmark's inputs beside ours (manifest
// `method LABEL peer=NAME key=value...`, tools/bench/manifests/peers.txt). Each peer is optional:
// peer_missing() says why it cannot run here and the harness skips it with that line. Every run
// must give back the input's vertex count and face list unchanged (check_same_connectivity), and
// its seconds cover the filter call only, not I/O, interpreter start-up or imports.
//
// How each is run and timed:
// - cgal-*: in-process (peer_cgal.cpp, CGAL 5.5 from libcgal-dev), steady_clock around the
//   calls, one thread (Sequential_tag).
// - open3d-*, vtk-*: a long-lived /usr/bin/python3 tools/bench/peers/peer_driver.py per worker
//   thread (imports once); the driver times the filter call with time.perf_counter and reports it.
// - meshlab-*: meshlabserver under xvfb-run (one process per run, binary PLY in and out); its
//   seconds are the wall time of that process minus the fastest of three runs that load and save
//   the same mesh without a filter (meshlabserver reports no per-filter time); likewise its CPU
//   time (rusage of the process tree).
#pragma once

#include <string>
#include <vector>

#include "meshdenoise/mesh.h"
#include "meshdenoise_bench/bench.h"

namespace meshdenoise::tools::bench {

/// One parameter of a peer, in the peer's own terms.
struct PeerParameter {
  const char* name;     ///< manifest key, e.g. "sharpness-angle"
  const char* native;   ///< the peer's own name, e.g. "sharpness_angle"
  bool integer;         ///< integer-valued (else real)
  double value;         ///< default, as documented by the peer's project (see PeerInfo::defaults)
  double min, max;      ///< accepted range, inclusive
  const char* meaning;
};

struct PeerInfo {
  const char* name;      ///< "cgal-bilateral"
  const char* tool;      ///< "cgal", "open3d", "vtk", "meshlab": the runner
  const char* call;      ///< the filter, as its project names it
  const char* package;   ///< Debian package(s) providing it
  const char* defaults;  ///< where the defaults come from
  std::vector<PeerParameter> parameters;
};

/// Every peer the harness knows, in report order.
const std::vector<PeerInfo>& peers();
/// The peer called `name`; throws UsageError listing the known names.
const PeerInfo& peer_info(const std::string& name);

/// The peer's full parameter list: every parameter of the table in table order, the given
/// values in place of the defaults. Throws UsageError (prefixed by context) for an unknown key,
/// a value that is not a number (or not an integer), or one outside the range.
Params peer_parameters(const PeerInfo& peer, const Params& given, const std::string& context);

/// Why the peer cannot run on this machine ("python3-vtk9 is not installed ..."), or "" when it
/// can. Probes once per tool and remembers the answer. The Python interpreter is
/// $MESHDENOISE_PEER_PYTHON, else /usr/bin/python3; the driver folder $MESHDENOISE_PEERS_DIR,
/// else tools/bench/peers of the source tree.
std::string peer_missing(const PeerInfo& peer);

/// Throws MismatchError naming the peer unless `out` has the input's vertex count and the very
/// same face list (same faces, same order, same corner order), and only finite coordinates.
void check_same_connectivity(const TriMesh& input, const TriMesh& out, const std::string& peer);

struct PeerRun {
  Vertices V;            ///< #V x 3, the filtered positions in input order
  Faces F;               ///< #F x 3, the faces as the peer gave them back (checked)
  double seconds = 0;    ///< the filter call only (see the header comment)
  double cpu_seconds = 0;  ///< CPU time of the same span (for MeshLab: of the process tree,
                           ///< minus the baseline's), robust where the wall time waits on load
};

/// Runs the peer on `noisy` with the full parameter list from peer_parameters(). `scratch` is a
/// folder for exchange files (created; binary PLY in, PLY out), private to this input: files in
/// it are reused by later runs on the same input. Checks the result with
/// check_same_connectivity. Throws Error (IoError, MismatchError) when the peer fails.
PeerRun run_peer(const PeerInfo& peer, const Params& parameters, const TriMesh& noisy,
                 const std::string& scratch);

/// The in-process CGAL runners (peer_cgal.cpp).
PeerRun run_cgal_peer(const PeerInfo& peer, const Params& parameters, const TriMesh& noisy);
/// The Python-driver and meshlabserver runners (peer_process.cpp).
PeerRun run_process_peer(const PeerInfo& peer, const Params& parameters, const TriMesh& noisy,
                         const std::string& scratch);
/// $MESHDENOISE_PEER_PYTHON, else /usr/bin/python3.
std::string peer_python();
/// $MESHDENOISE_PEERS_DIR, else tools/bench/peers of the source tree.
std::string peers_dir();

/// Parameter value by manifest key from a full list (peer_parameters); throws Error if absent.
double peer_value(const Params& parameters, const std::string& key);

}  // namespace meshdenoise::tools::bench
