// libFuzzer driver for the mesh readers and writers (built with -DMESHDENOISE_BUILD_FUZZ=ON and
// clang; see tests/fuzz/README.md). The format is FUZZ_FORMAT (0 obj, 1 off, 2 ply, 3 stl).
// Each input is read from memory; IoError is the only acceptable failure. Whatever is read must
// pass validate_mesh_data and survive a round trip: written in the same format (binary as read),
// read again, it must give the same mesh and attributes. Anything else aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "../../src/io_detail.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/mesh_data.h"

using namespace meshdenoise;
using io_detail::Format;

namespace {

[[noreturn]] void bug(const char* what) {
  std::fprintf(stderr, "fuzz_io: %s\n", what);
  std::abort();
}

template <class M>
bool same_bits(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 ||
          std::memcmp(a.data(), b.data(), sizeof(typename M::Scalar) * static_cast<size_t>(a.size())) == 0);
}

bool same_columns(const std::vector<RawColumn>& a, const std::vector<RawColumn>& b, bool ascii) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].name != b[i].name || a[i].type != b[i].type || a[i].is_list != b[i].is_list ||
        a[i].offsets != b[i].offsets)
      return false;
    if (a[i].bytes == b[i].bytes) continue;
    if (!ascii) return false;
    // Ascii text of a NaN does not keep its payload: compare by value, NaN equal to NaN.
    if (a[i].values() != b[i].values()) return false;
    for (size_t k = 0; k < a[i].values(); ++k) {
      const double x = a[i].value(k), y = b[i].value(k);
      if (!(x == y || (x != x && y != y))) return false;
    }
  }
  return true;
}

void compare(const MeshData& a, const MeshData& b, bool ascii_ply) {
  if (!same_bits(a.V, b.V)) bug("round trip changed V");
  if (a.F != b.F) bug("round trip changed F");
  if (a.polygon_sizes != b.polygon_sizes) bug("round trip changed polygon_sizes");
  if (!same_bits(a.vertex_colors, b.vertex_colors)) bug("round trip changed vertex_colors");
  if (a.vertex_colors.rows() && a.vertex_color_type != b.vertex_color_type)
    bug("round trip changed vertex_color_type");
  if (!same_bits(a.vertex_normals, b.vertex_normals)) bug("round trip changed vertex_normals");
  if (!same_bits(a.vertex_texcoords, b.vertex_texcoords)) bug("round trip changed vertex_texcoords");
  if (!same_bits(a.face_colors, b.face_colors)) bug("round trip changed face_colors");
  if (!same_bits(a.texcoords, b.texcoords)) bug("round trip changed texcoords");
  if (!same_bits(a.normals, b.normals)) bug("round trip changed normals");
  if (a.corner_texcoords != b.corner_texcoords) bug("round trip changed corner_texcoords");
  if (a.corner_normals != b.corner_normals) bug("round trip changed corner_normals");
  if (a.obj_statements.size() != b.obj_statements.size()) bug("round trip changed statements");
  for (size_t i = 0; i < a.obj_statements.size(); ++i)
    if (a.obj_statements[i].text != b.obj_statements[i].text ||
        a.obj_statements[i].polygons_before != b.obj_statements[i].polygons_before)
      bug("round trip changed a statement");
  if (!same_columns(a.vertex_extra, b.vertex_extra, ascii_ply)) bug("round trip changed vertex_extra");
  if (!same_columns(a.face_extra, b.face_extra, ascii_ply)) bug("round trip changed face_extra");
  if (a.elements.size() != b.elements.size()) bug("round trip changed elements");
  for (size_t i = 0; i < a.elements.size(); ++i)
    if (a.elements[i].name != b.elements[i].name || a.elements[i].count != b.elements[i].count ||
        !same_columns(a.elements[i].columns, b.elements[i].columns, ascii_ply))
      bug("round trip changed an element");
  if (a.comments != b.comments || a.obj_infos != b.obj_infos) bug("round trip changed comments");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Format format = static_cast<Format>(FUZZ_FORMAT);
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  MeshData mesh;
  ReadReport report;
  try {
    mesh = io_detail::read_memory(bytes, format, &report);
  } catch (const IoError&) {
    return 0;
  }
  try {
    validate_mesh_data(mesh);
  } catch (const InvalidMeshError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    bug("a mesh that was read fails validate_mesh_data");
  }
  const std::string out = io_detail::write_memory(mesh, format, report.binary);
  MeshData back;
  try {
    back = io_detail::read_memory(out, format);
  } catch (const IoError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    bug("what was written cannot be read back");
  }
  compare(mesh, back, format == Format::ply && !report.binary);
  return 0;
}
