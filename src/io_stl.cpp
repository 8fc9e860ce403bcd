// STL, binary (recognised by its exact size 84 + 50 N) or ascii (starts with `solid`): one pass,
// exactly coincident corners welded into one vertex (numbered in order of first appearance)
// through an open-addressing hash table.
#include <algorithm>
#include <bit>

#include "io_detail.h"

namespace meshdenoise::io_detail {

namespace {

// Welds corners: a position seen before gets its first index. -0.0 and 0.0 weld (they compare
// equal), the first one seen is kept.
class Welder {
 public:
  Welder() : slots_(1024, -1) {}
  int add(const double p[3]) {
    if (2 * (points_.rows() + 1) > slots_.size()) grow();
    const size_t mask = slots_.size() - 1;
    for (size_t h = hash(p) & mask;; h = (h + 1) & mask) {
      const int s = slots_[h];
      if (s < 0) {
        const int id = static_cast<int>(points_.rows());
        std::copy(p, p + 3, points_.push());
        slots_[h] = id;
        return id;
      }
      const double* q = points_.row(static_cast<size_t>(s));
      if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) return s;
    }
  }
  Staging<double, 3>& points() { return points_; }
  void release() { std::vector<int>().swap(slots_); }

 private:
  static size_t hash(const double p[3]) {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (int k = 0; k < 3; ++k) {
      const double x = p[k] == 0 ? 0.0 : p[k];  // -0.0 hashes as 0.0
      h ^= std::bit_cast<std::uint64_t>(x) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      h *= 0xff51afd7ed558ccdULL;
    }
    return static_cast<size_t>(h ^ (h >> 33));
  }
  void grow() {
    std::vector<int> bigger(slots_.size() * 2, -1);
    const size_t mask = bigger.size() - 1;
    for (size_t i = 0; i < points_.rows(); ++i) {
      size_t h = hash(points_.row(i)) & mask;
      while (bigger[h] >= 0) h = (h + 1) & mask;
      bigger[h] = static_cast<int>(i);
    }
    slots_.swap(bigger);
  }
  std::vector<int> slots_;
  Staging<double, 3> points_;
};

bool is_keyword(string_view tok) {
  return tok == "solid" || tok == "endsolid" || tok == "facet" || tok == "endfacet" ||
         tok == "vertex";
}

std::uint32_t le32(const char* p) {
  std::uint32_t n = 0;
  for (int k = 3; k >= 0; --k) n = (n << 8) | static_cast<unsigned char>(p[k]);
  return n;
}

float le_float(const char* p) { return std::bit_cast<float>(le32(p)); }

void finish(const std::string& path, MeshData& mesh, Welder& weld, PolygonBuilder& polys,
            ReadReport& report) {
  weld.release();
  report.welded_vertices = static_cast<int>(
      std::min<size_t>(polys.corners - weld.points().rows(), std::numeric_limits<int>::max()));
  weld.points().move_into(mesh.V);
  finish_mesh(path, mesh, polys, report);
}

}  // namespace

void read_stl(Input& in, MeshData& mesh, ReadReport& report) {
  const std::string& path = in.path();
  Welder weld;
  PolygonBuilder polys;
  const string_view peeked = in.peek(84);
  char head[84] = {};
  std::memcpy(head, peeked.data(), peeked.size());
  if (peeked.size() == 84 && 84 + 50ULL * le32(head + 80) == in.size()) {
    const std::uint32_t n = le32(head + 80);
    if (n == 0) fail(path, "the file has no faces (binary STL with 0 triangles)");
    report.binary = true;
    in.bytes(84);
    bool attributes = false;
    for (std::uint32_t f = 0; f < n;) {
      const std::uint32_t chunk = std::min<std::uint32_t>(n - f, 20000);
      const char* p = in.bytes(50 * size_t(chunk));
      if (!p) fail(path, "read error (the file changed while it was read?)");
      for (std::uint32_t j = 0; j < chunk; ++j, ++f, p += 50) {
        int c[3];
        for (int k = 0; k < 3; ++k) {
          double x[3];
          for (int d = 0; d < 3; ++d) {
            x[d] = le_float(p + 12 + 12 * k + 4 * d);
            if (!std::isfinite(x[d]))
              fail(path, "triangle " + std::to_string(f) +
                             " has a non-finite vertex coordinate (NaN or inf)");
          }
          c[k] = weld.add(x);
        }
        attributes = attributes || p[48] != 0 || p[49] != 0;
        polys.add(c, 3);
      }
    }
    if (attributes)
      report.notes.push_back("binary STL attribute bytes (some tools store a colour there) not kept");
    return finish(path, mesh, weld, polys, report);
  }

  // Not a binary STL of the right size. Control bytes (binary STL headers are often padded with
  // NULs) mean binary data whose triangle count does not match the size, even when the header
  // starts with "solid" as many writers make it.
  const auto binary_size_problem = [&](const std::string& lead) {
    const std::uint32_t n = le32(head + 80);
    fail(path, lead + "binary STL header declares " + std::to_string(n) +
                   " triangles, which need " + std::to_string(84 + 50ULL * n) +
                   " bytes, but the file has " + std::to_string(in.size()) +
                   " (truncated, or not an STL file)");
  };
  if (in.size() >= 84) {
    const string_view start = in.peek(4096);
    if (std::any_of(start.begin(), start.end(), [](char c) {
          const auto u = static_cast<unsigned char>(c);
          return (u < 0x20 && !is_space(c)) || u == 0x7f;
        }))
      binary_size_problem(start.substr(0, 5) == "solid"
                              ? "starts with 'solid' but holds binary data; its "
                              : "");
  }

  // ascii
  TokenStream tokens(in);
  string_view tok;
  auto token = [&] { return tokens.next(tok); };
  // Skips a solid's name (the rest of the line), refusing keywords.
  auto skip_name = [&]() {
    while (tokens.next_in_line(tok))
      if (is_keyword(tok))
        fail(path, at_line(tokens.line()) + "solid name contains the keyword " + quoted(tok));
  };
  if (!token() || tok != "solid") {
    if (in.size() < 84) fail(path, "neither ascii STL (no 'solid') nor binary STL (too short)");
    binary_size_problem("");
  }
  // Grammar: (solid NAME (facet ... vertex x y z x3 ... endfacet)* endsolid NAME)+
  skip_name();
  bool in_solid = true;
  while (token()) {
    if (!in_solid) {
      if (tok != "solid")
        fail(path, at_line(tokens.line()) + "unexpected " + quoted(tok) + " after 'endsolid'");
      skip_name();
      in_solid = true;
    } else if (tok == "endsolid") {
      skip_name();
      in_solid = false;
    } else if (tok == "facet") {
      const size_t facet_line = tokens.line();
      int corners = 0;
      int c[3];
      for (;;) {
        if (!token())
          fail(path, "the file ends inside the facet of line " + std::to_string(facet_line) +
                         " (truncated)");
        if (tok == "endfacet") break;
        if (tok == "facet" || tok == "solid" || tok == "endsolid")
          fail(path, at_line(tokens.line()) + "the facet of line " + std::to_string(facet_line) +
                         " is not closed by 'endfacet'");
        if (tok != "vertex") continue;  // normal, outer loop, endloop: ignored
        if (corners == 3)
          fail(path, at_line(tokens.line()) + "facet has more than 3 vertices (STL holds triangles only)");
        double x[3];
        for (int k = 0; k < 3; ++k) {
          if (!token())
            fail(path, "the file ends inside the facet of line " + std::to_string(facet_line) +
                           " (truncated)");
          if (const Num n = parse_double(tok, x[k]); n != Num::ok)
            fail(path, at_line(tokens.line()) + "vertex " + coordinate_problem(n, tok));
        }
        c[corners++] = weld.add(x);
      }
      if (corners < 3)
        fail(path, at_line(tokens.line()) + "facet has " + std::to_string(corners) + " vertices; 3 are needed");
      polys.add(c, 3);
    } else {
      fail(path, at_line(tokens.line()) + "unexpected " + quoted(tok) + " (expected 'facet' or 'endsolid')");
    }
  }
  if (in_solid) fail(path, "the file ends before 'endsolid' (truncated?)");
  if (polys.polygons == 0) fail(path, "the file has no faces (ascii STL without facets)");
  finish(path, mesh, weld, polys, report);
}

// ------------------------------------------------------------------------------------ writing

void write_stl(Output& out, const MeshData& m, bool binary) {
  const Eigen::Index n = m.F.rows();
  auto normal = [&](Eigen::Index f) {
    const Eigen::RowVector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Eigen::RowVector3d x = (b - a).cross(c - a);
    const double len = x.norm();
    return len > 0 ? Eigen::RowVector3d(x / len) : Eigen::RowVector3d::Zero();
  };
  if (binary) {
    std::string header = "binary STL written by meshdenoise";
    header.resize(80, ' ');
    out.put(header);
    out.raw(static_cast<std::uint32_t>(n));
    for (Eigen::Index f = 0; f < n; ++f) {
      const Eigen::RowVector3d nr = normal(f);
      for (int d = 0; d < 3; ++d) out.raw(static_cast<float>(nr(d)));
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d) out.raw(static_cast<float>(m.V(m.F(f, k), d)));
      out.raw(std::uint16_t{0});
    }
    return;
  }
  out.put("solid meshdenoise\n");
  for (Eigen::Index f = 0; f < n; ++f) {
    const Eigen::RowVector3d nr = normal(f);
    out.put("facet normal "), out.num(nr(0)), out.put(' '), out.num(nr(1)), out.put(' '),
        out.num(nr(2)), out.put("\n outer loop\n");
    for (int k = 0; k < 3; ++k) {
      const int v = m.F(f, k);
      out.put("  vertex "), out.num(m.V(v, 0)), out.put(' '), out.num(m.V(v, 1)), out.put(' '),
          out.num(m.V(v, 2)), out.put('\n');
    }
    out.put(" endloop\nendfacet\n");
  }
  out.put("endsolid meshdenoise\n");
}

}  // namespace meshdenoise::io_detail
