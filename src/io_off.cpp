// ASCII OFF with the ST, C, N prefixes: one pass over the lines. Keeps vertex normals (N), vertex
// colours (C), texture coordinates (ST), face colours and full-line comments.
#include <algorithm>

#include "io_detail.h"

namespace meshdenoise::io_detail {

namespace {

string_view trim(string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// The next line with content (before any '#'); full-line comments go to `comments`.
bool content_line(Input& in, string_view& out, std::vector<std::string>* comments) {
  string_view line;
  while (in.line(line)) {
    const string_view t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      if (comments) comments->emplace_back(trim(t.substr(1)));
      continue;
    }
    out = line.substr(0, line.find('#'));
    return true;
  }
  return false;
}

bool is_integer_text(string_view tok) {
  long long v;
  return parse_int(tok, v);
}

// A colour attribute read as doubles: uint8 when every value was written as an integer in
// 0..255 (the OFF convention for integer colours), float64 (0..1) otherwise.
struct ColorColumn {
  Staging<double, 4> rows;
  int cols = -1;  // -1 undecided, 0 none, 3 or 4
  bool ok = true, integers = true;
};

}  // namespace

void read_off(Input& in, MeshData& mesh, ReadReport& report) {
  const std::string& path = in.path();
  string_view line;
  if (!content_line(in, line, &mesh.comments))
    fail(path, "missing OFF header (the file holds only comments)");
  size_t kw_pos = 0;
  while (kw_pos < line.size() && is_space(line[kw_pos])) ++kw_pos;
  size_t kw_end = kw_pos;
  while (kw_end < line.size() && std::isalnum(static_cast<unsigned char>(line[kw_end]))) ++kw_end;
  const string_view kw = line.substr(kw_pos, kw_end - kw_pos);
  if (kw.size() < 3 || kw.substr(kw.size() - 3) != "OFF") {
    if (kw.size() >= 4 && kw.substr(kw.size() - 4) == "SKEL")
      fail(path, "SKEL files are not supported (they hold no faces)");
    fail(path, "missing OFF header: the file starts with " +
                   quoted(kw.empty() ? line.substr(kw_pos, 1) : kw));
  }
  string_view prefix = kw.substr(0, kw.size() - 3);
  bool st = false, col = false, nrm = false;
  if (prefix.substr(0, 2) == "ST") prefix.remove_prefix(2), st = true;
  if (!prefix.empty() && prefix[0] == 'C') prefix.remove_prefix(1), col = true;
  if (!prefix.empty() && prefix[0] == 'N') prefix.remove_prefix(1), nrm = true;
  if (!prefix.empty())
    fail(path, "unsupported OFF variant " + quoted(kw) +
                   " (homogeneous 4OFF and n-dimensional nOFF are not read)");
  if (kw_end < line.size() && !is_space(line[kw_end]))
    fail(path, "malformed OFF header keyword " + quoted(line.substr(kw_pos, kw_end - kw_pos + 1)));

  // The counts: on the keyword's line or the next line with content.
  string_view counts = line.substr(kw_end);
  size_t counts_line = in.line_number();
  {
    Tokens probe{counts};
    string_view tok;
    if (!probe.next(tok)) {
      if (!content_line(in, counts, &mesh.comments))
        fail(path, "the OFF header has no vertex and face counts");
      counts_line = in.line_number();
    }
  }
  Tokens t{counts};
  string_view tv, tf, te, extra;
  long long nv = -1, nf = -1, ne = 0;
  if (t.next(tv) && tv == "BINARY") fail(path, "binary OFF is not supported");
  if (tv.empty() || !std::isdigit(static_cast<unsigned char>(tv[0])) || !parse_int(tv, nv) ||
      !t.next(tf) || !parse_int(tf, nf) || !t.next(te) || !parse_int(te, ne) || t.next(extra))
    fail(path, at_line(counts_line) + "expected the counts 'vertices faces edges' on one line");
  if (nv < 0 || nf < 0 || nv + nf > 1'000'000'000)
    fail(path, at_line(counts_line) + "vertex or face count out of range");
  // Each vertex line takes at least 6 bytes ("0 0 0\n"), each face at least 8 ("3 0 1 2\n").
  const unsigned long long need = 6ULL * nv + 8ULL * nf, left = in.remaining() + 1;
  if (need > left + 1)
    fail(path, "the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                   " faces, which need at least " + std::to_string(need - 1) + " bytes, but only " +
                   std::to_string(left) +
                   " follow the header (truncated, or the counts are wrong)");

  auto note = [&](const std::string& what) { report.notes.push_back(what); };
  mesh.V.resize(nv, 3);
  Staging<double, 3> normals;
  Staging<double, 2> uv;
  bool nrm_ok = nrm, st_ok = st, plain_extra_noted = false;
  ColorColumn vc, fc;
  if (!col) vc.cols = 0;
  string_view tok;
  for (long long v = 0; v < nv; ++v) {
    if (!content_line(in, line, &mesh.comments))
      fail(path, "the file ends after " + std::to_string(v) + " of the " + std::to_string(nv) +
                     " vertices the header declares (truncated?)");
    const size_t ln = in.line_number();
    Tokens vt{line};
    for (int k = 0; k < 3; ++k) {
      if (!vt.next(tok)) fail(path, at_line(ln) + "vertex has fewer than 3 coordinates");
      if (const Num n = parse_double(tok, mesh.V(v, k)); n != Num::ok)
        fail(path, at_line(ln) + "vertex " + coordinate_problem(n, tok));
    }
    if (!nrm && !col && !st) {  // plain OFF: values after x y z are not kept, but said so
      if (!plain_extra_noted && vt.next(tok)) {
        note("OFF vertex values after x y z not kept: " + at_line(ln) +
             "a plain OFF header declares none (COFF, NOFF or STOFF name colours, normals, "
             "texture coordinates)");
        plain_extra_noted = true;
      }
      continue;
    }
    double x[12];
    string_view toks[12];
    int n = 0;
    bool numbers = true;
    while (vt.next(tok)) {
      if (n == 12 || parse_double(tok, x[n]) != Num::ok) {
        numbers = false;
        break;
      }
      toks[n++] = tok;
    }
    const int nc = n - (nrm ? 3 : 0) - (st ? 2 : 0);  // colour values
    const bool fits = numbers && nc >= 0 && (!col || nc == 3 || nc == 4) && (col || nc == 0);
    if (!fits) {
      if (nrm_ok || st_ok || (vc.ok && col))
        note("OFF vertex attributes not kept: " + at_line(ln) + "expected " +
             std::string(nrm ? "nx ny nz " : "") + (col ? "r g b [a] " : "") + (st ? "s t " : "") +
             "after x y z");
      nrm_ok = st_ok = false;
      vc.ok = false;
      continue;
    }
    int at = 0;
    if (nrm) {
      if (nrm_ok) std::copy(x, x + 3, normals.push());
      at = 3;
    }
    if (col) {
      if (vc.cols < 0) vc.cols = nc;
      if (vc.ok && nc != vc.cols) {
        note("OFF vertex colors not kept: " + at_line(ln) + "some have 3 values, some 4");
        vc.ok = false;
      }
      if (vc.ok) {
        double* r = vc.rows.push();
        for (int k = 0; k < nc; ++k) {
          r[k] = x[at + k];
          vc.integers = vc.integers && is_integer_text(toks[at + k]) && x[at + k] >= 0 &&
                        x[at + k] <= 255;
        }
      }
      at += nc;
    }
    if (st && st_ok) std::copy(x + at, x + at + 2, uv.push());
  }

  PolygonBuilder polys;
  std::vector<int> corners;
  for (long long f = 0; f < nf; ++f) {
    if (!content_line(in, line, &mesh.comments))
      fail(path, "the file ends after " + std::to_string(f) + " of the " + std::to_string(nf) +
                     " faces the header declares (truncated?)");
    const size_t ln = in.line_number();
    Tokens ft{line};
    long long n = 0;
    if (!ft.next(tok) || !parse_int(tok, n))
      fail(path, at_line(ln) + "face does not start with its corner count");
    if (n < 3)
      fail(path, at_line(ln) + "face has " + std::to_string(n) + " corners; at least 3 are needed");
    corners.clear();
    for (long long k = 0; k < n; ++k) {
      long long i;
      if (!ft.next(tok))
        fail(path, at_line(ln) + "face declares " + std::to_string(n) + " corners but lists " +
                       std::to_string(k));
      if (!parse_int(tok, i))
        fail(path, at_line(ln) + "vertex index " + quoted(tok) + " is not an integer");
      if (i < 0 || i >= nv)
        fail(path, at_line(ln) + "face references vertex " + std::to_string(i) +
                       ", but the file has " + std::to_string(nv) +
                       " vertices (indices start at 0)");
      corners.push_back(static_cast<int>(i));
    }
    polys.add(corners.data(), corners.size());
    // Optional colour after the indices: r g b [a] (a one-value colour map index is not kept).
    double x[4];
    bool integers = true;
    int nc = 0;
    bool numbers = true;
    while (ft.next(tok)) {
      if (nc == 4 || parse_double(tok, x[nc]) != Num::ok) {
        numbers = false;
        break;
      }
      integers = integers && is_integer_text(tok) && x[nc] >= 0 && x[nc] <= 255;
      ++nc;
    }
    if (fc.cols < 0) fc.cols = nc == 3 || nc == 4 ? nc : 0;
    if (fc.ok && (!numbers || nc != fc.cols)) {
      if (fc.cols > 0 || nc > 0)
        note("OFF face colors not kept: " + at_line(ln) +
             (numbers ? "only some faces have them, or with different counts"
                      : "values after the indices are not a colour"));
      fc.ok = false;
      fc.rows.clear();
    }
    if (fc.ok && fc.cols > 0) {
      std::copy(x, x + 4, fc.rows.push());
      fc.integers = fc.integers && integers;
    }
  }
  if (content_line(in, line, nullptr))
    fail(path, at_line(in.line_number()) + "unexpected data after the " + std::to_string(nf) +
                   " faces the header declares (are the counts wrong?)");
  if (nf == 0) fail(path, "the file has no faces (the header declares 0)");

  if (nrm && nrm_ok) {
    normals.move_into(mesh.vertex_normals);
    mesh.normal_type = ScalarType::float64;
  }
  if (st && st_ok) {
    uv.move_into(mesh.vertex_texcoords);
    mesh.texcoord_type = ScalarType::float64;
  }
  // Integer colours are whole numbers 0..255: "-0" is 0.
  if (col && vc.ok && vc.cols > 0) {
    vc.rows.move_into(mesh.vertex_colors, vc.cols);
    mesh.vertex_color_type = vc.integers ? ScalarType::uint8 : ScalarType::float64;
    if (vc.integers) mesh.vertex_colors.array() += 0.0;
  }
  if (fc.ok && fc.cols > 0) {
    fc.rows.move_into(mesh.face_colors, fc.cols);
    mesh.face_color_type = fc.integers ? ScalarType::uint8 : ScalarType::float64;
    if (fc.integers) mesh.face_colors.array() += 0.0;
  }
  finish_mesh(path, mesh, polys, report);
}

// ------------------------------------------------------------------------------------ writing

namespace {

// A colour value: integers for uint8, and float values always with a '.' or an exponent, so that
// the reader tells them apart again (1.0 is a float colour, 1 an integer one).
void color_value(Output& out, double x, ScalarType type) {
  if (type == ScalarType::uint8 || !std::isfinite(x)) return out.value(x, type);
  char tmp[64];
  const auto r = type == ScalarType::float32 ? std::to_chars(tmp, tmp + 60, static_cast<float>(x))
                                             : std::to_chars(tmp, tmp + 60, x);
  std::string_view s(tmp, static_cast<size_t>(r.ptr - tmp));
  out.put(s);
  if (s.find_first_of(".e") == std::string_view::npos) out.put(".0");
}

}  // namespace

void write_off(Output& out, const MeshData& m) {
  TexCoords uv = m.vertex_texcoords;
  if (uv.rows() == 0 && m.texcoords.rows() > 0) per_vertex_texcoords(m, uv);
  Vectors nr = m.vertex_normals;
  if (nr.rows() == 0 && m.normals.rows() > 0) per_vertex_normals(m, nr);
  const bool st = uv.rows() > 0, n = nr.rows() > 0, c = m.vertex_colors.rows() > 0;
  out.put(st ? "ST" : ""), out.put(c ? "C" : ""), out.put(n ? "N" : ""), out.put("OFF\n");
  for (const std::string& line : m.comments) out.put("# "), out.put(line), out.put('\n');
  for (const ObjStatement& s : m.obj_statements)
    if (!s.text.empty() && s.text[0] == '#') out.put(s.text), out.put('\n');
  const size_t P = m.polygon_count();
  out.num(m.V.rows()), out.put(' '), out.num(P), out.put(" 0\n");
  // uint8 colours are written 0..255, float ones 0..1, as the OFF convention reads them.
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    out.num(m.V(i, 0)), out.put(' '), out.num(m.V(i, 1)), out.put(' '), out.num(m.V(i, 2));
    if (n) out.put(' '), out.num(nr(i, 0)), out.put(' '), out.num(nr(i, 1)), out.put(' '),
        out.num(nr(i, 2));
    if (c)
      for (Eigen::Index k = 0; k < m.vertex_colors.cols(); ++k)
        out.put(' '), color_value(out, m.vertex_colors(i, k), m.vertex_color_type);
    if (st) out.put(' '), out.num(uv(i, 0)), out.put(' '), out.num(uv(i, 1));
    out.put('\n');
  }
  const bool fc = m.face_colors.rows() > 0;
  Eigen::Index t = 0;
  for (size_t p = 0; p < P; ++p) {
    const int k = m.polygon_sizes.empty() ? 3 : m.polygon_sizes[p];
    out.num(k), out.put(' '), out.num(m.F(t, 0)), out.put(' '), out.num(m.F(t, 1));
    for (int j = 0; j < k - 2; ++j, ++t) out.put(' '), out.num(m.F(t, 2));
    if (fc)
      for (Eigen::Index q = 0; q < m.face_colors.cols(); ++q)
        out.put(' '), color_value(out, m.face_colors(static_cast<Eigen::Index>(p), q), m.face_color_type);
    out.put('\n');
  }
}

}  // namespace meshdenoise::io_detail
