// Mesh file I/O: OBJ, OFF, PLY (ascii and binary), STL (ascii and binary). Format by extension.
// One single-pass reader per format; docs/io.md lists what each keeps and its measured speed.
#pragma once

#include <string>
#include <vector>

#include "meshdenoise/mesh.h"
#include "meshdenoise/mesh_data.h"

namespace meshdenoise {

/// What the reader found and changed; reported by `meshdenoise info`.
struct ReadReport {
  std::string format;       ///< "obj", "off", "ply", "stl"
  bool binary = false;      ///< binary PLY or STL
  int polygons_read = 0;    ///< faces in the file, before triangulation
  int non_triangles = 0;    ///< polygons with more than three corners (fan-triangulated)
  int welded_vertices = 0;  ///< STL only: coincident corners merged into one vertex
  /// What the file held that the reader did not keep, one phrase each (e.g. "OFF face colors:
  /// only some faces have them"). Empty for most files.
  std::vector<std::string> notes;
};

/// Reads a triangle mesh; the format comes from the extension (.obj .off .ply .stl, any case).
///
/// Every face is kept in file order and every vertex in file order, including unreferenced and
/// duplicate vertices, so a noisy/clean pair keeps its correspondence (OBJ, OFF, PLY). Polygons
/// with k > 3 corners become k - 2 triangles fanned from their first corner, keeping the winding.
/// Faces with zero area or a repeated vertex are kept unless every face is like that.
/// STL stores triangle soups: exactly coincident corners are welded into one vertex, numbered in
/// order of first appearance.
///
/// Read: OBJ (every statement of the specification; `v/vt/vn`, `v//vn`, `v/vt` corners, negative
/// relative indices); ascii OFF and COFF/NOFF/STOFF; PLY ascii, binary_little_endian and
/// binary_big_endian with float or double x y z and an int or uint list `vertex_indices` (or
/// `vertex_index`), any other properties and elements; STL ascii and binary. CRLF line ends are
/// accepted. Not read: binary OFF, 4OFF/nOFF, SKEL. One pass over the file in large read(2)
/// chunks; peak memory stays near the size of the arrays returned (docs/io.md).
///
/// Throws IoError naming the file and the problem (with the line or item where it helps) for
/// anything malformed: missing file, directory, empty file, unknown extension, truncation, header
/// counts that disagree with the content, absurd list counts, indices out of range, NaN or inf
/// coordinates, no faces, only degenerate faces. Memory use is bounded by a small multiple of the
/// file size: no allocation is sized by a count the file states before that count is checked.
TriMesh read_mesh(const std::string& path, ReadReport* report = nullptr);

/// Reads everything the file holds (see MeshData): the same V and F as read_mesh(), the original
/// polygons, and the attributes the format carries. Same errors and guarantees as read_mesh().
MeshData read_mesh_data(const std::string& path, ReadReport* report = nullptr);

struct WriteOptions {
  /// Default false. PLY and STL only (IoError for .obj/.off): write binary instead of ascii.
  /// Binary PLY stores double coordinates (exact; write_mesh_data: the MeshData's position_type)
  /// and int indices, little endian. Binary STL stores 32-bit floats by specification, so
  /// coordinates are rounded to float precision.
  bool binary = false;
};

/// Writes a mesh in the format of the extension (.obj .off .ply .stl, any case). Text formats use
/// the shortest digits that read back to the same double (std::to_chars), so coordinates
/// round-trip bitwise; ascii STL too. STL keeps only
/// the triangles' corners (unreferenced vertices are lost, shared ones duplicated per triangle).
/// The bytes are written to a temporary sibling file, flushed, and renamed onto `path` only when
/// complete: on failure nothing is left at `path` (an existing file there is untouched) and the
/// temporary is removed. Throws IoError naming the file, also for a mesh that fails validate_mesh.
void write_mesh(const std::string& path, const TriMesh& mesh, const WriteOptions& options = {});

/// Writes everything of `mesh` that the format of `path` can hold, polygons as polygons (STL:
/// their triangles), atomically like write_mesh(). Binary PLY keeps each attribute's storage type
/// (positions as position_type). `dropped` (optional) receives what the format could not hold,
/// as dropped_attributes() names it. Throws IoError naming the file, also for a mesh that fails
/// validate_mesh_data.
void write_mesh_data(const std::string& path, const MeshData& mesh,
                     const WriteOptions& options = {}, std::vector<std::string>* dropped = nullptr);

/// What write_mesh_data(path, mesh, options) leaves out, one phrase each, e.g.
/// "texture coordinates (STL has none)"; empty when nothing is lost.
std::vector<std::string> dropped_attributes(const MeshData& mesh, const std::string& path,
                                            const WriteOptions& options = {});

}  // namespace meshdenoise
