// A mesh as a file holds it: positions and the fan-triangulated polygons the methods run on,
// plus everything else the file had (colours, normals, texture coordinates, groups, materials,
// comments, the original polygons and unknown PLY data), so that writing it back loses nothing.
// Read and written by read_mesh_data() / write_mesh() in meshdenoise/io.h; docs/io.md.
//
// Arrays are libigl-style: one row per element, Eigen column-major. An attribute the file does
// not have is an empty array (0 rows). Shapes use #V vertices, #F triangles, #P polygons,
// #C corners (sum of the polygon sizes, the corners listed polygon by polygon in file order).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "meshdenoise/mesh.h"

namespace meshdenoise {

/// Scalar types of PLY properties (and the storage type of an attribute when written to PLY).
enum class ScalarType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

/// Bytes of one value: 1, 2, 4 or 8.
std::size_t scalar_size(ScalarType t);
/// PLY spelling: char uchar short ushort int uint float double.
const char* scalar_name(ScalarType t);

/// One PLY property that the reader has no meaning for, kept value-exact as a typed column.
struct RawColumn {
  std::string name;
  ScalarType type = ScalarType::float32;  ///< type of the values (list entries for lists)
  bool is_list = false;
  ScalarType count_type = ScalarType::uint8;  ///< lists only: type of the per-item count
  /// The values, packed, in host byte order: values() * scalar_size(type) bytes. For a list,
  /// item i holds the values [offsets[i], offsets[i + 1]).
  std::vector<unsigned char> bytes;
  std::vector<std::uint64_t> offsets;  ///< lists only: items + 1 entries, offsets[0] = 0

  std::size_t values() const { return bytes.size() / scalar_size(type); }
  /// Value k as a double (exact for every type).
  double value(std::size_t k) const;
};

/// A PLY element other than vertex and face (e.g. `material`, `edge`, `halfedge`), kept whole.
struct RawElement {
  std::string name;
  std::size_t count = 0;           ///< items
  std::vector<RawColumn> columns;  ///< in header order
};

/// An OBJ statement that is not `v`, `vt`, `vn` or `f`, kept verbatim (`o`, `g`, `s`, `usemtl`,
/// `mtllib`, `l`, `p`, comments, free-form geometry, ...). Written back before the polygon it
/// preceded. Relative (negative) indices of `l` and `p` are made absolute when read.
struct ObjStatement {
  std::size_t polygons_before = 0;  ///< polygons that precede it in the file
  std::size_t vertices_before = 0;  ///< `v` lines that precede it (places header lines)
  std::string text;                 ///< the line, without its end of line
};

/// Storage of a colour attribute: uint8 values are 0..255, float values nominally 0..1.
using Colors = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;
/// Texture coordinates: 2 columns (u v) or, for OBJ `vt u v w`, 3.
using TexCoords = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;

struct MeshData {
  // ---- geometry (always present)
  Vertices V;  ///< #V x 3 positions, file order (unreferenced and duplicate vertices kept)
  /// #F x 3 triangles: polygon p with corners (c0 .. ck-1) is the k - 2 triangles
  /// (c0, cj, cj+1), j = 1 .. k-2, consecutive in F and in polygon order.
  Faces F;
  /// #P corner counts when some polygon is not a triangle; empty when every polygon is one
  /// (then #P = #F). polygon_sizes[p] - 2 rows of F belong to polygon p.
  std::vector<int> polygon_sizes;

  // ---- per vertex (#V rows, or empty)
  Colors vertex_colors;   ///< #V x 3 (r g b) or #V x 4 (r g b a)
  ScalarType vertex_color_type = ScalarType::uint8;  ///< uint8: 0..255; float32/64: 0..1
  Vectors vertex_normals;                            ///< #V x 3 (PLY nx ny nz, NOFF)
  TexCoords vertex_texcoords;                        ///< #V x 2 (PLY s t / u v, STOFF)
  /// PLY property names of the two texture columns ("s" "t", "u" "v", "texture_u" ...).
  std::string texcoord_names[2] = {"s", "t"};

  // ---- per polygon (#P rows, or empty)
  Colors face_colors;                              ///< #P x 3 or #P x 4 (PLY face, COFF faces)
  ScalarType face_color_type = ScalarType::uint8;  ///< as vertex_color_type

  // ---- OBJ: indexed per-corner attributes
  TexCoords texcoords;  ///< #VT x 2 (or 3): the `vt` lines
  Vectors normals;      ///< #VN x 3: the `vn` lines
  /// #C 0-based rows of `texcoords` (resp. `normals`), -1 for a corner without one; empty when
  /// no corner has one.
  std::vector<int> corner_texcoords, corner_normals;
  std::vector<ObjStatement> obj_statements;  ///< in file order

  // ---- PLY
  /// Storage types of the PLY properties (used when writing PLY again).
  ScalarType position_type = ScalarType::float64;
  ScalarType normal_type = ScalarType::float32;
  ScalarType texcoord_type = ScalarType::float32;
  std::vector<RawColumn> vertex_extra;  ///< unknown vertex properties (#V items each)
  std::vector<RawColumn> face_extra;    ///< unknown face properties (#P items each)
  std::vector<RawElement> elements;     ///< unknown elements, in file order

  // ---- text kept from headers: PLY `comment` / `obj_info` lines, OFF comment lines
  std::vector<std::string> comments;    ///< without the keyword or '#'
  std::vector<std::string> obj_infos;   ///< PLY obj_info lines

  /// Number of polygons (#P).
  std::size_t polygon_count() const {
    return polygon_sizes.empty() ? static_cast<std::size_t>(F.rows()) : polygon_sizes.size();
  }
  /// Number of corners (#C).
  std::size_t corner_count() const;
  /// The bare triangle mesh (copies V and F).
  TriMesh triangles() const { return TriMesh{V, F}; }
};

/// Throws InvalidMeshError unless the mesh is consistent: validate_mesh(V, F); polygon_sizes
/// (each >= 3) account for exactly the rows of F, each polygon's triangles forming a fan; every
/// attribute has 0 rows or the rows its element has, the right columns, finite values; corner
/// indices are -1 or in range; raw columns hold their element's items.
void validate_mesh_data(const MeshData& mesh);

/// Corners of every polygon, polygon by polygon (#C entries), recovered from the fans of F,
/// and (into `starts`, #P + 1 entries) where each polygon's corners begin.
void polygon_corners(const MeshData& mesh, std::vector<int>& corners,
                     std::vector<std::size_t>& starts);

/// Recomputes the stored normals from the positions: vertex_normals as the area-weighted vertex
/// normals of F, and each OBJ `vn` as the area-weighted mean of the normals of the polygons whose
/// corners use it (so shared, per-face and split normals all stay what they were). No-op for a
/// mesh without normals.
void recompute_normals(MeshData& mesh);

/// One attribute a mesh carries, for `meshdenoise info`.
struct AttributeInfo {
  std::string name;   ///< e.g. "vertex colors", "texture coordinates (vt)", "ply vertex 'quality'"
  std::string type;   ///< e.g. "uchar x 3", "double x 2", "text"
  std::size_t count;  ///< rows / items / lines
};

/// What the mesh carries beside positions and triangles, in a fixed order.
std::vector<AttributeInfo> describe_attributes(const MeshData& mesh);

}  // namespace meshdenoise
