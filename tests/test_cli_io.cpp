// The CLI writes through what a file carries: denoise and noise on a coloured PLY and a textured
// OBJ with quads keep colours, UVs, per-corner indices, groups and polygon counts; --strip,
// --keep-normals; lossy conversions warn on stderr; info lists the attributes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cli_support.h"
#include "meshdenoise/io.h"
#include "meshdenoise/mesh_data.h"

using namespace meshdenoise;
using namespace meshdenoise::test;

namespace {

// An n x n grid of quads in z ~ 0 with deterministic bumps, 4 groups of rows.
MeshData grid(int n) {
  MeshData m;
  const int side = n + 1;
  m.V.resize(side * side, 3);
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i)
      m.V.row(j * side + i) << i, j, 0.08 * std::sin(12.9898 * i + 78.233 * j);
  m.F.resize(2 * n * n, 3);
  for (int j = 0, t = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * side + i, b = a + 1, c = a + side + 1, d = a + side;
      m.F.row(t++) << a, b, c;
      m.F.row(t++) << a, c, d;
    }
  m.polygon_sizes.assign(n * n, 4);
  return m;
}

class CliIo : public CliTest {
 protected:
  CliIo() : CliTest("cli-io") {}
};

TEST_F(CliIo, DenoiseKeepsColorsAndPropertiesOfAPly) {
  MeshData m = grid(8);
  m.vertex_colors.resize(m.V.rows(), 3);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) m.vertex_colors.row(i) << i % 256, (7 * i) % 256, 9;
  m.vertex_color_type = ScalarType::uint8;
  RawColumn q;
  q.name = "quality";
  q.type = ScalarType::float32;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const float v = 0.5f * static_cast<float>(i);
    q.bytes.insert(q.bytes.end(), reinterpret_cast<const unsigned char*>(&v),
                   reinterpret_cast<const unsigned char*>(&v) + 4);
  }
  m.vertex_extra.push_back(q);
  m.comments = {"scanned by a test"};
  write_mesh_data(path("in.ply"), m, {.binary = true});

  const CliRun r = run("denoise " + qpath("in.ply") + " -o " + qpath("out.ply") +
                       " --method bnf-local --iterations 2 --vertex-iterations 2 --binary --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const MeshData in = read_mesh_data(path("in.ply")), out = read_mesh_data(path("out.ply"));
  EXPECT_EQ(out.V.rows(), in.V.rows());
  EXPECT_NE(out.V, in.V);  // the positions moved
  EXPECT_EQ(out.F, in.F);
  EXPECT_EQ(out.polygon_sizes, in.polygon_sizes);  // quads stay quads
  EXPECT_EQ(out.vertex_colors, in.vertex_colors);
  EXPECT_EQ(out.vertex_color_type, ScalarType::uint8);
  ASSERT_EQ(out.vertex_extra.size(), 1u);
  EXPECT_EQ(out.vertex_extra[0].bytes, in.vertex_extra[0].bytes);
  EXPECT_EQ(out.comments, in.comments);

  // --strip: the bare triangle mesh.
  ASSERT_EQ(run("denoise " + qpath("in.ply") + " -o " + qpath("bare.ply") +
                " --method bnf-local --iterations 2 --vertex-iterations 2 --strip --quiet").code, 0);
  const MeshData bare = read_mesh_data(path("bare.ply"));
  EXPECT_EQ(bare.vertex_colors.rows(), 0);
  EXPECT_TRUE(bare.polygon_sizes.empty());
  EXPECT_TRUE(bare.vertex_extra.empty());
  EXPECT_EQ(bare.F, in.F);
}

TEST_F(CliIo, DenoiseKeepsTexturesGroupsAndQuadsOfAnObj) {
  MeshData m = grid(6);
  const size_t C = m.corner_count();
  m.texcoords.resize(m.V.rows() + 1, 2);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) m.texcoords.row(i) << 0.1 * (i % 7), 0.05 * (i / 7);
  m.texcoords.row(m.V.rows()) << 0.5, 0.5;
  std::vector<int> corners;
  std::vector<size_t> starts;
  polygon_corners(m, corners, starts);
  m.corner_texcoords = corners;
  m.corner_texcoords[5] = static_cast<int>(m.V.rows());  // a seam: per-corner, not per-vertex
  m.normals.resize(1, 3);
  m.normals << 1, 0, 0;  // deliberately wrong: recomputed unless --keep-normals
  m.corner_normals.assign(C, 0);
  m.obj_statements = {{0, 0, "mtllib grid.mtl"}, {0, 49, "g top"}, {0, 49, "usemtl wood"},
                      {18, 49, "g bottom"}, {18, 49, "s 1"}};
  write_mesh_data(path("in.obj"), m);

  CliRun r = run("denoise " + qpath("in.obj") + " -o " + qpath("out.obj") +
                 " --method bnf-local --iterations 2 --vertex-iterations 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const MeshData in = read_mesh_data(path("in.obj")), out = read_mesh_data(path("out.obj"));
  EXPECT_NE(out.V, in.V);
  EXPECT_EQ(out.polygon_sizes, in.polygon_sizes);
  EXPECT_EQ(out.texcoords, in.texcoords);
  EXPECT_EQ(out.corner_texcoords, in.corner_texcoords);
  EXPECT_EQ(out.corner_normals, in.corner_normals);
  ASSERT_EQ(out.obj_statements.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(out.obj_statements[i].text, in.obj_statements[i].text);
    EXPECT_EQ(out.obj_statements[i].polygons_before, in.obj_statements[i].polygons_before);
  }
  ASSERT_EQ(out.normals.rows(), 1);
  EXPECT_GT(std::abs(out.normals(0, 2)), 0.9);  // recomputed: the grid faces +z

  r = run("denoise " + qpath("in.obj") + " -o " + qpath("keep.obj") +
          " --method bnf-local --iterations 2 --vertex-iterations 2 --keep-normals --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_mesh_data(path("keep.obj")).normals, in.normals);

  // To STL: named on stderr as warnings, the run still succeeds.
  r = run("denoise " + qpath("in.obj") + " -o " + qpath("out.stl") +
          " --method bnf-local --iterations 2 --vertex-iterations 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string prefix = "meshdenoise: warning: " + path("out.stl") + ": dropped: ";
  for (const char* what : {"texture coordinates (STL has none)", "vertex normals (STL has none)",
                           "polygons (STL holds triangles: written as their 72 fan triangles)",
                           "5 OBJ statements (groups, objects, materials, smoothing, ...) (STL has none)"})
    EXPECT_NE(r.err.find(prefix + what + "\n"), std::string::npos) << what << "\n" << r.err;
  // To PLY: the seam cannot be held per vertex.
  r = run("noise " + qpath("in.obj") + " -o " + qpath("noisy.ply") + " --level 0.1 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dropped: texture coordinates (PLY holds one per vertex; some vertex has "
                       "several)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(read_mesh_data(path("noisy.ply")).polygon_sizes, in.polygon_sizes);
}

TEST_F(CliIo, InfoListsAttributes) {
  MeshData m = grid(3);
  m.face_colors.setConstant(9, 3, 0.5);
  m.face_color_type = ScalarType::float32;
  write_mesh_data(path("g.ply"), m);
  CliRun r = run("info " + qpath("g.ply"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("    face colors: float x 3 (rgb), 9\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("    polygons (9 with more than 3 corners): int list, 9\n"), std::string::npos)
      << r.out;
  r = run("info " + qpath("g.ply") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"attributes\": {\"polygons (9 with more than 3 corners)\": {\"type\": "
                       "\"int list\", \"count\": 9}, \"face colors\""),
            std::string::npos)
      << r.out;
}

}  // namespace
