// The benchmark's peers (meshdenoise_bench/peers.h): the peer table, parameter checking, manifest
// entries `peer=NAME`, the connectivity check, the CGAL runners on generated shapes, the process
// runner against a fake driver that breaks the connectivity, and the skip of a missing peer.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "meshdenoise/errors.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise_bench/bench.h"
#include "meshdenoise_bench/peers.h"
#include "meshdenoise_tools/common.h"

namespace fs = std::filesystem;
namespace bench = meshdenoise::tools::bench;
using meshdenoise::MismatchError;
using meshdenoise::TriMesh;
using meshdenoise::tools::UsageError;

namespace {

class Peers : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("meshdenoise-peers-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    unsetenv("MESHDENOISE_PEER_PYTHON");
    unsetenv("MESHDENOISE_PEERS_DIR");
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string error_of(const std::string& text) const {
    try {
      bench::read_manifest(write("bad.txt", text));
    } catch (const UsageError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
  }
  static TriMesh noisy_cube() {
    TriMesh m = meshdenoise::cube(6);
    meshdenoise::NoiseOptions o;
    o.level = 0.3;
    o.seed = 7;
    m.V = meshdenoise::add_noise(m.V, m.F, o);
    return m;
  }
  fs::path dir_;
};

TEST_F(Peers, TableIsWellFormed) {
  std::set<std::string> names;
  for (const bench::PeerInfo& p : bench::peers()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_TRUE(std::set<std::string>({"cgal", "open3d", "vtk", "meshlab"}).count(p.tool)) << p.name;
    ASSERT_FALSE(p.parameters.empty()) << p.name;
    for (const auto& q : p.parameters) {
      EXPECT_LE(q.min, q.value) << p.name << " " << q.name;
      EXPECT_LE(q.value, q.max) << p.name << " " << q.name;
      if (q.integer) EXPECT_EQ(q.value, std::floor(q.value)) << p.name << " " << q.name;
    }
    // The defaults pass their own check.
    EXPECT_EQ(bench::peer_parameters(p, {}, "t").size(), p.parameters.size());
  }
  EXPECT_EQ(names.size(), 9u);
  EXPECT_EQ(bench::peer_info("cgal-bilateral").tool, std::string("cgal"));
}

TEST_F(Peers, ParametersAreFilledAndChecked) {
  const bench::PeerInfo& p = bench::peer_info("cgal-bilateral");
  const bench::Params full = bench::peer_parameters(p, {{"iterations", "5"}}, "ctx");
  ASSERT_EQ(full.size(), 3u);
  EXPECT_EQ(full[0], (std::pair<std::string, std::string>{"k", "120"}));
  EXPECT_EQ(full[1], (std::pair<std::string, std::string>{"sharpness-angle", "30"}));
  EXPECT_EQ(full[2], (std::pair<std::string, std::string>{"iterations", "5"}));
  auto error = [&](const bench::Params& given) {
    try {
      bench::peer_parameters(p, given, "ctx");
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error({{"kk", "3"}}),
            "ctx: peer cgal-bilateral parameter 'kk' is not one of k, sharpness-angle, iterations");
  EXPECT_EQ(error({{"k", "2.5"}}), "ctx: peer cgal-bilateral parameter 'k': '2.5' is not an integer");
  EXPECT_EQ(error({{"k", "x"}}), "ctx: peer cgal-bilateral parameter 'k': 'x' is not a number");
  EXPECT_EQ(error({{"sharpness-angle", "90"}}),
            "ctx: peer cgal-bilateral parameter 'sharpness-angle': 90 is outside [1, 89]");
  try {
    bench::peer_info("cgal-nosuch");
    ADD_FAILURE();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'cgal-nosuch' is not one of cgal-bilateral, "), std::string::npos);
  }
}

TEST_F(Peers, ManifestEntries) {
  const bench::Manifest m = bench::read_manifest(write("m.txt",
      "experiment t\nkind tune\nmeshes shape:cube:4\n"
      "method BF peer=cgal-bilateral k=8,16 iterations=2\n"
      "method VS peer=vtk-sinc\n"
      "method ASO aso\n"));
  const auto& methods = m.experiments[0].methods;
  ASSERT_EQ(methods.size(), 5u);  // BF base + 2 grid points, VS, ASO
  EXPECT_TRUE(methods[0].implicit_base);
  EXPECT_EQ(methods[0].peer, "cgal-bilateral");
  EXPECT_EQ(methods[0].params, (bench::Params{{"iterations", "2"}}));
  EXPECT_EQ(methods[1].label, "BF k=8");
  EXPECT_EQ(methods[2].label, "BF k=16");
  EXPECT_EQ(methods[2].method, "cgal-bilateral");
  EXPECT_EQ(methods[2].params, (bench::Params{{"k", "16"}, {"iterations", "2"}}));
  EXPECT_EQ(methods[3].peer, "vtk-sinc");
  EXPECT_TRUE(methods[3].params.empty());
  EXPECT_EQ(methods[4].peer, "");

  const std::string bad = "experiment t\nmeshes shape:cube:4\n";
  EXPECT_NE(error_of(bad + "method X peer=nosuch\n").find("line 3: peer 'nosuch' is not one of"), std::string::npos);
  EXPECT_NE(error_of(bad + "method X peer=vtk-sinc alpha=3\n")
                .find("line 3: peer vtk-sinc parameter 'alpha' is not one of iterations, pass-band"),
            std::string::npos);
  EXPECT_NE(error_of(bad + "method X peer=open3d-taubin mu=0.5\n").find("0.5 is outside [-1, -0.01]"),
            std::string::npos);
  EXPECT_NE(error_of(bad + "method X peer\n").find("line 3: expected peer=NAME"), std::string::npos);
  EXPECT_NE(error_of(bad + "fraction 0\nmethod X aso\n").find("fraction must be in (0, 1]"), std::string::npos);
}

TEST_F(Peers, ConnectivityCheck) {
  const TriMesh in = meshdenoise::cube(2);
  TriMesh out = in;
  EXPECT_NO_THROW(bench::check_same_connectivity(in, out, "p"));
  out.F.row(3) = in.F.row(3).reverse();  // flipped winding
  EXPECT_THROW(bench::check_same_connectivity(in, out, "p"), MismatchError);
  out = in;
  out.F.row(0).swap(out.F.row(1));  // face order
  EXPECT_THROW(bench::check_same_connectivity(in, out, "p"), MismatchError);
  out = in;
  out.F.conservativeResize(in.F.rows() - 1, 3);
  EXPECT_THROW(bench::check_same_connectivity(in, out, "p"), MismatchError);
  out = in;
  out.V.conservativeResize(in.V.rows() + 1, 3);
  out.V.row(in.V.rows()).setZero();
  EXPECT_THROW(bench::check_same_connectivity(in, out, "p"), MismatchError);
  out = in;
  out.V(0, 0) = NAN;
  try {
    bench::check_same_connectivity(in, out, "p");
    ADD_FAILURE();
  } catch (const MismatchError& e) {
    EXPECT_EQ(std::string(e.what()), "peer p: returned non-finite coordinates");
  }
}

TEST_F(Peers, CgalRunnersKeepConnectivityAndSmooth) {
  const TriMesh noisy = noisy_cube();
  for (const char* name : {"cgal-bilateral", "cgal-smooth-shape"}) {
    const bench::PeerInfo& p = bench::peer_info(name);
    EXPECT_EQ(bench::peer_missing(p), "");
    bench::Params given;
    if (std::string(name) == "cgal-bilateral") given = {{"k", "12"}};
    const bench::PeerRun r = bench::run_peer(p, bench::peer_parameters(p, given, "t"), noisy, dir_.string());
    ASSERT_EQ(r.V.rows(), noisy.V.rows()) << name;
    EXPECT_EQ(r.F, noisy.F) << name;
    EXPECT_TRUE(r.V.allFinite()) << name;
    EXPECT_GT((r.V - noisy.V).norm(), 0) << name << " moved nothing";
    EXPECT_GE(r.seconds, 0) << name;
  }
  // k must be below the vertex count.
  const bench::PeerInfo& bf = bench::peer_info("cgal-bilateral");
  EXPECT_THROW(bench::run_peer(bf, bench::peer_parameters(bf, {{"k", "1000"}}, "t"), noisy, dir_.string()),
               meshdenoise::InvalidParameterError);
}

// A fake driver: for open3d-simple it writes the faces back in another order (the runner must
// refuse), for open3d-taubin the input unchanged with fixed times (the runner must pass them on).
TEST_F(Peers, ProcessRunnerChecksFacesAndReadsTimes) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  write("peer_driver.py",
        "import sys\n"
        "if sys.argv[1] == 'check': sys.exit(0)\n"
        "for line in sys.stdin:\n"
        "    peer, src, dst = line.rstrip('\\n').split('\\t')[:3]\n"
        "    data = open(src, 'rb').read()\n"
        "    head, body = data.split(b'end_header\\n', 1)\n"
        "    nv = int([l for l in head.split(b'\\n') if l.startswith(b'element vertex')][0].split()[2])\n"
        "    faces = body[nv * 24:]\n"
        "    rec = [faces[i:i + 13] for i in range(0, len(faces), 13)]\n"
        "    if peer == 'open3d-simple': rec[0], rec[1] = rec[1], rec[0]\n"
        "    open(dst, 'wb').write(head + b'end_header\\n' + body[:nv * 24] + b''.join(rec))\n"
        "    print('ok 0.5 0.4', flush=True)\n");
  setenv("MESHDENOISE_PEERS_DIR", dir_.c_str(), 1);
  const bench::PeerInfo& p = bench::peer_info("open3d-simple");
  ASSERT_EQ(bench::peer_missing(p), "");
  const TriMesh noisy = noisy_cube();
  try {
    bench::run_peer(p, bench::peer_parameters(p, {}, "t"), noisy, (dir_ / "scratch").string());
    ADD_FAILURE() << "no error";
  } catch (const MismatchError& e) {
    EXPECT_EQ(std::string(e.what()),
              "peer open3d-simple: face 0 differs from the input's (vertex order or connectivity changed)");
  }
  const bench::PeerInfo& t = bench::peer_info("open3d-taubin");
  const bench::PeerRun r = bench::run_peer(t, bench::peer_parameters(t, {}, "t"), noisy, (dir_ / "scratch").string());
  EXPECT_EQ(r.V, noisy.V);  // binary PLY keeps doubles exactly
  EXPECT_EQ(r.F, noisy.F);
  EXPECT_EQ(r.seconds, 0.5);
  EXPECT_EQ(r.cpu_seconds, 0.4);
}

TEST_F(Peers, MissingPeersAreSkippedWithAReason) {
  setenv("MESHDENOISE_PEER_PYTHON", "/nonexistent/python3", 1);
  EXPECT_EQ(bench::peer_missing(bench::peer_info("vtk-sinc")),
            "the Python interpreter '/nonexistent/python3' does not exist");
  const std::string path = getenv("PATH") ? getenv("PATH") : "";
  setenv("PATH", dir_.c_str(), 1);
  EXPECT_EQ(bench::peer_missing(bench::peer_info("meshlab-taubin")),
            "meshlabserver is not on PATH (Debian package meshlab)");
  const bench::Manifest m = bench::read_manifest(write("m.txt",
      "experiment t\nmeshes shape:cube:4\nmethod BF peer=cgal-bilateral k=8 iterations=1\n"
      "method T peer=open3d-taubin\nmethod L peer=open3d-laplacian\nmethod M peer=meshlab-taubin\n"));
  bench::RunSettings s;
  s.progress = false;
  s.sheets = false;
  testing::internal::CaptureStderr();
  const bench::Results r = bench::run_benchmark(m, s);
  const std::string err = testing::internal::GetCapturedStderr();
  setenv("PATH", path.c_str(), 1);
  ASSERT_EQ(r.runs.size(), 1u);  // only the CGAL peer ran
  EXPECT_EQ(r.runs[0].error, "");
  EXPECT_GT(r.runs[0].msae, 0);
  ASSERT_EQ(r.skipped.size(), 3u);
  EXPECT_EQ(r.skipped[0].peer, "open3d-taubin");
  EXPECT_EQ(r.skipped[0].runs, 1);
  EXPECT_EQ(r.skipped[2].reason, "meshlabserver is not on PATH (Debian package meshlab)");
  EXPECT_NE(err.find("meshdenoise bench: peer open3d-laplacian skipped: the Python interpreter "
                     "'/nonexistent/python3' does not exist"),
            std::string::npos)
      << err;
}

// A tune experiment with peers: the report puts defaults beside the best point, flags a best
// point on the edge of its grid (a two-value grid always has its best there) but not one at the
// end of the peer's own range, and lists the peer table.
TEST_F(Peers, TuneReportFlagsGridEdges) {
  const bench::Manifest m = bench::read_manifest(write("m.txt",
      "experiment t\nkind tune\nmeshes shape:cube:4\n"
      "method BF peer=cgal-bilateral k=4,8 iterations=1\n"
      "method SS peer=cgal-smooth-shape time=1e-3 iterations=1,1000\n"
      "method A aso\n"));
  bench::RunSettings s;
  s.progress = false;
  s.sheets = false;
  const bench::Results r = bench::run_benchmark(m, s);
  ASSERT_EQ(r.runs.size(), 7u);
  bench::write_reports(r, bench::aggregate(r), (dir_ / "out").string(), "test", {});
  std::ifstream in(dir_ / "out" / "README.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("(on the grid's edge: k="), std::string::npos) << md;
  // 1 and 1000 are the ends of smooth-shape's own iteration range: no edge, whichever wins.
  EXPECT_EQ(md.find("(on the grid's edge: iterations="), std::string::npos) << md;
  EXPECT_NE(md.find("| cgal-bilateral | CGAL::bilateral_smooth_point_set"), std::string::npos) << md;
  EXPECT_NE(md.find("ASO CPU s / CPU s"), std::string::npos) << md;
  EXPECT_NE(md.find("BF = `peer=cgal-bilateral k=4,8 iterations=1`"), std::string::npos) << md;
}

}  // namespace
