// Wavefront OBJ: one pass over the lines. Keeps v (with r g b [a] colours), vt, vn, polygons with
// their per-corner vt/vn indices, and every other statement verbatim at its place.
#include <algorithm>
#include <unordered_set>

#include "io_detail.h"

namespace meshdenoise::io_detail {

namespace {

// Statements kept verbatim (they hold no faces). Anything else but v, vt, vn, f is an error.
const std::unordered_set<string_view>& kept_statements() {
  static const std::unordered_set<string_view> keys = {
      "vp",  "bevel", "lod",  "ctech", "c_interp", "usemap", "usemtl", "stech", "d_interp",
      "mtllib", "shadow_obj", "trace_obj", "o", "g", "s", "p", "cstype", "deg", "step", "bmat",
      "con", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "bsp", "bzp",
      "cdc", "cdp", "res", "l", "mg", "maplib"};
  return keys;
}

string_view trim(string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// A line ending in '\\' goes on in the next one (a comment's does not).
bool continues(string_view line) {
  line = trim(line);
  return !line.empty() && line.back() == '\\';
}

// `l` and `p` with relative indices made absolute: "l -2 -1" -> "l 5 6". False when a relative
// index points before the first vertex (or texture vertex).
bool absolute_indices(string_view line, long long nv, long long nvt, std::string& out) {
  Tokens t{line};
  string_view tok;
  t.next(tok);
  out = std::string(tok);
  while (t.next(tok)) {
    if (tok[0] == '#') {
      out += ' ';
      out += trim(string_view(tok.data(), static_cast<size_t>(line.data() + line.size() - tok.data())));
      break;
    }
    out += ' ';
    const size_t slash = tok.find('/');
    const string_view parts[2] = {tok.substr(0, slash),
                                  slash == string_view::npos ? string_view() : tok.substr(slash + 1)};
    for (int k = 0; k < 2; ++k) {
      if (k == 1) {
        if (slash == string_view::npos) break;
        out += '/';
      }
      long long i;
      const long long n = k == 0 ? nv : nvt;
      if (parse_int(parts[k], i) && i < 0) {
        if (-i > n) return false;
        out += std::to_string(n + i + 1);
      } else {
        out += parts[k];
      }
    }
  }
  return true;
}

}  // namespace

void read_obj(Input& in, MeshData& mesh, ReadReport& report) {
  const std::string& path = in.path();
  Staging<double, 3> V, VT, VN;
  Staging<double, 4> colors;
  int color_cols = -1;  // -1: not decided (no vertex yet); 0: none; 3 or 4
  bool colors_ok = true;
  int vt_cols = 2;
  bool tex_ok = true, nrm_ok = true;
  std::vector<int> ctex, cnrm;  // per corner, once some corner has one
  bool any_tex = false, any_nrm = false;
  PolygonBuilder polys;
  std::vector<int> corners, ftex, fnrm;
  long long max_index = 0, max_vt = 0, max_vn = 0;
  size_t max_index_line = 0, max_vt_line = 0, max_vn_line = 0;
  auto note = [&](std::string what) {
    for (const auto& n : report.notes)
      if (n == what) return;
    report.notes.push_back(std::move(what));
  };
  auto drop_tex = [&](size_t line, const std::string& why) {
    if (tex_ok) note("texture coordinates not kept: " + at_line(line) + why);
    tex_ok = false;
  };
  auto drop_nrm = [&](size_t line, const std::string& why) {
    if (nrm_ok) note("normals not kept: " + at_line(line) + why);
    nrm_ok = false;
  };

  string_view line;
  std::string joined;  // a statement continued over lines by a trailing '\\'
  while (in.line(line)) {
    const size_t line_no = in.line_number();
    if (continues(line) && trim(line).front() != '#') {
      joined.clear();
      for (bool more = true; more;) {
        more = continues(line);
        const string_view part = more ? trim(line).substr(0, trim(line).size() - 1) : line;
        joined.append(part.data(), part.size()).push_back(' ');
        if (more && !in.line(line)) break;
      }
      line = joined;
    }
    Tokens t{line};
    string_view key, tok;
    // A token starting with '#' ends the statement.
    auto next = [&]() { return t.next(tok) && tok[0] != '#'; };
    if (!t.next(key)) continue;
    if (key[0] == '#') {
      mesh.obj_statements.push_back(
          {polys.polygons, V.rows(), std::string(trim(line))});
      continue;
    }
    if (key == "v") {
      double* row = V.push();
      for (int k = 0; k < 3; ++k) {
        if (!next()) fail(path, at_line(line_no) + "vertex has fewer than 3 coordinates");
        if (const Num n = parse_double(tok, row[k]); n != Num::ok)
          fail(path, at_line(line_no) + "vertex " + coordinate_problem(n, tok));
      }
      double extra[4];
      int n_extra = 0;
      bool extra_ok = true;
      while (next()) {
        if (n_extra < 4 && parse_double(tok, extra[n_extra]) == Num::ok) {
          ++n_extra;
        } else {
          extra_ok = false;
          break;
        }
      }
      if (!extra_ok) {
        note(at_line(line_no) + "values after x y z that are not r g b [a] are not kept");
        n_extra = 0;
      }
      if (color_cols < 0) color_cols = (n_extra == 3 || n_extra == 4) ? n_extra : 0;
      if (n_extra == 1) note("vertex weights (v x y z w) are not kept");
      if (colors_ok && n_extra != color_cols && (n_extra >= 3 || color_cols > 0)) {
        note("vertex colors not kept: only some vertices have them (line " +
             std::to_string(line_no) + ")");
        colors_ok = false;
        colors.clear();
      }
      if (colors_ok && color_cols > 0) std::copy(extra, extra + 4, colors.push());
    } else if (key == "f") {
      corners.clear();
      ftex.clear();
      fnrm.clear();
      bool has_tex = false, has_nrm = false;
      const long long nv = static_cast<long long>(V.rows());
      while (next()) {
        const size_t slash = tok.find('/');
        const string_view index = tok.substr(0, slash);
        long long i;
        if (!parse_int(index, i))
          fail(path, at_line(line_no) + "face corner " + quoted(tok) +
                         " does not start with a vertex index");
        if (i == 0)
          fail(path, at_line(line_no) + "vertex index 0 is invalid (OBJ indices start at 1)");
        if (i > std::numeric_limits<int>::max() || i < -std::numeric_limits<int>::max())
          fail(path, at_line(line_no) + "vertex index " + quoted(index) + " is out of range");
        if (i < 0 && -i > nv)
          fail(path, at_line(line_no) + "relative vertex index " + std::to_string(i) +
                         " points before the first vertex (" + std::to_string(nv) +
                         " vertices defined so far)");
        if (i > max_index) {
          max_index = i;
          max_index_line = line_no;
        }
        corners.push_back(static_cast<int>(i < 0 ? nv + i : i - 1));
        // Optional /vt and /vn.
        int ti = -1, ni = -1;
        if (slash != string_view::npos) {
          const string_view rest = tok.substr(slash + 1);
          const size_t slash2 = rest.find('/');
          const string_view parts[2] = {
              rest.substr(0, slash2),
              slash2 == string_view::npos ? string_view() : rest.substr(slash2 + 1)};
          for (int k = 0; k < 2; ++k) {
            if (parts[k].empty()) continue;
            const long long count = static_cast<long long>(k == 0 ? VT.rows() : VN.rows());
            long long j;
            const bool ok = parse_int(parts[k], j) && j != 0 && j >= -count &&
                            j <= std::numeric_limits<int>::max();
            if (!ok) {
              const std::string why = "face corner " + quoted(tok) + " has an invalid " +
                                      (k == 0 ? "texture" : "normal") + " index";
              k == 0 ? drop_tex(line_no, why) : drop_nrm(line_no, why);
              continue;
            }
            if (k == 0 && j > max_vt) max_vt = j, max_vt_line = line_no;
            if (k == 1 && j > max_vn) max_vn = j, max_vn_line = line_no;
            (k == 0 ? ti : ni) = static_cast<int>(j < 0 ? count + j : j - 1);
          }
        }
        ftex.push_back(ti);
        fnrm.push_back(ni);
        has_tex |= ti >= 0;
        has_nrm |= ni >= 0;
      }
      if (corners.size() < 3)
        fail(path, at_line(line_no) + "face has " + std::to_string(corners.size()) +
                       " corners; at least 3 are needed");
      if (has_tex && !any_tex) {
        ctex.assign(polys.corners, -1);
        any_tex = true;
      }
      if (has_nrm && !any_nrm) {
        cnrm.assign(polys.corners, -1);
        any_nrm = true;
      }
      if (any_tex) ctex.insert(ctex.end(), ftex.begin(), ftex.end());
      if (any_nrm) cnrm.insert(cnrm.end(), fnrm.begin(), fnrm.end());
      polys.add(corners.data(), corners.size());
    } else if (key == "vt") {
      double* row = VT.push();
      row[0] = row[1] = row[2] = 0;
      int n = 0;
      while (next()) {
        if (n == 3 || parse_double(tok, row[n]) != Num::ok) {
          drop_tex(line_no, "'vt' needs 1 to 3 finite numbers");
          break;
        }
        ++n;
      }
      if (n == 0) drop_tex(line_no, "'vt' needs 1 to 3 finite numbers");
      vt_cols = std::max(vt_cols, n);
    } else if (key == "vn") {
      double* row = VN.push();
      int n = 0;
      while (n < 3 && next() && parse_double(tok, row[n]) == Num::ok) ++n;
      if (n < 3 || next()) drop_nrm(line_no, "'vn' needs 3 finite numbers");
    } else if (kept_statements().count(key)) {
      std::string text(trim(line));
      if ((key == "l" || key == "p") &&
          !absolute_indices(line, static_cast<long long>(V.rows()),
                            static_cast<long long>(VT.rows()), text)) {
        note(at_line(line_no) + "'" + std::string(key) +
             "' statement not kept: a relative index points before the first vertex");
        continue;
      }
      mesh.obj_statements.push_back({polys.polygons, V.rows(), std::move(text)});
    } else {
      fail(path, at_line(line_no) + "unknown OBJ statement " + quoted(key));
    }
  }
  const size_t nv = V.rows();
  if (polys.polygons == 0)
    fail(path, nv == 0 ? "the file has no vertices and no faces"
                       : "the file has no faces (" + std::to_string(nv) + " vertices only)");
  if (static_cast<unsigned long long>(max_index) > nv)
    fail(path, at_line(max_index_line) + "face references vertex " + std::to_string(max_index) +
                   ", but the file has only " + std::to_string(nv) + " vertices");
  if (static_cast<unsigned long long>(max_vt) > VT.rows())
    drop_tex(max_vt_line, "texture index " + std::to_string(max_vt) + " is beyond the " +
                              std::to_string(VT.rows()) + " 'vt' lines");
  if (static_cast<unsigned long long>(max_vn) > VN.rows())
    drop_nrm(max_vn_line, "normal index " + std::to_string(max_vn) + " is beyond the " +
                              std::to_string(VN.rows()) + " 'vn' lines");

  V.move_into(mesh.V);
  if (colors_ok && color_cols > 0) {
    colors.move_into(mesh.vertex_colors, color_cols);
    mesh.vertex_color_type = ScalarType::float64;
  }
  if (tex_ok && VT.rows() > 0) {
    VT.move_into(mesh.texcoords, vt_cols);
    if (any_tex) mesh.corner_texcoords = std::move(ctex);
  } else if (!tex_ok) {
    note("texture coordinates: " + std::to_string(VT.rows()) + " 'vt' lines dropped");
  }
  if (nrm_ok && VN.rows() > 0) {
    VN.move_into(mesh.normals);
    if (any_nrm) mesh.corner_normals = std::move(cnrm);
  } else if (!nrm_ok) {
    note("normals: " + std::to_string(VN.rows()) + " 'vn' lines dropped");
  }
  finish_mesh(path, mesh, polys, report);
}

// ------------------------------------------------------------------------------------ writing

void write_obj(Output& out, const MeshData& m) {
  const Eigen::Index nv = m.V.rows();
  for (const std::string& c : m.comments) out.put("# "), out.put(c), out.put('\n');
  for (const std::string& c : m.obj_infos) out.put("# obj_info "), out.put(c), out.put('\n');
  const auto& st = m.obj_statements;
  size_t s = 0;
  auto statements_until = [&](size_t polygons, size_t vertices) {
    for (; s < st.size() && st[s].polygons_before <= polygons && st[s].vertices_before <= vertices;
         ++s)
      out.put(st[s].text), out.put('\n');
  };
  statements_until(0, 0);

  const bool colors = m.vertex_colors.rows() > 0;
  const double scale = m.vertex_color_type == ScalarType::uint8 ? 1.0 / 255 : 1.0;
  for (Eigen::Index i = 0; i < nv; ++i) {
    out.put("v ");
    out.num(m.V(i, 0)), out.put(' '), out.num(m.V(i, 1)), out.put(' '), out.num(m.V(i, 2));
    if (colors)
      for (Eigen::Index k = 0; k < m.vertex_colors.cols(); ++k)
        out.put(' '), out.num(m.vertex_colors(i, k) * scale);
    out.put('\n');
  }
  // Per-corner attributes: OBJ's own, or one per vertex from PLY/OFF per-vertex arrays.
  const bool corner_tex = m.texcoords.rows() > 0 || m.vertex_texcoords.rows() > 0;
  const bool vertex_tex = m.texcoords.rows() == 0 && m.vertex_texcoords.rows() > 0;
  const TexCoords& tc = vertex_tex ? m.vertex_texcoords : m.texcoords;
  for (Eigen::Index i = 0; corner_tex && i < tc.rows(); ++i) {
    out.put("vt");
    for (Eigen::Index k = 0; k < tc.cols(); ++k) out.put(' '), out.num(tc(i, k));
    out.put('\n');
  }
  const bool vertex_nrm = m.normals.rows() == 0 && m.vertex_normals.rows() > 0;
  const Vectors& nr = vertex_nrm ? m.vertex_normals : m.normals;
  for (Eigen::Index i = 0; i < nr.rows(); ++i) {
    out.put("vn ");
    out.num(nr(i, 0)), out.put(' '), out.num(nr(i, 1)), out.put(' '), out.num(nr(i, 2));
    out.put('\n');
  }
  statements_until(0, static_cast<size_t>(nv));

  const size_t P = m.polygon_count();
  const bool has_ct = vertex_tex || !m.corner_texcoords.empty();
  const bool has_cn = vertex_nrm || !m.corner_normals.empty();
  Eigen::Index t = 0;
  size_t c = 0;
  auto corner = [&](int v) {
    out.put(' ');
    out.num(v + 1);
    const int ti = vertex_tex ? v : has_ct ? m.corner_texcoords[c] : -1;
    const int ni = vertex_nrm ? v : has_cn ? m.corner_normals[c] : -1;
    if (ti >= 0 || ni >= 0) {
      out.put('/');
      if (ti >= 0) out.num(ti + 1);
      if (ni >= 0) out.put('/'), out.num(ni + 1);
    }
    ++c;
  };
  for (size_t p = 0; p < P; ++p) {
    statements_until(p, static_cast<size_t>(nv));
    const int k = m.polygon_sizes.empty() ? 3 : m.polygon_sizes[p];
    out.put('f');
    corner(m.F(t, 0));
    corner(m.F(t, 1));
    for (int j = 0; j < k - 2; ++j, ++t) corner(m.F(t, 2));
    out.put('\n');
  }
  for (; s < st.size(); ++s) out.put(st[s].text), out.put('\n');
}

}  // namespace meshdenoise::io_detail
