#include "meshdenoise/mesh_data.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <algorithm>
#include <string>

#include "meshdenoise/errors.h"

namespace meshdenoise {

std::size_t scalar_size(ScalarType t) {
  switch (t) {
    case ScalarType::int8:
    case ScalarType::uint8: return 1;
    case ScalarType::int16:
    case ScalarType::uint16: return 2;
    case ScalarType::int32:
    case ScalarType::uint32:
    case ScalarType::float32: return 4;
    case ScalarType::float64: return 8;
  }
  return 1;
}

const char* scalar_name(ScalarType t) {
  static const char* const names[] = {"char", "uchar", "short", "ushort",
                                      "int",  "uint",  "float", "double"};
  return names[static_cast<int>(t)];
}

double RawColumn::value(std::size_t k) const {
  const unsigned char* p = bytes.data() + k * scalar_size(type);
  switch (type) {
    case ScalarType::int8: return static_cast<double>(static_cast<std::int8_t>(*p));
    case ScalarType::uint8: return static_cast<double>(*p);
#define MD_CASE(T, C) \
  case ScalarType::T: { \
    C v;                \
    std::memcpy(&v, p, sizeof v); \
    return static_cast<double>(v); \
  }
      MD_CASE(int16, std::int16_t)
      MD_CASE(uint16, std::uint16_t)
      MD_CASE(int32, std::int32_t)
      MD_CASE(uint32, std::uint32_t)
      MD_CASE(float32, float)
      MD_CASE(float64, double)
#undef MD_CASE
  }
  return 0;
}

std::size_t MeshData::corner_count() const {
  if (polygon_sizes.empty()) return 3 * static_cast<std::size_t>(F.rows());
  std::size_t n = 0;
  for (int s : polygon_sizes) n += static_cast<std::size_t>(s);
  return n;
}

void polygon_corners(const MeshData& mesh, std::vector<int>& corners,
                     std::vector<std::size_t>& starts) {
  const std::size_t P = mesh.polygon_count();
  corners.clear();
  corners.reserve(mesh.corner_count());
  starts.assign(1, 0);
  starts.reserve(P + 1);
  Eigen::Index t = 0;
  for (std::size_t p = 0; p < P; ++p) {
    const int k = mesh.polygon_sizes.empty() ? 3 : mesh.polygon_sizes[p];
    corners.push_back(mesh.F(t, 0));
    corners.push_back(mesh.F(t, 1));
    for (int j = 0; j < k - 2; ++j, ++t) corners.push_back(mesh.F(t, 2));
    starts.push_back(corners.size());
  }
}

namespace {

[[noreturn]] void invalid(const std::string& what) { throw InvalidMeshError(what); }

void check_rows(Eigen::Index rows, std::size_t want, const char* name) {
  if (rows != 0 && static_cast<std::size_t>(rows) != want)
    invalid(std::string(name) + " has " + std::to_string(rows) + " rows, expected 0 or " +
            std::to_string(want));
}

template <class M>
void check_array(const M& m, std::size_t rows, int min_cols, int max_cols, const char* name) {
  check_rows(m.rows(), rows, name);
  if (m.rows() == 0) return;
  if (m.cols() < min_cols || m.cols() > max_cols)
    invalid(std::string(name) + " has " + std::to_string(m.cols()) + " columns");
  if (!m.allFinite()) invalid(std::string(name) + " has non-finite values");
}

void check_corner_indices(const std::vector<int>& idx, std::size_t corners, Eigen::Index n,
                          const char* name) {
  if (idx.empty()) return;
  if (idx.size() != corners)
    invalid(std::string(name) + " has " + std::to_string(idx.size()) + " entries, expected " +
            std::to_string(corners));
  for (int i : idx)
    if (i < -1 || i >= n) invalid(std::string(name) + " has an index out of range");
}

void check_columns(const std::vector<RawColumn>& cols, std::size_t items, const std::string& what) {
  for (const RawColumn& c : cols) {
    const std::size_t s = scalar_size(c.type);
    if (c.bytes.size() % s != 0) invalid(what + " property '" + c.name + "' is not whole values");
    if (c.is_list) {
      if (c.offsets.size() != items + 1 || c.offsets.front() != 0 ||
          c.offsets.back() != c.values())
        invalid(what + " property '" + c.name + "' has inconsistent list offsets");
      for (std::size_t i = 0; i < items; ++i)
        if (c.offsets[i + 1] < c.offsets[i])
          invalid(what + " property '" + c.name + "' has inconsistent list offsets");
    } else if (c.values() != items) {
      invalid(what + " property '" + c.name + "' has " + std::to_string(c.values()) +
              " values for " + std::to_string(items) + " items");
    }
  }
}

}  // namespace

void validate_mesh_data(const MeshData& m) {
  validate_mesh(TriMesh{m.V, m.F});  // copies; meshes to write are validated once
  const std::size_t V = static_cast<std::size_t>(m.V.rows());
  std::size_t P = static_cast<std::size_t>(m.F.rows());
  if (!m.polygon_sizes.empty()) {
    std::size_t tris = 0;
    for (int s : m.polygon_sizes) {
      if (s < 3) invalid("a polygon has fewer than 3 corners");
      tris += static_cast<std::size_t>(s - 2);
    }
    if (tris != static_cast<std::size_t>(m.F.rows()))
      invalid("polygon_sizes account for " + std::to_string(tris) + " triangles, F has " +
              std::to_string(m.F.rows()));
    P = m.polygon_sizes.size();
    Eigen::Index t = 0;
    for (std::size_t p = 0; p < P; ++p) {
      for (int j = 1; j < m.polygon_sizes[p] - 2; ++j)
        if (m.F(t + j, 0) != m.F(t, 0) || m.F(t + j, 1) != m.F(t + j - 1, 2))
          invalid("the triangles of polygon " + std::to_string(p) + " are not its fan");
      t += m.polygon_sizes[p] - 2;
    }
  }
  const std::size_t C = m.corner_count();
  check_array(m.vertex_colors, V, 3, 4, "vertex_colors");
  check_array(m.vertex_normals, V, 3, 3, "vertex_normals");
  check_array(m.vertex_texcoords, V, 2, 2, "vertex_texcoords");
  check_array(m.face_colors, P, 3, 4, "face_colors");
  check_array(m.texcoords, static_cast<std::size_t>(m.texcoords.rows()), 1, 3, "texcoords");
  check_array(m.normals, static_cast<std::size_t>(m.normals.rows()), 3, 3, "normals");
  check_corner_indices(m.corner_texcoords, C, m.texcoords.rows(), "corner_texcoords");
  check_corner_indices(m.corner_normals, C, m.normals.rows(), "corner_normals");
  check_columns(m.vertex_extra, V, "vertex");
  check_columns(m.face_extra, P, "face");
  for (const RawElement& e : m.elements) check_columns(e.columns, e.count, "element '" + e.name + "'");
  for (const ObjStatement& s : m.obj_statements)
    if (s.text.find('\n') != std::string::npos) invalid("an OBJ statement spans lines");
  for (const auto* lines : {&m.comments, &m.obj_infos})
    for (const std::string& c : *lines)
      if (c.find('\n') != std::string::npos) invalid("a comment spans lines");
}

void recompute_normals(MeshData& m) {
  if (m.vertex_normals.rows() > 0) m.vertex_normals = vertex_normals(m.V, m.F);
  if (m.normals.rows() == 0 || m.corner_normals.empty()) return;
  // Area-weighted polygon normals: the sum of the fan triangles' cross products.
  Vectors acc = Vectors::Zero(m.normals.rows(), 3);
  std::vector<int> corners;
  std::vector<std::size_t> starts;
  polygon_corners(m, corners, starts);
  Eigen::Index t = 0;
  for (std::size_t p = 0; p + 1 < starts.size(); ++p) {
    const int k = static_cast<int>(starts[p + 1] - starts[p]);
    Eigen::RowVector3d n = Eigen::RowVector3d::Zero();
    for (int j = 0; j < k - 2; ++j, ++t) {
      const Eigen::RowVector3d a = m.V.row(m.F(t, 0)), b = m.V.row(m.F(t, 1)),
                               c = m.V.row(m.F(t, 2));
      n += (b - a).cross(c - a);
    }
    for (std::size_t c = starts[p]; c < starts[p + 1]; ++c)
      if (const int i = m.corner_normals[c]; i >= 0) acc.row(i) += n;
  }
  for (Eigen::Index i = 0; i < acc.rows(); ++i) {
    const double len = acc.row(i).norm();
    if (len > 0) m.normals.row(i) = acc.row(i) / len;  // unused or degenerate: kept as read
  }
}

namespace {

std::string color_type(const Colors& c, ScalarType t) {
  return std::string(scalar_name(t)) + " x " + std::to_string(c.cols()) +
         (c.cols() == 4 ? " (rgba)" : " (rgb)");
}

}  // namespace

std::vector<AttributeInfo> describe_attributes(const MeshData& m) {
  std::vector<AttributeInfo> out;
  auto add = [&](std::string name, std::string type, std::size_t n) {
    out.push_back({std::move(name), std::move(type), n});
  };
  auto rows = [](const auto& a) { return static_cast<std::size_t>(a.rows()); };
  if (!m.polygon_sizes.empty()) {
    std::size_t non_tri = 0;
    for (int s : m.polygon_sizes) non_tri += s != 3;
    add("polygons (" + std::to_string(non_tri) + " with more than 3 corners)", "int list",
        m.polygon_sizes.size());
  }
  if (rows(m.vertex_colors)) add("vertex colors", color_type(m.vertex_colors, m.vertex_color_type), rows(m.vertex_colors));
  if (rows(m.vertex_normals))
    add("vertex normals", std::string(scalar_name(m.normal_type)) + " x 3", rows(m.vertex_normals));
  if (rows(m.vertex_texcoords))
    add("vertex texture coordinates (" + m.texcoord_names[0] + " " + m.texcoord_names[1] + ")",
        std::string(scalar_name(m.texcoord_type)) + " x 2", rows(m.vertex_texcoords));
  if (rows(m.face_colors)) add("face colors", color_type(m.face_colors, m.face_color_type), rows(m.face_colors));
  if (rows(m.texcoords))
    add("texture coordinates (vt)", "double x " + std::to_string(m.texcoords.cols()), rows(m.texcoords));
  if (!m.corner_texcoords.empty()) add("per-corner texture indices", "int", m.corner_texcoords.size());
  if (rows(m.normals)) add("normals (vn)", "double x 3", rows(m.normals));
  if (!m.corner_normals.empty()) add("per-corner normal indices", "int", m.corner_normals.size());
  // OBJ statements by keyword, in order of first appearance.
  std::vector<std::pair<std::string, std::size_t>> keys;
  for (const ObjStatement& s : m.obj_statements) {
    std::string key = s.text.substr(0, s.text.find_first_of(" \t"));
    if (!key.empty() && key[0] == '#') key = "#";
    auto it = std::find_if(keys.begin(), keys.end(), [&](const auto& k) { return k.first == key; });
    if (it == keys.end()) keys.emplace_back(key, 1); else ++it->second;
  }
  static const std::pair<const char*, const char*> kNames[] = {
      {"g", "groups (g)"}, {"o", "objects (o)"}, {"usemtl", "materials used (usemtl)"},
      {"mtllib", "material libraries (mtllib)"}, {"s", "smoothing groups (s)"},
      {"#", "comments (#)"}, {"l", "lines (l)"}, {"p", "points (p)"}};
  for (const auto& [key, n] : keys) {
    std::string name = "OBJ statements '" + key + "'";
    for (const auto& [k, nice] : kNames)
      if (key == k) name = nice;
    add(name, "text", n);
  }
  for (const RawColumn& c : m.vertex_extra)
    add("PLY vertex property '" + c.name + "'",
        c.is_list ? std::string("list ") + scalar_name(c.count_type) + " " + scalar_name(c.type)
                  : scalar_name(c.type),
        static_cast<std::size_t>(m.V.rows()));
  for (const RawColumn& c : m.face_extra)
    add("PLY face property '" + c.name + "'",
        c.is_list ? std::string("list ") + scalar_name(c.count_type) + " " + scalar_name(c.type)
                  : scalar_name(c.type),
        m.polygon_count());
  for (const RawElement& e : m.elements)
    add("PLY element '" + e.name + "' (" + std::to_string(e.columns.size()) + " properties)",
        "raw", e.count);
  if (!m.comments.empty()) add("comments", "text", m.comments.size());
  if (!m.obj_infos.empty()) add("PLY obj_info lines", "text", m.obj_infos.size());
  return out;
}

}  // namespace meshdenoise
