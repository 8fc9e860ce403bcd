// Lossless I/O: every attribute a file carries survives read -> write -> read in its own format
// (bitwise for positions, exactly for everything else), polygons stay polygons, and writing to a
// format that cannot hold something names it. All files are written by the tests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"
#include "meshdenoise/mesh_data.h"

using namespace meshdenoise;
namespace fs = std::filesystem;

namespace {

class IoAttr : public meshdenoise::testing::TempDirTest {
 protected:
};

template <class T>
void put(std::string& s, T value, bool big = false) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

template <class M>
bool same_bits(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(typename M::Scalar) * static_cast<size_t>(a.size())) == 0;
}

void expect_columns_equal(const std::vector<RawColumn>& a, const std::vector<RawColumn>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(a[i].name);
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].type, b[i].type);
    EXPECT_EQ(a[i].is_list, b[i].is_list);
    if (a[i].is_list) EXPECT_EQ(a[i].count_type, b[i].count_type);
    EXPECT_EQ(a[i].bytes, b[i].bytes);
    EXPECT_EQ(a[i].offsets, b[i].offsets);
  }
}

// Everything read from a file equals everything read from its rewrite.
void expect_same(const MeshData& a, const MeshData& b) {
  EXPECT_TRUE(same_bits(a.V, b.V));
  EXPECT_EQ(a.F, b.F);
  EXPECT_EQ(a.polygon_sizes, b.polygon_sizes);
  EXPECT_TRUE(same_bits(a.vertex_colors, b.vertex_colors));
  if (a.vertex_colors.rows()) EXPECT_EQ(a.vertex_color_type, b.vertex_color_type);
  EXPECT_TRUE(same_bits(a.vertex_normals, b.vertex_normals));
  EXPECT_TRUE(same_bits(a.vertex_texcoords, b.vertex_texcoords));
  EXPECT_TRUE(same_bits(a.face_colors, b.face_colors));
  if (a.face_colors.rows()) EXPECT_EQ(a.face_color_type, b.face_color_type);
  EXPECT_TRUE(same_bits(a.texcoords, b.texcoords));
  EXPECT_TRUE(same_bits(a.normals, b.normals));
  EXPECT_EQ(a.corner_texcoords, b.corner_texcoords);
  EXPECT_EQ(a.corner_normals, b.corner_normals);
  ASSERT_EQ(a.obj_statements.size(), b.obj_statements.size());
  for (size_t i = 0; i < a.obj_statements.size(); ++i) {
    EXPECT_EQ(a.obj_statements[i].text, b.obj_statements[i].text);
    EXPECT_EQ(a.obj_statements[i].polygons_before, b.obj_statements[i].polygons_before) << i;
  }
  expect_columns_equal(a.vertex_extra, b.vertex_extra);
  expect_columns_equal(a.face_extra, b.face_extra);
  ASSERT_EQ(a.elements.size(), b.elements.size());
  for (size_t i = 0; i < a.elements.size(); ++i) {
    EXPECT_EQ(a.elements[i].name, b.elements[i].name);
    EXPECT_EQ(a.elements[i].count, b.elements[i].count);
    expect_columns_equal(a.elements[i].columns, b.elements[i].columns);
  }
  EXPECT_EQ(a.comments, b.comments);
  EXPECT_EQ(a.obj_infos, b.obj_infos);
  EXPECT_EQ(a.position_type, b.position_type);
}

// Two quads and a triangle over 6 vertices; the quads fan into two triangles each.
const double kV[6][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0.5}, {2, 1, 0.25}};
const std::vector<std::vector<int>> kP = {{0, 1, 2, 3}, {1, 4, 5, 2}, {0, 3, 5}};

// A binary PLY with everything: float positions, normals, uchar rgba, s t, a quality property,
// face colours, face flags and per-corner texcoord lists, a material element, comments.
std::string rich_ply(bool big) {
  std::string s = "ply\nformat " + std::string(big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment made by a test\ncomment second comment\nobj_info scanner 7\n"
                  "element vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
                  "property float nx\nproperty float ny\nproperty float nz\n"
                  "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
                  "property float s\nproperty float t\nproperty float quality\n"
                  "element face 3\nproperty list uchar int vertex_indices\n"
                  "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                  "property uchar flags\nproperty list uchar float texcoord\n"
                  "element material 2\nproperty double shine\nproperty list ushort short ids\n"
                  "end_header\n";
  for (int i = 0; i < 6; ++i) {
    for (double x : kV[i]) put(s, static_cast<float>(x + 0.1), big);
    put(s, 0.0f, big), put(s, 0.6f, big), put(s, 0.8f, big);
    for (int k = 0; k < 4; ++k) put(s, static_cast<std::uint8_t>(40 * i + k), big);
    put(s, 0.125f * i, big), put(s, 1.0f / (i + 3), big), put(s, 0.3f * i, big);
  }
  for (size_t f = 0; f < kP.size(); ++f) {
    put(s, static_cast<std::uint8_t>(kP[f].size()), big);
    for (int i : kP[f]) put(s, static_cast<std::int32_t>(i), big);
    for (int k = 0; k < 3; ++k) put(s, static_cast<std::uint8_t>(200 + 10 * f + k), big);
    put(s, static_cast<std::uint8_t>(f + 1), big);
    put(s, static_cast<std::uint8_t>(2 * kP[f].size()), big);
    for (size_t k = 0; k < 2 * kP[f].size(); ++k) put(s, 0.1f * static_cast<float>(k), big);
  }
  for (int m = 0; m < 2; ++m) {
    put(s, 0.5 + m, big);
    put(s, static_cast<std::uint16_t>(m + 1), big);
    for (int k = 0; k <= m; ++k) put(s, static_cast<std::int16_t>(-k - 1), big);
  }
  return s;
}

}  // namespace

TEST_F(IoAttr, PlyKeepsEveryAttribute) {
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    ReadReport r;
    const MeshData m = read_mesh_data(file("rich.ply", rich_ply(big)), &r);
    EXPECT_TRUE(r.notes.empty());
    ASSERT_EQ(m.V.rows(), 6);
    EXPECT_EQ(m.V(4, 2), static_cast<double>(0.6f));
    EXPECT_EQ(m.position_type, ScalarType::float32);
    EXPECT_EQ(m.F.rows(), 5);
    EXPECT_EQ(m.polygon_sizes, (std::vector<int>{4, 4, 3}));
    ASSERT_EQ(m.vertex_normals.rows(), 6);
    EXPECT_EQ(m.vertex_normals(3, 2), static_cast<double>(0.8f));
    ASSERT_EQ(m.vertex_colors.cols(), 4);
    EXPECT_EQ(m.vertex_color_type, ScalarType::uint8);
    EXPECT_EQ(m.vertex_colors(5, 3), 203);
    ASSERT_EQ(m.vertex_texcoords.rows(), 6);
    EXPECT_EQ(m.vertex_texcoords(2, 1), static_cast<double>(1.0f / 5));
    EXPECT_EQ(m.texcoord_names[0], "s");
    ASSERT_EQ(m.face_colors.rows(), 3);
    EXPECT_EQ(m.face_colors(2, 1), 221);
    ASSERT_EQ(m.vertex_extra.size(), 1u);
    EXPECT_EQ(m.vertex_extra[0].name, "quality");
    EXPECT_EQ(m.vertex_extra[0].value(5), static_cast<double>(0.3f * 5));
    ASSERT_EQ(m.face_extra.size(), 2u);
    EXPECT_EQ(m.face_extra[1].name, "texcoord");
    EXPECT_EQ(m.face_extra[1].offsets, (std::vector<std::uint64_t>{0, 8, 16, 22}));
    ASSERT_EQ(m.elements.size(), 1u);
    EXPECT_EQ(m.elements[0].name, "material");
    EXPECT_EQ(m.elements[0].columns[1].value(2), -2);
    EXPECT_EQ(m.comments, (std::vector<std::string>{"made by a test", "second comment"}));
    EXPECT_EQ(m.obj_infos, (std::vector<std::string>{"scanner 7"}));

    for (bool binary : {false, true}) {
      SCOPED_TRACE(binary ? "write binary" : "write ascii");
      std::vector<std::string> dropped;
      write_mesh_data(path("out.ply"), m, {.binary = binary}, &dropped);
      EXPECT_TRUE(dropped.empty());
      ReadReport r2;
      const MeshData back = read_mesh_data(path("out.ply"), &r2);
      EXPECT_EQ(r2.binary, binary);
      expect_same(m, back);
    }
  }
}

TEST_F(IoAttr, PlyColorsAsFloatAndTextureNames) {
  const std::string s =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nproperty float red\nproperty float green\nproperty float blue\n"
      "property double texture_u\nproperty double texture_v\nelement face 2\n"
      "property list uchar uint vertex_index\nproperty float red\nproperty float green\n"
      "property float blue\nproperty float alpha\nend_header\n"
      "0 0 0 0.1 0.2 0.3 0.25 0.5\n1 0 0 1 0 0 0.75 0.5\n0 1 0 0 1 0 0.1 0.9\n"
      "1 1 0 0 0 1 1e-300 1\n3 0 1 2 0.5 0.5 0.5 1\n3 2 1 3 0.25 0.125 1 0\n";
  const MeshData m = read_mesh_data(file("f.ply", s));
  EXPECT_EQ(m.vertex_color_type, ScalarType::float32);
  EXPECT_EQ(m.vertex_colors(0, 2), static_cast<double>(0.3f));
  EXPECT_EQ(m.texcoord_names[0], "texture_u");
  EXPECT_EQ(m.texcoord_type, ScalarType::float64);
  EXPECT_EQ(m.vertex_texcoords(3, 0), 1e-300);
  EXPECT_EQ(m.face_colors.cols(), 4);
  EXPECT_EQ(m.face_color_type, ScalarType::float32);
  EXPECT_TRUE(m.polygon_sizes.empty());
  for (bool binary : {false, true}) {
    write_mesh_data(path("g.ply"), m, {.binary = binary});
    const MeshData back = read_mesh_data(path("g.ply"));
    expect_same(m, back);
    EXPECT_EQ(back.texcoord_names[1], "texture_v");
  }
}

TEST_F(IoAttr, ObjKeepsColorsTexturesNormalsGroupsAndPolygons) {
  const std::string obj =
      "# exported by a test\nmtllib parts.mtl\n"
      "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 0.5 0.5 0.5\n"
      "v 2 0 0.5 0.25 0.75 0.125\nv 2 1 0.25 0.1 0.2 0.3\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
      "vn 0 0 1\nvn 0.6 0 0.8\n"
      "o body\ng front\nusemtl red\ns 1\n"
      "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
      "g side\nusemtl blue\ns off\n"
      "f 2/2/2 5/5/2 6/3/2 3/3/2\n"
      "l -6 -5\n"
      "f -6//1 -3//1 -1//1\n";
  ReadReport r;
  const MeshData m = read_mesh_data(file("t.obj", obj), &r);
  EXPECT_TRUE(r.notes.empty());
  EXPECT_EQ(r.polygons_read, 3);
  EXPECT_EQ(r.non_triangles, 2);
  EXPECT_EQ(m.polygon_sizes, (std::vector<int>{4, 4, 3}));
  ASSERT_EQ(m.vertex_colors.rows(), 6);
  EXPECT_EQ(m.vertex_colors(4, 2), 0.125);
  EXPECT_EQ(m.texcoords.rows(), 5);
  EXPECT_EQ(m.normals.rows(), 2);
  EXPECT_EQ(m.corner_texcoords, (std::vector<int>{0, 1, 2, 3, 1, 4, 2, 2, -1, -1, -1}));
  EXPECT_EQ(m.corner_normals, (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0}));
  ASSERT_EQ(m.obj_statements.size(), 10u);
  EXPECT_EQ(m.obj_statements[0].text, "# exported by a test");
  EXPECT_EQ(m.obj_statements[2].text, "o body");
  EXPECT_EQ(m.obj_statements[6].text, "g side");
  EXPECT_EQ(m.obj_statements[6].polygons_before, 1u);
  EXPECT_EQ(m.obj_statements[9].text, "l 1 2");  // relative indices made absolute
  EXPECT_EQ(m.F(4, 0), 0);
  EXPECT_EQ(m.F(4, 1), 3);
  EXPECT_EQ(m.F(4, 2), 5);

  std::vector<std::string> dropped;
  write_mesh_data(path("back.obj"), m, {}, &dropped);
  EXPECT_TRUE(dropped.empty());
  const MeshData back = read_mesh_data(path("back.obj"));
  expect_same(m, back);
  const std::string written = text("back.obj");
  EXPECT_NE(written.find("f 1/1/1 2/2/1 3/3/1 4/4/1\n"), std::string::npos) << written;
  EXPECT_NE(written.find("g side\nusemtl blue\ns off\nf 2/2/2"), std::string::npos) << written;
  EXPECT_EQ(written.rfind("# exported by a test\nmtllib parts.mtl\nv 0 0 0 1 0 0\n", 0), 0u)
      << written;
}

TEST_F(IoAttr, OffKeepsNormalsColorsTexturesAndFaceColors) {
  const std::string off =
      "STCNOFF\n# a comment\n4 2 0\n"
      "0 0 0 0 0 1 255 0 0 255 0 0\n1 0 0 0 0 1 0 255 0 128 1 0\n"
      "0 1 0 0 0 1 0 0 255 255 0 1\n1 1 0 0 0 1 9 9 9 9 1 1\n"
      "4 0 1 3 2 10 20 30\n3 0 1 2 40 50 60\n";
  ReadReport r;
  const MeshData m = read_mesh_data(file("a.off", off), &r);
  EXPECT_TRUE(r.notes.empty()) << r.notes[0];
  EXPECT_EQ(m.vertex_normals.rows(), 4);
  EXPECT_EQ(m.vertex_colors.cols(), 4);
  EXPECT_EQ(m.vertex_color_type, ScalarType::uint8);
  EXPECT_EQ(m.vertex_colors(1, 3), 128);
  EXPECT_EQ(m.vertex_texcoords(2, 1), 1);
  EXPECT_EQ(m.face_colors(1, 2), 60);
  EXPECT_EQ(m.polygon_sizes, (std::vector<int>{4, 3}));
  EXPECT_EQ(m.comments, (std::vector<std::string>{"a comment"}));
  write_mesh_data(path("b.off"), m);
  expect_same(m, read_mesh_data(path("b.off")));
  EXPECT_EQ(text("b.off").substr(0, 8), "STCNOFF\n");
}

TEST_F(IoAttr, InconsistentOffColorsAreNotedNotFatal) {
  const std::string coff =
      "COFF\n4 4 6\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n0 0 1 1 1 1 1\n"
      "3 0 2 1 255 0 0\n3 0 1 3\n3 0 3 2 0.5 0.5 0.5\n3 1 2 3\n";
  ReadReport r;
  const MeshData m = read_mesh_data(file("c.off", coff), &r);
  EXPECT_EQ(m.vertex_colors.rows(), 4);
  EXPECT_EQ(m.face_colors.rows(), 0);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("OFF face colors not kept"), std::string::npos) << r.notes[0];
}

TEST_F(IoAttr, PlainOffVertexExtrasAreNoted) {
  // Values after x y z under a plain OFF header (colours a writer forgot to declare) are not
  // kept, and the report says so once; without them, no note.
  const std::string off = "OFF\n4 4 0\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0\n0 0 1 1 1 1\n"
                          "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  ReadReport r;
  const MeshData m = read_mesh_data(file("d.off", off), &r);
  EXPECT_EQ(m.V.rows(), 4);
  EXPECT_EQ(m.vertex_colors.rows(), 0);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("OFF vertex values after x y z not kept: line 3"), std::string::npos)
      << r.notes[0];
  ReadReport clean;
  read_mesh_data(file("e.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), &clean);
  EXPECT_TRUE(clean.notes.empty());
}

TEST_F(IoAttr, PolygonsStayPolygonsInEveryPolygonFormat) {
  MeshData m;
  m.V.resize(6, 3);
  for (int i = 0; i < 6; ++i) m.V.row(i) << kV[i][0], kV[i][1], kV[i][2];
  m.F.resize(5, 3);
  m.F << 0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2, 0, 3, 5;
  m.polygon_sizes = {4, 4, 3};
  for (const char* name : {"p.obj", "p.off", "p.ply"}) {
    SCOPED_TRACE(name);
    write_mesh_data(path(name), m);
    const MeshData back = read_mesh_data(path(name));
    EXPECT_EQ(back.polygon_sizes, m.polygon_sizes);
    EXPECT_EQ(back.F, m.F);
    // The triangulated API sees the same fan.
    EXPECT_EQ(read_mesh(path(name)).F, m.F);
  }
  // STL holds triangles only, and says so.
  std::vector<std::string> dropped;
  write_mesh_data(path("p.stl"), m, {}, &dropped);
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0], "polygons (STL holds triangles: written as their 5 fan triangles)");
  EXPECT_EQ(read_mesh(path("p.stl")).F.rows(), 5);
}

TEST_F(IoAttr, LossyConversionsNameWhatIsDropped) {
  const std::string obj =
      "g a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\n"
      "f 1/1 2/2 3/3\nf 2/4 4/2 3/3\n";  // vertex 2 has two different (u, v): a seam
  const MeshData m = read_mesh_data(file("s.obj", obj));
  auto has = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  auto d = dropped_attributes(m, path("x.off"));
  EXPECT_TRUE(has(d, "1 OBJ statements (groups, objects, materials, smoothing, ...) (OFF has none)"))
      << d.size();
  EXPECT_TRUE(has(d, "texture coordinates (OFF holds one per vertex; some vertex has several)"));
  d = dropped_attributes(m, path("x.stl"));
  EXPECT_TRUE(has(d, "texture coordinates (STL has none)"));
  EXPECT_TRUE(dropped_attributes(m, path("x.obj")).empty());

  // Without the seam the coordinates go per vertex into PLY and OFF.
  const std::string smooth =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
  const MeshData s = read_mesh_data(file("t.obj", smooth));
  EXPECT_TRUE(dropped_attributes(s, path("x.ply")).empty());
  write_mesh_data(path("t.ply"), s);
  const MeshData p = read_mesh_data(path("t.ply"));
  ASSERT_EQ(p.vertex_texcoords.rows(), 3);
  EXPECT_EQ(p.vertex_texcoords(1, 0), 1);
  // PLY-only data into OBJ.
  const MeshData rich = read_mesh_data(file("r.ply", rich_ply(false)));
  d = dropped_attributes(rich, path("x.obj"));
  EXPECT_TRUE(has(d, "face colors (OBJ has none)"));
  EXPECT_TRUE(has(d, "PLY properties and elements vertex 'quality', face 'flags', face 'texcoord', "
                     "element 'material' (OBJ has none)"));
}

TEST_F(IoAttr, RecomputedNormalsFollowThePositions) {
  MeshData m = read_mesh_data(file("n.obj",
                                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 1 0 0\nvn 0 1 0\n"
                                   "f 1//1 2//1 3//1 4//1\n"));
  recompute_normals(m);
  EXPECT_EQ(m.normals.row(0), Eigen::RowVector3d(0, 0, 1));
  EXPECT_EQ(m.normals.row(1), Eigen::RowVector3d(0, 1, 0));  // unused: kept as read
  MeshData p = read_mesh_data(file("r.ply", rich_ply(false)));
  recompute_normals(p);
  EXPECT_EQ(p.vertex_normals, vertex_normals(p.V, p.F));  // area-weighted, from the fans
  EXPECT_NEAR(p.vertex_normals.row(1).norm(), 1.0, 1e-12);
}

TEST_F(IoAttr, DescribeAttributesForInfo) {
  const MeshData m = read_mesh_data(file("r.ply", rich_ply(false)));
  const auto a = describe_attributes(m);
  std::vector<std::string> names;
  for (const auto& x : a) names.push_back(x.name + " | " + x.type + " | " + std::to_string(x.count));
  auto has = [&](const std::string& s) {
    return std::find(names.begin(), names.end(), s) != names.end();
  };
  EXPECT_TRUE(has("vertex colors | uchar x 4 (rgba) | 6"));
  EXPECT_TRUE(has("vertex normals | float x 3 | 6"));
  EXPECT_TRUE(has("vertex texture coordinates (s t) | float x 2 | 6"));
  EXPECT_TRUE(has("polygons (2 with more than 3 corners) | int list | 3"));
  EXPECT_TRUE(has("PLY vertex property 'quality' | float | 6"));
  EXPECT_TRUE(has("PLY element 'material' (2 properties) | raw | 2"));
  EXPECT_TRUE(has("comments | text | 2"));
}

TEST_F(IoAttr, InvalidMeshDataIsNotWritten) {
  MeshData m = read_mesh_data(file("r.ply", rich_ply(false)));
  m.vertex_colors.conservativeResize(3, 4);
  EXPECT_THROW(write_mesh_data(path("bad.ply"), m), IoError);
  m = read_mesh_data(path("r.ply"));
  m.F(1, 0) = 4;  // the second triangle of the first quad no longer fans from its corner 0
  EXPECT_THROW(write_mesh_data(path("bad.ply"), m), IoError);
  EXPECT_FALSE(fs::exists(path("bad.ply")));
}

// Files larger than the reader's 4 MiB chunks, and a line longer than a chunk: the chunked input
// hands out every line whole.
TEST_F(IoAttr, LargeFilesAndLongLinesCrossReadChunks) {
  MeshData m;
  const int n = 150000;
  m.V.resize(n, 3);
  for (int i = 0; i < n; ++i) m.V.row(i) << std::sqrt(i + 0.5), -1.0 / (i + 1), i * 1e-7;
  m.F.resize(n - 2, 3);
  for (int i = 0; i + 2 < n; ++i) m.F.row(i) << i, i + 1, i + 2;
  for (const char* name : {"big.obj", "big.ply", "big.off"}) {
    SCOPED_TRACE(name);
    write_mesh_data(path(name), m);
    ASSERT_GT(fs::file_size(path(name)), 4u << 20);
    const MeshData back = read_mesh_data(path(name));
    EXPECT_TRUE(same_bits(back.V, m.V));
    EXPECT_EQ(back.F, m.F);
  }
  // One polygon through all vertices: a single line of more than 4 MiB in OFF and OBJ.
  const int k = 650000;
  MeshData poly;
  poly.V.resize(k, 3);
  for (int i = 0; i < k; ++i) poly.V.row(i) << std::cos(i * 2 * M_PI / k), std::sin(i * 2 * M_PI / k), 0;
  poly.F.resize(k - 2, 3);
  for (int i = 0; i + 2 < k; ++i) poly.F.row(i) << 0, i + 1, i + 2;
  poly.polygon_sizes = {k};
  for (const char* name : {"poly.off", "poly.obj"}) {
    SCOPED_TRACE(name);
    write_mesh_data(path(name), poly);
    const MeshData back = read_mesh_data(path(name));
    EXPECT_EQ(back.polygon_sizes, poly.polygon_sizes);
    EXPECT_EQ(back.F, poly.F);
    EXPECT_TRUE(same_bits(back.V, poly.V));
  }
}

// Inputs the fuzzer found whose round trip changed the mesh (now fixed), as plain cases.
TEST_F(IoAttr, FuzzFoundRoundTripCases) {
  // A non-finite PLY texture coordinate drops them: empty, as if the file had none.
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                  "property float y\nproperty float z\nproperty float s\nproperty float t\n"
                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[3][5] = {{0, 0, 0, 0, 0}, {1, 0, 0, NAN, 0}, {0, 1, 0, 1, 1}};
  for (const auto& row : v)
    for (float x : row) put(s, x);
  put(s, std::uint8_t{3});
  for (int i : {0, 1, 2}) put(s, std::int32_t{i});
  ReadReport r;
  MeshData m = read_mesh_data(file("n.ply", s), &r);
  EXPECT_EQ(m.vertex_texcoords.size(), 0);
  EXPECT_EQ(m.vertex_texcoords.cols(), 0);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("texture coordinates not kept"), std::string::npos);
  // An integer OFF colour "-0" is 0 (written back as 0).
  m = read_mesh_data(file("z.off", "COFF\n3 1 0\n0 0 0 -0 1 2\n1 0 0 3 4 5\n0 1 0 6 7 8\n3 0 1 2\n"));
  EXPECT_FALSE(std::signbit(m.vertex_colors(0, 0)));
  // An OBJ line statement whose relative index points before the first vertex is not kept
  // (verbatim it would point at other vertices once the file is rewritten).
  m = read_mesh_data(file("l.obj", "v 0 0 0\nl -4 -1\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl -1 -2\n"), &r);
  ASSERT_EQ(m.obj_statements.size(), 1u);
  EXPECT_EQ(m.obj_statements[0].text, "l 3 2");
  EXPECT_NE(r.notes.at(0).find("line 2: 'l' statement not kept"), std::string::npos) << r.notes[0];
}
