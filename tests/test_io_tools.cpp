// Files from other tools, and ours read by them: meshio (python3-meshio) and Open3D
// (python3-open3d) export samples inside the test run and read back what this project writes.
// Each test skips when Debian's python3 lacks the module.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "meshdenoise/io.h"
#include "meshdenoise/mesh_data.h"

using namespace meshdenoise;
namespace fs = std::filesystem;

namespace {

const char* const kPython = "/usr/bin/python3";

class IoTools : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("meshdenoise_iotools_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  bool has_module(const std::string& module) const {
    if (!fs::exists(kPython)) return false;
    const std::string cmd = std::string(kPython) + " -c 'import " + module + "' >/dev/null 2>&1";
    return std::system(cmd.c_str()) == 0;
  }
  // Runs a Python script in the folder; returns its stdout, fails the test on a non-zero exit.
  std::string python(const std::string& script) const {
    std::ofstream(path("script.py")) << script;
    const std::string cmd = "cd '" + dir_.string() + "' && " + kPython +
                            " script.py > stdout.txt 2> stderr.txt";
    const int status = std::system(cmd.c_str());
    std::ifstream out(path("stdout.txt")), err(path("stderr.txt"));
    std::stringstream o, e;
    o << out.rdbuf();
    e << err.rdbuf();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << e.str();
    return o.str();
  }
  fs::path dir_;
};

MeshData pyramid() {
  MeshData m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1;
  m.F.resize(6, 3);
  m.F << 0, 3, 2, 0, 2, 1, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4;  // the quad (0 3 2 1) fanned
  m.polygon_sizes = {4, 3, 3, 3, 3};
  return m;
}

}  // namespace

TEST_F(IoTools, MeshioFilesReadAndOursReadByMeshio) {
  if (!has_module("meshio")) GTEST_SKIP() << "python3-meshio not installed";
  python(R"(
import meshio, numpy as np
pts = np.array([[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0.5,0.5,1]], dtype=float)
mixed = meshio.Mesh(pts, [("quad", np.array([[0,1,2,3]])),
                          ("triangle", np.array([[0,1,4],[1,2,4],[2,3,4],[3,0,4]]))])
tris = meshio.Mesh(pts, [("triangle", np.array([[0,2,1],[0,3,2],[0,1,4],[1,2,4],[2,3,4],[3,0,4]]))])
meshio.write("m.obj", mixed)
meshio.write("mb.ply", mixed, binary=True)
meshio.write("ma.ply", mixed, binary=False)
meshio.write("m.off", tris)
meshio.write("mb.stl", tris, binary=True)
meshio.write("ma.stl", tris, binary=False)
)");
  for (const char* name : {"m.obj", "mb.ply", "ma.ply"}) {
    SCOPED_TRACE(name);
    const MeshData m = read_mesh_data(path(name));
    EXPECT_EQ(m.V, pyramid().V);
    EXPECT_EQ(m.polygon_sizes, (std::vector<int>{4, 3, 3, 3, 3}));
  }
  for (const char* name : {"m.off", "mb.stl", "ma.stl"}) {
    SCOPED_TRACE(name);
    const TriMesh m = read_mesh(path(name));
    EXPECT_EQ(m.V.rows(), 5);
    EXPECT_EQ(m.F.rows(), 6);
  }

  const MeshData ours = pyramid();
  write_mesh_data(path("o.obj"), ours);
  write_mesh_data(path("ob.ply"), ours, {.binary = true});
  write_mesh_data(path("oa.ply"), ours);
  MeshData triangles = ours;  // meshio's OFF reader takes triangles only
  triangles.polygon_sizes.clear();
  write_mesh_data(path("o.off"), triangles);
  write_mesh_data(path("ob.stl"), ours, {.binary = true});
  write_mesh_data(path("oa.stl"), ours);
  const std::string out = python(R"(
import meshio
for f in ["o.obj", "ob.ply", "oa.ply", "o.off", "ob.stl", "oa.stl"]:
    m = meshio.read(f)
    print(f, len(m.points), " ".join(f"{c.type}:{len(c.data)}" for c in m.cells))
)");
  for (const char* line : {"o.obj 5 quad:1 triangle:4\n", "ob.ply 5 quad:1 triangle:4\n",
                           "oa.ply 5 quad:1 triangle:4\n", "ob.stl 5 triangle:6\n",
                           "oa.stl 5 triangle:6\n", "o.off 5 triangle:6\n"})
    EXPECT_NE(out.find(line), std::string::npos) << line << "\n" << out;
}

TEST_F(IoTools, Open3dFilesReadAndOursReadByOpen3d) {
  if (!has_module("open3d")) GTEST_SKIP() << "python3-open3d not installed";
  python(R"(
import open3d as o3d, numpy as np
m = o3d.geometry.TriangleMesh()
m.vertices = o3d.utility.Vector3dVector(np.array([[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0.5,0.5,1]], dtype=float))
m.triangles = o3d.utility.Vector3iVector(np.array([[0,2,1],[0,3,2],[0,1,4],[1,2,4],[2,3,4],[3,0,4]]))
m.vertex_colors = o3d.utility.Vector3dVector(np.array([[1,0,0],[0,1,0],[0,0,1],[1,1,0],[0.2,0.4,0.6]]))
m.compute_vertex_normals()
o3d.io.write_triangle_mesh("b.ply", m, write_ascii=False)
o3d.io.write_triangle_mesh("a.ply", m, write_ascii=True)
o3d.io.write_triangle_mesh("o.obj", m)
)");
  for (const char* name : {"b.ply", "a.ply"}) {
    SCOPED_TRACE(name);
    const MeshData m = read_mesh_data(path(name));
    ASSERT_EQ(m.vertex_colors.rows(), 5);
    EXPECT_EQ(m.vertex_color_type, ScalarType::uint8);
    EXPECT_EQ(m.vertex_colors(1, 1), 255);
    EXPECT_EQ(m.vertex_normals.rows(), 5);
    EXPECT_EQ(m.F.rows(), 6);
  }
  const MeshData obj = read_mesh_data(path("o.obj"));
  EXPECT_EQ(obj.vertex_colors.rows(), 5);
  EXPECT_EQ(obj.normals.rows(), 5);
  EXPECT_EQ(obj.corner_normals.size(), 18u);

  // Ours, with uchar colours and float normals, read by Open3D.
  MeshData ours = read_mesh_data(path("b.ply"));
  ours.V(4, 2) = 2;
  recompute_normals(ours);
  write_mesh_data(path("ours_b.ply"), ours, {.binary = true});
  write_mesh_data(path("ours_a.ply"), ours);
  const std::string out = python(R"(
import open3d as o3d, numpy as np
for f in ["ours_b.ply", "ours_a.ply"]:
    m = o3d.io.read_triangle_mesh(f)
    c = np.asarray(m.vertex_colors)
    print(f, len(m.vertices), len(m.triangles), m.has_vertex_normals(), round(float(c[1][1]), 3),
          float(np.asarray(m.vertices)[4][2]))
)");
  EXPECT_NE(out.find("ours_b.ply 5 6 True 1.0 2.0\n"), std::string::npos) << out;
  EXPECT_NE(out.find("ours_a.ply 5 6 True 1.0 2.0\n"), std::string::npos) << out;
}
