// Mesh file I/O: every bad input is an IoError naming the file; odd but valid input is read
// with every face kept; write + read round-trips. All files are generated in a temp dir.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"

using namespace meshdenoise;
namespace fs = std::filesystem;

namespace {

using Rows = std::vector<std::array<double, 3>>;
using Polys = std::vector<std::vector<long long>>;

// A closed tetrahedron, outward winding.
const Rows kTetV = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const Polys kTetF = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
// The same with longer coordinates: OFF files of the tiny tetrahedron are so short that any cut
// already fails the "header counts need at least N bytes" test.
const Rows kLongV = {{0.5, 0.25, 0.125}, {1.5, 0.25, 0.125}, {0.5, 1.5, 0.125}, {0.5, 0.25, 1.5}};

std::string num(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

std::string obj_text(const Rows& V, const Polys& F) {
  std::string s = "# test mesh\n";
  for (const auto& v : V) s += "v " + num(v[0]) + " " + num(v[1]) + " " + num(v[2]) + "\n";
  for (const auto& f : F) {
    s += "f";
    for (long long i : f) s += " " + std::to_string(i + 1);
    s += "\n";
  }
  return s;
}

std::string off_text(const Rows& V, const Polys& F) {
  std::string s = "OFF\n" + std::to_string(V.size()) + " " + std::to_string(F.size()) + " 0\n";
  for (const auto& v : V) s += num(v[0]) + " " + num(v[1]) + " " + num(v[2]) + "\n";
  for (const auto& f : F) {
    s += std::to_string(f.size());
    for (long long i : f) s += " " + std::to_string(i);
    s += "\n";
  }
  return s;
}

std::string ply_header(const std::string& format, size_t nv, size_t nf,
                       const std::string& coord = "double", const std::string& list = "uchar int") {
  return "ply\nformat " + format + " 1.0\ncomment test\nelement vertex " + std::to_string(nv) +
         "\nproperty " + coord + " x\nproperty " + coord + " y\nproperty " + coord +
         " z\nelement face " + std::to_string(nf) + "\nproperty list " + list +
         " vertex_indices\nend_header\n";
}

std::string ply_ascii(const Rows& V, const Polys& F) {
  std::string s = ply_header("ascii", V.size(), F.size());
  for (const auto& v : V) s += num(v[0]) + " " + num(v[1]) + " " + num(v[2]) + "\n";
  for (const auto& f : F) {
    s += std::to_string(f.size());
    for (long long i : f) s += " " + std::to_string(i);
    s += "\n";
  }
  return s;
}

template <class T>
void put(std::string& s, T value, bool big = false) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

// Binary PLY with double (or float) coordinates, uchar counts and int32 indices.
std::string ply_binary(const Rows& V, const Polys& F, bool big, bool dbl = true) {
  std::string s = ply_header(big ? "binary_big_endian" : "binary_little_endian", V.size(), F.size(),
                             dbl ? "double" : "float");
  for (const auto& v : V)
    for (double x : v) dbl ? put(s, x, big) : put(s, static_cast<float>(x), big);
  for (const auto& f : F) {
    put(s, static_cast<std::uint8_t>(f.size()), big);
    for (long long i : f) put(s, static_cast<std::int32_t>(i), big);
  }
  return s;
}

std::string stl_ascii(const Rows& V, const Polys& F) {
  std::string s = "solid test\n";
  for (const auto& f : F) {
    s += "  facet normal 0 0 1\n    outer loop\n";
    for (long long i : f)
      s += "      vertex " + num(V[i][0]) + " " + num(V[i][1]) + " " + num(V[i][2]) + "\n";
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid test\n";
}

std::string stl_binary(const Rows& V, const Polys& F, const std::string& header = "test") {
  std::string s = header;
  s.resize(80, ' ');
  put(s, static_cast<std::uint32_t>(F.size()));
  for (const auto& f : F) {
    for (int k = 0; k < 3; ++k) put(s, 0.0f);
    for (long long i : f)
      for (double x : V[i]) put(s, static_cast<float>(x));
    put(s, static_cast<std::uint16_t>(0));
  }
  return s;
}

TriMesh make_mesh(const Rows& V, const Polys& F) {
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) m.V.row(i) << V[i][0], V[i][1], V[i][2];
  m.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (size_t i = 0; i < F.size(); ++i) m.F.row(i) << F[i][0], F[i][1], F[i][2];
  return m;
}

bool same_bits(const Vertices& a, const Vertices& b) {
  return a.rows() == b.rows() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

class IoTest : public meshdenoise::testing::TempDirTest {
 protected:
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  // Writes `bytes` as `name` and expects an IoError naming the file and containing `what`.
  void expect_error(const std::string& name, const std::string& bytes, const std::string& what) {
    expect_error_at(file(name, bytes), what);
  }
  static void expect_error_at(const std::string& p, const std::string& what) {
    try {
      read_mesh(p);
      ADD_FAILURE() << "no error reading " << p;
    } catch (const IoError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(p), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
    }
  }
  // Reads bytes written as `name`; the mesh must have exactly the given faces.
  TriMesh read_as(const std::string& name, const std::string& bytes, ReadReport* r = nullptr) {
    return read_mesh(file(name, bytes), r);
  }
};

void expect_faces(const TriMesh& m, const Polys& F) {
  ASSERT_EQ(m.F.rows(), static_cast<Eigen::Index>(F.size()));
  for (size_t f = 0; f < F.size(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.F(f, k), F[f][k]) << "face " << f;
}

void expect_vertices(const TriMesh& m, const Rows& V) {
  ASSERT_EQ(m.V.rows(), static_cast<Eigen::Index>(V.size()));
  for (size_t i = 0; i < V.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.V(i, k), V[i][k]) << "vertex " << i;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Bad input: an IoError whose message names the file and the problem.

TEST_F(IoTest, EmptyFile) {
  for (const char* name : {"e.obj", "e.off", "e.ply", "e.stl"}) expect_error(name, "", "empty");
}

TEST_F(IoTest, UnknownExtensionDirectoryMissingFile) {
  expect_error("mesh.xyz", obj_text(kTetV, kTetF), "unknown file extension '.xyz'");
  expect_error("mesh", obj_text(kTetV, kTetF), "no file extension");
  fs::create_directory(path("dir.obj"));
  expect_error_at(path("dir.obj"), "is a directory");
  expect_error_at(path("missing.obj"), "no such file");
  expect_error_at(path("nodir/missing.off"), "no such file");
}

TEST_F(IoTest, IndicesOutOfRange) {
  expect_error("a.obj", obj_text(kTetV, {{0, 1, 4}}),
               "face references vertex 5, but the file has only 4");
  expect_error("b.obj", obj_text(kTetV, {{0, 1, 2}}) + "f 1 0 2\n", "vertex index 0 is invalid");
  expect_error("c.off", off_text(kTetV, {{0, 1, 4}}), "face references vertex 4");
  expect_error("d.off", off_text(kTetV, {{0, -1, 2}}), "face references vertex -1");
  expect_error("e.ply", ply_ascii(kTetV, {{0, 1, 4}}), "face 0 references vertex 4");
  expect_error("f.ply", ply_binary(kTetV, {{0, 2, 1}, {0, 1, -1}}, false),
               "face 1 references vertex -1");
  expect_error("g.ply", ply_binary(kTetV, {{0, 2, 7}}, true), "references vertex 7");
}

TEST_F(IoTest, NegativeObjIndices) {
  // Relative indices resolve against the vertices defined so far.
  const std::string v = obj_text(kTetV, {});
  expect_error("a.obj", v + "f -1 -2 -5\n",
               "relative vertex index -5 points before the first vertex");
  expect_error("b.obj", "f -1 -2 -3\n" + v, "relative vertex index -1");
  // Valid: faces interleaved with vertices, each using the latest three.
  const std::string ok = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -3 -1 -2\nf 1 -3 3\n";
  const TriMesh m = read_as("c.obj", ok);
  expect_faces(m, {{0, 1, 2}, {1, 3, 2}, {0, 1, 2}});
}

TEST_F(IoTest, NonFiniteCoordinates) {
  for (const char* bad : {"nan", "inf", "-inf", "1e999", "NaN"}) {
    Rows V = kTetV;
    std::string obj = obj_text(V, kTetF);
    obj.replace(obj.find("v 1 0 0"), 7, std::string("v 1 ") + bad + " 0");
    expect_error("a.obj", obj, "is not finite");
  }
  std::string off = off_text(kTetV, kTetF);
  off.replace(off.find("\n1 0 0"), 6, "\n1 nan 0");
  expect_error("b.off", off, "is not finite");
  std::string ply = ply_ascii(kTetV, kTetF);
  ply.replace(ply.find("\n1 0 0"), 6, "\n1 0 inf");
  expect_error("c.ply", ply, "is not finite");
  Rows V = kTetV;
  V[2][1] = std::nan("");
  expect_error("d.ply", ply_binary(V, kTetF, false), "vertex 2 has a non-finite coordinate");
  V[2][1] = INFINITY;
  expect_error("e.ply", ply_binary(V, kTetF, true, false), "vertex 2 has a non-finite coordinate");
  expect_error("f.stl", stl_binary(V, kTetF), "non-finite vertex coordinate");
  std::string stl = stl_ascii(kTetV, kTetF);
  stl.replace(stl.find("vertex 1 0 0"), 12, "vertex 1 0 nan");
  expect_error("g.stl", stl, "is not finite");
}

TEST_F(IoTest, CoordinatesTooLargeToComputeWith) {
  // Finite but beyond kMaxCoordinate: areas would overflow (a segfault in the estimate before).
  Rows V = kTetV;
  V[1][0] = 1e160;
  expect_error("a.obj", obj_text(V, kTetF), "vertex 1 has a coordinate of magnitude 1e+160, beyond 1e+30");
  expect_error("b.ply", ply_binary(V, kTetF, false), "vertex 1 has a coordinate of magnitude 1e+160");
  Rows tiny = kTetV;
  for (auto& row : tiny)
    for (double& x : row) x *= 1e-85;
  expect_error("t.obj", obj_text(tiny, kTetF), "the mesh is only 1e-85 across: face areas underflow");
  V[1][0] = -1e29;  // within the bound: read
  EXPECT_EQ(read_as("c.obj", obj_text(V, kTetF)).V(1, 0), -1e29);
  TriMesh m{Vertices(4, 3), Faces(1, 3)};
  m.V << 0, 0, 0, 2e30, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F << 0, 1, 2;
  EXPECT_THROW(validate_mesh(m), InvalidMeshError);
}

TEST_F(IoTest, Utf8ByteOrderMarkBeforeATextHeader) {
  const std::string bom = "\xEF\xBB\xBF";
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"a.obj", obj_text(kTetV, kTetF)},
                                   {"b.off", off_text(kTetV, kTetF)},
                                   {"c.ply", ply_ascii(kTetV, kTetF)},
                                   {"d.stl", stl_ascii(kTetV, kTetF)}})
    EXPECT_EQ(read_as(name, bom + text).F.rows(), 4) << name;
}

TEST_F(IoTest, ClassicMacLineEndings) {
  // Lines ended by a lone '\r' read as with '\n' (or "\r\n"): the same mesh.
  auto with = [](std::string text, const std::string& eol) {
    std::string out;
    for (char c : text) c == '\n' ? out += eol : out += c;
    return out;
  };
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"a.obj", obj_text(kLongV, kTetF)},
                                   {"b.off", off_text(kLongV, kTetF)},
                                   {"c.ply", ply_ascii(kLongV, kTetF)},
                                   {"d.stl", stl_ascii(kLongV, kTetF)}}) {
    const TriMesh lf = read_as(name, text);
    for (const std::string eol : {"\r", "\r\n"}) {
      const TriMesh m = read_as(name, with(text, eol));
      EXPECT_EQ(m.V, lf.V) << name;
      EXPECT_EQ(m.F, lf.F) << name;
    }
  }
  // Line numbers in messages count '\r'-ended lines.
  expect_error("e.obj", "v 0 0 0\rv 1 0 0\rv 0 1\rf 1 2 3\r", "line 3: vertex has fewer than 3");
}

TEST_F(IoTest, ObjLineContinuation) {
  // A trailing backslash continues a statement on the next line (not a comment's).
  const std::string text =
      "# a comment \\\nv 0 0 0\nv 1 \\\n 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 \\\n3\nf 1 3 4\n"
      "f 1 4 2 \\\n\nf 2 4 3\n";
  ReadReport r;
  const TriMesh m = read_as("a.obj", text, &r);
  ASSERT_EQ(m.V.rows(), 4);
  ASSERT_EQ(m.F.rows(), 4);
  EXPECT_EQ(m.V(1, 0), 1);
  EXPECT_EQ(m.V(1, 1), 0);
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(m.F.row(2), Eigen::RowVector3i(0, 3, 1));
  // A continued statement's error names its first line.
  expect_error("b.obj", "v 0 0 \\\n\nv 1 0 0\n", "line 1: vertex has fewer than 3");
}

TEST_F(IoTest, TruncatedTextFiles) {
  const std::string obj = obj_text(kTetV, kTetF);
  expect_error("a.obj", obj.substr(0, obj.size() - 3), "face has 2 corners");
  expect_error("b.obj", obj.substr(0, obj.find("v 0 0 1") + 5),
               "vertex has fewer than 3 coordinates");
  const std::string off = off_text(kLongV, kTetF);
  expect_error("c.off", off.substr(0, off.size() - 8), "the file ends after 3 of the 4 faces");
  expect_error("d.off", off.substr(0, off.size() - 3), "face declares 3 corners but lists 2");
  expect_error("e.off", off.substr(0, off.find("0.5 0.25 1.5")),
               "truncated, or the counts are wrong");
  const std::string ply = ply_ascii(kTetV, kTetF);
  expect_error("f.ply", ply.substr(0, ply.size() - 4), "truncated");
  expect_error("g.ply", ply.substr(0, ply.find("end_header")), "no 'end_header'");
  const std::string stl = stl_ascii(kTetV, kTetF);
  expect_error("h.stl", stl.substr(0, stl.size() - 60), "the file ends inside the facet");
  expect_error("i.stl", stl.substr(0, stl.size() - 14), "the file ends before 'endsolid'");
}

TEST_F(IoTest, TruncatedBinaryFiles) {
  for (bool big : {false, true}) {
    const std::string ply = ply_binary(kTetV, kTetF, big);
    expect_error("a.ply", ply.substr(0, ply.size() - 5), "");
    expect_error("b.ply", ply.substr(0, ply.size() - 13),
                 "the file ends inside this item (truncated)");
    expect_error("c.ply", ply.substr(0, ply.size() - 60), "which need more than");
  }
  const std::string stl = stl_binary(kTetV, kTetF);
  expect_error("d.stl", stl.substr(0, stl.size() - 7),
               "declares 4 triangles, which need 284 bytes, but the file has 277");
  expect_error("e.stl", stl.substr(0, 50), "too short");
  // Binary STL headers often start with "solid", like an ascii file.
  const std::string solid = stl_binary(kTetV, kTetF, "solid part");
  expect_error("f.stl", solid.substr(0, solid.size() - 7),
               "starts with 'solid' but holds binary data; its binary STL header declares 4 "
               "triangles, which need 284 bytes, but the file has 277");
}

TEST_F(IoTest, HeadersThatLieAboutCounts) {
  const std::string off = off_text(kLongV, kTetF);
  const std::string body = off.substr(off.find("0.5 "));
  expect_error("a.off", "OFF\n100000000 4 0\n" + body, "which need at least 600000031 bytes");
  expect_error("b.off", "OFF\n4 3 0\n" + body, "line 10: unexpected data after the 3 faces");
  expect_error("c.off", "OFF\n4 5 0\n" + body, "the file ends after 4 of the 5 faces");
  expect_error("d.off", "OFF\n-4 4 0\n" + body, "line 2: expected the counts");
  expect_error("e.off", "OFF\n4 4\n" + body, "expected the counts");
  // A vertex count one too high reads the first face as a vertex; the faces then run out.
  expect_error("f.off", "OFF\n5 4 0\n" + body, "the file ends after 3 of the 4 faces");

  std::string ply = ply_binary(kTetV, kTetF, false);
  std::string lie = ply;
  lie.replace(lie.find("vertex 4"), 8, "vertex 400000000");
  expect_error("g.ply", lie, "declares 400000000 items of element 'vertex'");
  lie.replace(lie.find("vertex 400000000"), 16, "vertex 4000000000");
  expect_error("g.ply", lie, "vertex or face count out of range");
  lie = ply;
  lie.replace(lie.find("face 4"), 6, "face 3");
  expect_error("h.ply", lie, "bytes of unexpected data after the last element");
  lie = ply_ascii(kTetV, kTetF);
  lie.replace(lie.find("face 4"), 6, "face 3");
  expect_error("i.ply", lie, "unexpected data after the last element");
  lie = ply_ascii(kTetV, kTetF);
  lie.replace(lie.find("face 4"), 6, "face 9");
  expect_error("j.ply", lie, "the file ends inside this item");

  std::string stl = stl_binary(kTetV, kTetF);
  stl[80] = 5;
  expect_error("k.stl", stl, "declares 5 triangles");
  stl[80] = 3;
  expect_error("l.stl", stl, "declares 3 triangles");
}

TEST_F(IoTest, AbsurdListCountsInBinaryPly) {
  std::string s = ply_header("binary_little_endian", 4, 1, "double", "uint int");
  for (const auto& v : kTetV)
    for (double x : v) put(s, x);
  put(s, std::uint32_t{0xFFFFFFF0u});
  for (int i = 0; i < 3; ++i) put(s, std::int32_t{i});
  expect_error("a.ply", s, "list count 4294967280 exceeds what remains of the file");

  s = ply_header("binary_big_endian", 4, 1, "double", "int int");
  for (const auto& v : kTetV)
    for (double x : v) put(s, x, true);
  put(s, std::int32_t{-1}, true);
  expect_error("b.ply", s, "negative list count -1");

  std::string a = ply_ascii(kTetV, kTetF);
  a.replace(a.find("list uchar int"), 14, "list uint int");
  a.replace(a.rfind("\n3 "), 3, "\n4000000000 ");
  expect_error("c.ply", a, "list count 4000000000 exceeds what remains");
}

TEST_F(IoTest, NoFaces) {
  expect_error("a.obj", obj_text(kTetV, {}), "no faces (4 vertices only)");
  expect_error("b.obj", "# nothing here\n\n", "no vertices and no faces");
  expect_error("c.off", off_text(kTetV, {}), "no faces");
  expect_error("d.ply", ply_binary(kTetV, {}, false), "no faces");
  std::string noface = ply_ascii(kTetV, {});
  noface.replace(noface.find("element face"),
                 noface.find("end_header") - noface.find("element face"), "");
  expect_error("e.ply", noface, "no faces");
  expect_error("f.stl", "solid empty\nendsolid empty\n", "no faces");
  expect_error("g.stl", stl_binary(kTetV, {}), "no faces");
}

TEST_F(IoTest, OnlyDegenerateFaces) {
  expect_error("a.obj", obj_text(kTetV, {{0, 0, 0}, {1, 1, 2}}), "only degenerate faces");
  const Rows line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  expect_error("b.off", off_text(line, {{0, 1, 2}}), "only degenerate faces");
  expect_error("c.stl", stl_binary(line, {{0, 1, 2}, {2, 1, 0}}), "only degenerate faces");
  // Among good faces, zero-area and repeated-index faces are kept.
  const Rows V = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  const Polys F = {{0, 1, 2}, {0, 1, 3}, {2, 2, 1}};
  expect_faces(read_as("d.obj", obj_text(V, F)), F);
  expect_faces(read_as("e.ply", ply_binary(V, F, false)), F);
}

TEST_F(IoTest, OtherMalformedInput) {
  expect_error("a.obj", "vv 1 2 3\n" + obj_text(kTetV, kTetF),
               "line 1: unknown OBJ statement 'vv'");
  expect_error("b.obj", "v 1 2 x\n", "line 1: vertex coordinate 'x' is not a number");
  expect_error("c.obj", obj_text(kTetV, {}) + "f 1 2 abc\n", "face corner 'abc'");
  expect_error("d.off", "3 1 0\n0 0 0\n", "missing OFF header");
  expect_error("e.off", "OFF BINARY\n", "binary OFF is not supported");
  expect_error("f.off", "4OFF\n3 1 0\n", "unsupported OFF variant");
  expect_error("g.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 1 3 3 3\n",
               "line 7: face has 2 corners");
  std::string ply = ply_ascii(kTetV, kTetF);
  expect_error("h.ply", "ply\nformat ascii 1.0\nproperty float x\n", "property before any element");
  std::string intx = ply;
  intx.replace(intx.find("double x"), 8, "int x");
  EXPECT_EQ(read_as("i.ply", intx).V, read_as("i0.ply", ply).V);  // integer x: read as doubles
  std::string int64 = ply;
  int64.replace(int64.find("double y"), 8, "int64 y");
  expect_error("j.ply", int64, "unknown property type 'int64'");
  std::string shortidx = ply;
  shortidx.replace(shortidx.find("uchar int"), 9, "uchar short");
  EXPECT_EQ(read_as("k.ply", shortidx).F, read_as("k0.ply", ply).F);  // any integer index type
  std::string floatidx = ply;
  floatidx.replace(floatidx.find("uchar int"), 9, "uchar float");
  expect_error("k1.ply", floatidx, "needs a list property 'vertex_indices' (or 'vertex_index') of an integer type");
  expect_error("l.ply", "ply\nformat ascii 1.0\n\nend_header\n", "empty line in the PLY header");
  std::string early = ply;  // a comment before the format line: read
  early.insert(4, "comment written first\n");
  EXPECT_EQ(read_as("l1.ply", early).F.rows(), 4);
  expect_error("l2.ply", "ply\ncomment x\nelement vertex 3\n", "line 3: expected 'format");
  expect_error("m.ply", "plx\n", "not a PLY file");
  expect_error("n.stl",
               "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
               "vertex 0 1 0\nvertex 1 1 0\nendloop\nendfacet\nendsolid x\n",
               "facet has more than 3 vertices");
  expect_error("o.stl", "hello world", "neither ascii STL");
}

// Truncating or corrupting valid files of every format never crashes, hangs or leaks an
// exception other than IoError; whatever is read passes validate_mesh.
TEST_F(IoTest, CorruptedFilesNeverCrash) {
  const Polys F = {{0, 2, 1}, {0, 1, 3, 2}, {0, 3, 2}, {1, 2, 3}};
  const std::vector<std::pair<std::string, std::string>> samples = {
      {"s.obj", obj_text(kTetV, F)},         {"s.off", off_text(kTetV, F)},
      {"s.ply", ply_ascii(kTetV, F)},        {"s.ply", ply_binary(kTetV, F, false)},
      {"s.ply", ply_binary(kTetV, F, true)}, {"s.stl", stl_ascii(kTetV, kTetF)},
      {"s.stl", stl_binary(kTetV, kTetF)}};
  std::mt19937 rng(7);
  int reads = 0, errors = 0;
  auto attempt = [&](const std::string& name, const std::string& bytes) {
    ++reads;
    try {
      const TriMesh m = read_as(name, bytes);
      EXPECT_NO_THROW(validate_mesh(m));
    } catch (const IoError&) {
      ++errors;
    }
  };
  for (const auto& [name, bytes] : samples) {
    for (size_t n = 0; n < bytes.size(); n += 3) attempt(name, bytes.substr(0, n));
    for (int trial = 0; trial < 150; ++trial) {
      std::string b = bytes;
      const int flips = 1 + static_cast<int>(rng() % 3);
      for (int k = 0; k < flips; ++k) {
        const size_t at = rng() % b.size();
        const int kind = static_cast<int>(rng() % 4);
        b[at] = kind == 0 ? static_cast<char>(rng()) : kind == 1 ? '9' : kind == 2 ? '-' : ' ';
      }
      attempt(name, b);
    }
  }
  EXPECT_GT(errors, reads / 4);
}

// ------------------------------------------------------------------------------------------------
// Writing errors

TEST_F(IoTest, UnwritableOutput) {
  const TriMesh tet = make_mesh(kTetV, kTetF);
  try {
    write_mesh(path("nodir/out.obj"), tet);
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("nodir/out.obj: cannot create a temporary file"),
              std::string::npos)
        << e.what();
  }
  fs::create_directory(path("out.ply"));
  try {
    write_mesh(path("out.ply"), tet);
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("out.ply: is a directory"), std::string::npos) << e.what();
  }
  EXPECT_EQ(listing(), std::vector<std::string>{"out.ply"});  // the temporary is gone
  EXPECT_TRUE(fs::is_empty(path("out.ply")));

  EXPECT_THROW(write_mesh(path("out.xyz"), tet), IoError);
  EXPECT_THROW(write_mesh(path("out.obj"), tet, {.binary = true}), IoError);
  EXPECT_EQ(listing(), std::vector<std::string>{"out.ply"});
}

TEST_F(IoTest, FailedWriteLeavesExistingFileAlone) {
  const std::string p = file("keep.off", "original");
  TriMesh bad = make_mesh(kTetV, kTetF);
  bad.F(1, 2) = 9;
  EXPECT_THROW(write_mesh(p, bad), IoError);
  bad.F(1, 2) = 3;
  bad.V(0, 0) = std::nan("");
  EXPECT_THROW(write_mesh(p, bad), IoError);
  std::ifstream in(p);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "original");
  // A successful write replaces it and leaves no temporary behind.
  write_mesh(p, make_mesh(kTetV, kTetF));
  EXPECT_EQ(read_mesh(p).F.rows(), 4);
  EXPECT_EQ(listing(), std::vector<std::string>{"keep.off"});
}

// ------------------------------------------------------------------------------------------------
// Odd but valid input: every face kept, vertex order kept.

TEST_F(IoTest, PolygonsAreFanTriangulated) {
  const Rows V = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 0.5, 0}};
  const Polys P = {{0, 1, 2, 3}, {0, 1, 2}, {0, 1, 2, 3, 4}};
  const Polys T = {{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 1, 2}, {0, 2, 3}, {0, 3, 4}};
  const std::vector<std::pair<std::string, std::string>> files = {
      {"p.obj", obj_text(V, P)},
      {"p.off", off_text(V, P)},
      {"p.ply", ply_ascii(V, P)},
      {"q.ply", ply_binary(V, P, false)},
      {"r.ply", ply_binary(V, P, true, false)}};
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    ReadReport r;
    const TriMesh m = read_as(name, bytes, &r);
    expect_faces(m, T);
    expect_vertices(m, V);
    EXPECT_EQ(r.polygons_read, 3);
    EXPECT_EQ(r.non_triangles, 2);
    EXPECT_EQ(r.welded_vertices, 0);
  }
}

TEST_F(IoTest, OddTopologyIsKeptAsIs) {
  // Non-manifold edge (0,1) with three faces, a separate open component, a face wound the other
  // way, a sliver, two vertices with equal coordinates (3 and 7), unreferenced vertices 8 and 9.
  const Rows V = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0},
                  {5, 5, 5}, {6, 5, 5}, {0, 0, 1}, {9, 9, 9}, {0.5, 0, 0}};
  const Polys F = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {5, 6, 7}, {0, 2, 1}, {0, 1, 2}};
  const Polys F2 = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {5, 6, 7}, {2, 1, 0}, {7, 3, 6}};
  for (const auto& [name, bytes] :
       std::vector<std::pair<std::string, std::string>>{{"o.obj", obj_text(V, F)},
                                                        {"o.off", off_text(V, F)},
                                                        {"o.ply", ply_ascii(V, F)},
                                                        {"p.ply", ply_binary(V, F2, true)}}) {
    SCOPED_TRACE(name);
    const TriMesh m = read_as(name, bytes);
    expect_vertices(m, V);
    expect_faces(m, name == "p.ply" ? F2 : F);
  }
}

TEST_F(IoTest, ExtremeCoordinatesRoundTripExactly) {
  const Rows V = {{1e6 + 0.1234567890123456, -999999.99999999988, 1e6},
                  {1.2345678901234567e-6, -9.8765432109876543e-7, 1e-6},
                  {3.3333333333333335e-6, 1000000.0000000001, -0.0},
                  {0.1, 1.0 / 3.0, 2.2250738585072014e-308}};
  const TriMesh mesh = make_mesh(V, kTetF);
  for (const char* name : {"x.obj", "x.off", "x.ply"}) {
    SCOPED_TRACE(name);
    write_mesh(path(name), mesh);
    const TriMesh back = read_mesh(path(name));
    EXPECT_TRUE(same_bits(back.V, mesh.V));
    EXPECT_EQ(back.F, mesh.F);
  }
}

TEST_F(IoTest, CrlfLineEndings) {
  auto crlf = [](std::string s) {
    for (size_t i = 0; (i = s.find('\n', i)) != std::string::npos; i += 2) s.insert(i, "\r");
    return s;
  };
  const Polys P = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2, 1}};
  for (const auto& [name, bytes] :
       std::vector<std::pair<std::string, std::string>>{{"c.obj", obj_text(kTetV, P)},
                                                        {"c.off", off_text(kTetV, P)},
                                                        {"c.ply", ply_ascii(kTetV, P)},
                                                        {"d.ply", ply_binary(kTetV, P, false)},
                                                        {"c.stl", stl_ascii(kTetV, kTetF)}}) {
    SCOPED_TRACE(name);
    std::string with_cr = crlf(name == "d.ply" ? ply_header("binary_little_endian", 4, 3) : bytes);
    if (name == "d.ply") with_cr += bytes.substr(ply_header("binary_little_endian", 4, 3).size());
    const TriMesh a = read_as(name, bytes), b = read_as(name, with_cr);
    EXPECT_TRUE(same_bits(a.V, b.V));
    EXPECT_EQ(a.F, b.F);
  }
}

TEST_F(IoTest, ObjCornerSyntaxAndStatements) {
  const std::string v = obj_text(kTetV, {}) + "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvn 0 1 0\n";
  const std::string body =
      "mtllib x.mtl\no tet\ng part\nusemtl red\ns off\n"
      "f 1/1/1 3/2/1 2/3/1\n"
      "f\t1//2\t2//2   4//2  # trailing comment\n"
      "f 1/1 4/2 3/3\n"
      "l 1 2 3\n"
      "   f -3/-1/-1 -2/-2/-2 -1/-3/-1\n";
  ReadReport r;
  const TriMesh m = read_as("s.obj", v + body, &r);
  expect_faces(m, kTetF);
  expect_vertices(m, kTetV);
  EXPECT_EQ(r.format, "obj");
  EXPECT_FALSE(r.binary);
  EXPECT_EQ(r.polygons_read, 4);
}

TEST_F(IoTest, OffVariantsAndComments) {
  const std::string coff =
      "# comment before the header\nCOFF\n# comment\n4 4 6\n"
      "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n\n0 1 0 0 0 255 255   # inline\n0 0 1 1 1 1 1\n"
      "3 0 2 1 255 0 0\n3 0 1 3\n3 0 3 2 0.5 0.5 0.5\n3 1 2 3\n";
  const TriMesh m = read_as("c.off", coff);
  expect_vertices(m, kTetV);
  expect_faces(m, kTetF);
  const std::string noff =
      "NOFF 4 4 0\n0 0 0 1 0 0\n1 0 0 1 0 0\n0 1 0 1 0 0\n0 0 1 1 0 0\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  expect_faces(read_as("n.off", noff), kTetF);
  // The edge count is ignored, whatever it is.
  const std::string body = off_text(kTetV, kTetF).substr(10);
  expect_faces(read_as("e.off", "OFF\n4 4 -2147483648\n" + body), kTetF);
  expect_faces(read_as("f.off", "OFF\n4 4 2147483647\n" + body), kTetF);
}

TEST_F(IoTest, PlyExtraPropertiesElementsAndTypes) {
  // float coordinates among other properties, colors, an extra element, uint indices named
  // vertex_index, big endian, and a halfedge element CGAL would otherwise choke on.
  std::string s =
      "ply\r\nformat binary_big_endian 1.0\r\nobj_info generated by a test\r\n"
      "element vertex 4\r\nproperty float nx\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nproperty uchar red\r\nproperty uchar green\r\nproperty uchar blue\r\n"
      "element material 1\r\nproperty list uchar float coefficients\r\n"
      "element face 4\r\nproperty uchar flags\r\nproperty list uint8 uint32 vertex_index\r\n"
      "property list uchar float texcoord\r\n"
      "element halfedge 2\r\nproperty int source\r\nproperty int target\r\nend_header\r\n";
  for (const auto& v : kTetV) {
    put(s, 1.0f, true);
    for (double x : v) put(s, static_cast<float>(x), true);
    s += "\x10\x20\x30";
  }
  put(s, std::uint8_t{2}, true);
  put(s, 0.5f, true);
  put(s, 0.25f, true);
  for (const auto& f : kTetF) {
    s += '\x01';
    put(s, std::uint8_t{3}, true);
    for (long long i : f) put(s, static_cast<std::uint32_t>(i), true);
    put(s, std::uint8_t{0}, true);
  }
  for (int i = 0; i < 4; ++i) put(s, std::int32_t{i}, true);
  ReadReport r;
  const TriMesh m = read_as("e.ply", s, &r);
  expect_vertices(m, kTetV);
  expect_faces(m, kTetF);
  EXPECT_EQ(r.format, "ply");
  EXPECT_TRUE(r.binary);
}

TEST_F(IoTest, StlCornersAreWelded) {
  // Two triangles sharing an edge: 6 corners, 4 distinct points.
  const Rows V = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const Polys F = {{0, 1, 2}, {2, 1, 3}};
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"a.stl", stl_ascii(V, F)},
           {"b.stl", stl_binary(V, F)},
           {"c.stl", stl_binary(V, F, "solid pretending to be ascii")}}) {
    SCOPED_TRACE(name);
    ReadReport r;
    const TriMesh m = read_as(name, bytes, &r);
    expect_vertices(m, V);  // numbered in order of first appearance
    expect_faces(m, F);
    EXPECT_EQ(r.format, "stl");
    EXPECT_EQ(r.binary, name != "a.stl");
    EXPECT_EQ(r.welded_vertices, 2);
    EXPECT_EQ(r.polygons_read, 2);
  }
}

TEST_F(IoTest, ExtensionIsCaseInsensitive) {
  const TriMesh tet = make_mesh(kTetV, kTetF);
  for (const char* name : {"UP.OBJ", "Mixed.Off", "b.PLY", "s.StL"}) {
    write_mesh(path(name), tet, {.binary = name[0] == 'b'});
    EXPECT_EQ(read_mesh(path(name)).F.rows(), 4) << name;
  }
}

// ------------------------------------------------------------------------------------------------
// Round trips

namespace {

// Random doubles over twelve orders of magnitude, -0.0, an unreferenced last vertex.
TriMesh random_mesh(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), e(-6, 6);
  TriMesh m;
  m.V.resize(60, 3);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    for (int k = 0; k < 3; ++k) m.V(i, k) = u(rng) * std::pow(10.0, e(rng));
  m.V(3, 1) = -0.0;
  m.F.resize(100, 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    int a = static_cast<int>(rng() % 59), b, c;
    do b = static_cast<int>(rng() % 59);
    while (b == a);
    do c = static_cast<int>(rng() % 59);
    while (c == a || c == b);
    m.F.row(f) << a, b, c;
  }
  return m;
}

}  // namespace

TEST_F(IoTest, RoundTripEveryFormat) {
  const TriMesh mesh = random_mesh(42);
  struct Case {
    const char* name;
    bool binary;
  };
  for (const Case c :
       {Case{"r.obj", false}, Case{"r.off", false}, Case{"r.ply", false}, Case{"rb.ply", true}}) {
    SCOPED_TRACE(c.name);
    write_mesh(path(c.name), mesh, {.binary = c.binary});
    ReadReport r;
    const TriMesh back = read_mesh(path(c.name), &r);
    EXPECT_TRUE(same_bits(back.V, mesh.V));  // bitwise, -0.0 included
    EXPECT_EQ(back.F, mesh.F);
    EXPECT_EQ(r.binary, c.binary);
  }
  for (const Case c : {Case{"r.stl", false}, Case{"rb.stl", true}}) {
    SCOPED_TRACE(c.name);
    write_mesh(path(c.name), mesh, {.binary = c.binary});
    ReadReport r;
    const TriMesh back = read_mesh(path(c.name), &r);
    ASSERT_EQ(back.F.rows(), mesh.F.rows());
    // Welded, so compare corner by corner: exact in ascii, float-rounded in binary.
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d) {
          const double want = mesh.V(mesh.F(f, k), d);
          EXPECT_EQ(back.V(back.F(f, k), d),
                    c.binary ? static_cast<double>(static_cast<float>(want)) : want);
        }
    // Distinct corner points survive (unreferenced vertices are not in an STL file).
    std::set<std::array<double, 3>> distinct;
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        std::array<double, 3> p;
        for (int d = 0; d < 3; ++d)
          p[d] = c.binary ? static_cast<float>(mesh.V(mesh.F(f, k), d)) : mesh.V(mesh.F(f, k), d);
        distinct.insert(p);
      }
    EXPECT_EQ(back.V.rows(), static_cast<Eigen::Index>(distinct.size()));
    EXPECT_EQ(r.welded_vertices, 3 * 100 - static_cast<int>(distinct.size()));
    EXPECT_EQ(r.binary, c.binary);
  }
}

// ------------------------------------------------------------------------------------------------
// Benchmark data

TEST(IoData, ReadsBenchmarkMeshes) {
  const fs::path data = MESHDENOISE_DATA_DIR;
  if (!fs::exists(data / "pairs/fandisk-0.3/noisy.obj")) GTEST_SKIP() << "no data at " << data;
  ReadReport r;
  const TriMesh fandisk = read_mesh((data / "pairs/fandisk-0.3/noisy.obj").string(), &r);
  EXPECT_EQ(fandisk.V.rows(), 6475);
  EXPECT_EQ(fandisk.F.rows(), 12946);
  EXPECT_EQ(r.non_triangles, 0);
  const TriMesh cube = read_mesh((data / "clean/cube.off").string());
  EXPECT_EQ(cube.V.rows(), 866);
  EXPECT_EQ(cube.F.rows(), 1728);
}
