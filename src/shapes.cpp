#include "meshdenoise/shapes.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <unordered_map>
#include <vector>

#include "meshdenoise/errors.h"
#include "meshdenoise/topology.h"

namespace meshdenoise {

namespace {

void check_range(const char* name, long long value, long long lo, long long hi) {
  if (value < lo || value > hi)
    throw InvalidParameterError(std::string(name) + " = " + std::to_string(value) +
                                " is out of range [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
}

// Exact at both ends (u = 0 gives a, u = 1 gives b), so shared corners coincide bit for bit.
double lerp(double a, double b, double u) { return (1 - u) * a + u * b; }

int round_int(double x) { return static_cast<int>(std::lround(x)); }

// Accumulates vertices and triangles; shared vertices are shared by index, never welded later.
struct Builder {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<int, 3>> faces;

  int add(double x, double y, double z) {
    vertices.push_back({x, y, z});
    return static_cast<int>(vertices.size()) - 1;
  }
  void tri(int a, int b, int c) { faces.push_back({a, b, c}); }

  // Quad grid idx[a][b] split into triangles whose normal is d(a) x d(b).
  void grid(const std::vector<std::vector<int>>& idx) {
    for (size_t a = 0; a + 1 < idx.size(); ++a)
      for (size_t b = 0; b + 1 < idx[a].size(); ++b) {
        tri(idx[a][b], idx[a + 1][b], idx[a + 1][b + 1]);
        tri(idx[a][b], idx[a + 1][b + 1], idx[a][b + 1]);
      }
  }

  // Strip between two closed rings x and y, both ordered by a common parameter t = j / size in
  // [0, 1) (a single-vertex ring is a pole). Walks both rings in parameter order, one triangle per
  // step, so it makes #x + #y triangles; their normal is (y - x) x (direction of increasing t).
  void zip(const std::vector<int>& x, const std::vector<int>& y) {
    const long long nx = static_cast<long long>(x.size()), ny = static_cast<long long>(y.size());
    if (nx == 1) {
      for (long long j = 0; j < ny; ++j) tri(x[0], y[j], y[(j + 1) % ny]);
      return;
    }
    long long i = 0, j = 0;
    while (i < nx || j < ny) {
      // Advance the ring whose next parameter is smaller; integer comparison, no rounding.
      const bool advance_x = j == ny || (i < nx && (i + 1) * ny <= (j + 1) * nx);
      if (advance_x) {
        tri(x[i % nx], y[j % ny], x[(i + 1) % nx]);
        ++i;
      } else {
        tri(x[i % nx], y[j % ny], y[(j + 1) % ny]);
        ++j;
      }
    }
  }

  TriMesh mesh() const {
    TriMesh m;
    m.V.resize(static_cast<Eigen::Index>(vertices.size()), 3);
    for (size_t v = 0; v < vertices.size(); ++v)
      for (int c = 0; c < 3; ++c) m.V(static_cast<Eigen::Index>(v), c) = vertices[v][c];
    m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
    for (size_t f = 0; f < faces.size(); ++f)
      for (int c = 0; c < 3; ++c) m.F(static_cast<Eigen::Index>(f), c) = faces[f][c];
    return m;
  }
};

// Surface of the box [lo, hi] on a lattice with n[d] segments along axis d. Lattice points are
// created once and looked up by their integer coordinates, which welds the faces' shared edges.
struct BoxLattice {
  Builder& b;
  std::array<int, 3> n;
  std::array<double, 3> lo, hi;
  std::unordered_map<std::int64_t, int> index;

  int at(std::array<int, 3> p) {
    const std::int64_t key =
        (static_cast<std::int64_t>(p[0]) * (n[1] + 1) + p[1]) * (n[2] + 1) + p[2];
    const auto it = index.find(key);
    if (it != index.end()) return it->second;
    double c[3];
    for (int d = 0; d < 3; ++d) c[d] = lerp(lo[d], hi[d], static_cast<double>(p[d]) / n[d]);
    return index[key] = b.add(c[0], c[1], c[2]);
  }

  // The face of the box normal to axis d at lattice coordinate 0 or n[d], outward.
  void face(int d, bool high) {
    int u = (d + 1) % 3, v = (d + 2) % 3;  // e_u x e_v = e_d
    if (!high) std::swap(u, v);
    std::vector<std::vector<int>> idx(static_cast<size_t>(n[u] + 1),
                                      std::vector<int>(static_cast<size_t>(n[v] + 1)));
    for (int a = 0; a <= n[u]; ++a)
      for (int c = 0; c <= n[v]; ++c) {
        std::array<int, 3> p{};
        p[d] = high ? n[d] : 0;
        p[u] = a;
        p[v] = c;
        idx[static_cast<size_t>(a)][static_cast<size_t>(c)] = at(p);
      }
    b.grid(idx);
  }
};

}  // namespace

TriMesh plane_grid(int n, double size) {
  check_range("plane_grid n", n, 1, 4000);
  if (!(size > 0 && size <= 1e12))
    throw InvalidParameterError("plane_grid size = " + std::to_string(size) +
                                " is out of range (0, 1e12]");
  Builder b;
  std::vector<std::vector<int>> idx(static_cast<size_t>(n + 1), std::vector<int>(n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      idx[i][j] = b.add(lerp(-size / 2, size / 2, static_cast<double>(i) / n),
                        lerp(-size / 2, size / 2, static_cast<double>(j) / n), 0.0);
  b.grid(idx);  // idx[i][j]: x along the first index, y along the second, normal +z
  return b.mesh();
}

TriMesh cube(int n) {
  check_range("cube n", n, 1, 1000);
  Builder b;
  BoxLattice box{b, {n, n, n}, {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, {}};
  for (int d = 0; d < 3; ++d) {
    box.face(d, false);
    box.face(d, true);
  }
  return b.mesh();
}

TriMesh subdivide_midpoint(const TriMesh& mesh) {
  validate_mesh(mesh);
  const Topology topo = build_topology(mesh.F, static_cast<int>(mesh.V.rows()));
  const Eigen::Index nv = mesh.V.rows();
  TriMesh out;
  out.V.resize(nv + topo.num_edges(), 3);
  out.V.topRows(nv) = mesh.V;
  for (int e = 0; e < topo.num_edges(); ++e)
    out.V.row(nv + e) = 0.5 * (mesh.V.row(topo.edges(e, 0)) + mesh.V.row(topo.edges(e, 1)));
  out.F.resize(4 * mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    // face_edges(f, k) is opposite corner k; m_k its midpoint.
    const int v0 = mesh.F(f, 0), v1 = mesh.F(f, 1), v2 = mesh.F(f, 2);
    const int m0 = static_cast<int>(nv) + topo.face_edges(f, 0);
    const int m1 = static_cast<int>(nv) + topo.face_edges(f, 1);
    const int m2 = static_cast<int>(nv) + topo.face_edges(f, 2);
    out.F.row(4 * f + 0) << v0, m2, m1;
    out.F.row(4 * f + 1) << v1, m0, m2;
    out.F.row(4 * f + 2) << v2, m1, m0;
    out.F.row(4 * f + 3) << m0, m1, m2;
  }
  return out;
}

TriMesh icosphere(int subdivisions) {
  check_range("icosphere subdivisions", subdivisions, 0, 9);
  const double p = (1 + std::sqrt(5.0)) / 2;
  Vertices V(12, 3);
  V << -1, p, 0, 1, p, 0, -1, -p, 0, 1, -p, 0, 0, -1, p, 0, 1, p, 0, -1, -p, 0, 1, -p, p, 0, -1,
      p, 0, 1, -p, 0, -1, -p, 0, 1;
  V.rowwise().normalize();
  Faces F(20, 3);
  F << 0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7,
      1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9,
      8, 1;
  // The icosahedron is convex and centred: outward means normal . centroid > 0.
  for (int f = 0; f < 20; ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    if ((b - a).cross(c - a).dot(a + b + c) < 0) std::swap(F(f, 1), F(f, 2));
  }
  TriMesh m{V, F};
  for (int s = 0; s < subdivisions; ++s) {
    // The new vertices (#V onwards, one per edge) are projected onto the sphere.
    const Eigen::Index nv = m.V.rows();
    m = subdivide_midpoint(m);
    m.V.bottomRows(m.V.rows() - nv).rowwise().normalize();
  }
  return m;
}

TriMesh cad_part(int resolution) {
  check_range("cad_part resolution", resolution, 4, 1000);
  constexpr double a = 1.0;          // box half-width in x and y
  constexpr double box_top = 0.6;    // box height
  constexpr double radius = 0.5;     // boss radius
  constexpr double boss_top = 1.1;   // z of the boss's flat top
  constexpr double pi = std::numbers::pi;
  const int n = resolution;
  const double h = 2 * a / n;  // target edge length

  Builder b;
  // Box without its top face; the top is the annulus between the square and the boss.
  const int nz = std::max(1, round_int(box_top / h));
  BoxLattice box{b, {n, n, nz}, {-a, -a, 0.0}, {a, a, box_top}, {}};
  box.face(0, false);
  box.face(0, true);
  box.face(1, false);
  box.face(1, true);
  box.face(2, false);

  // Rings are counter-clockwise seen from +z and parametrised by t in [0, 1), t = 0 at the
  // square's corner (-a, -a) and at angle -3pi/4 on circles, so all rings start aligned.
  const auto circle_point = [&](double r, double t) {
    const double angle = -0.75 * pi + 2 * pi * t;
    return std::array<double, 2>{r * std::cos(angle), r * std::sin(angle)};
  };
  const auto square_point = [&](double t) {  // arc-length parameter along the square
    const double q = 4 * t;
    const int side = std::min(3, static_cast<int>(q));
    const double u = q - side;
    switch (side) {
      case 0: return std::array<double, 2>{lerp(-a, a, u), -a};
      case 1: return std::array<double, 2>{a, lerp(-a, a, u)};
      case 2: return std::array<double, 2>{lerp(a, -a, u), a};
      default: return std::array<double, 2>{-a, lerp(a, -a, u)};
    }
  };
  const auto circle_ring = [&](double r, int count, double z) {
    std::vector<int> ring(static_cast<size_t>(count));
    for (int j = 0; j < count; ++j) {
      const auto p = circle_point(r, static_cast<double>(j) / count);
      ring[static_cast<size_t>(j)] = b.add(p[0], p[1], z);
    }
    return ring;
  };

  // Top face of the box: rings morphing from the boss's circle (s = 0) to the square (s = 1),
  // the vertex count growing linearly so the spacing along each ring stays about h.
  const int m0 = round_int(2 * pi * radius / h);  // vertices around the boss
  const std::vector<int> boss_base = circle_ring(radius, m0, box_top);
  std::vector<int> square(static_cast<size_t>(4 * n));
  for (int j = 0; j < 4 * n; ++j) {
    const int side = j / n, u = j % n;
    const std::array<int, 4> x{u, n, n - u, 0}, y{0, u, n, n - u};
    square[static_cast<size_t>(j)] = box.at({x[side], y[side], nz});
  }
  const double mean_gap = a * (1 + std::numbers::sqrt2) / 2 - radius;  // side middle to corner
  const int rings = std::max(1, round_int(mean_gap / h));
  std::vector<int> inner = boss_base;
  for (int k = 1; k < rings; ++k) {
    const double s = static_cast<double>(k) / rings;
    const int count = round_int(lerp(m0, 4 * n, s));
    std::vector<int> ring(static_cast<size_t>(count));
    for (int j = 0; j < count; ++j) {
      const double t = static_cast<double>(j) / count;
      const auto c = circle_point(radius, t), q = square_point(t);
      ring[static_cast<size_t>(j)] = b.add(lerp(c[0], q[0], s), lerp(c[1], q[1], s), box_top);
    }
    b.zip(inner, ring);
    inner = std::move(ring);
  }
  b.zip(inner, square);

  // The boss's side: equal rings stacked along z, zipped top to bottom for outward normals.
  const int layers = std::max(1, round_int((boss_top - box_top) / h));
  std::vector<int> lower = boss_base;
  for (int l = 1; l <= layers; ++l) {
    const double z = l == layers ? boss_top : lerp(box_top, boss_top, static_cast<double>(l) / layers);
    std::vector<int> upper = circle_ring(radius, m0, z);
    b.zip(upper, lower);
    lower = std::move(upper);
  }

  // The boss's flat top: concentric rings from the centre (a pole) out to the rim.
  const int disks = std::max(1, round_int(radius / h));
  std::vector<int> ring_in{b.add(0.0, 0.0, boss_top)};
  for (int k = 1; k < disks; ++k) {
    const int count = std::max(3, round_int(static_cast<double>(m0) * k / disks));
    std::vector<int> ring = circle_ring(radius * k / disks, count, boss_top);
    b.zip(ring_in, ring);
    ring_in = std::move(ring);
  }
  b.zip(ring_in, lower);
  return b.mesh();
}

TriMesh connected_patch(const VerticesRef& V, const FacesRef& F, const Topology& topo, int seed,
                        int faces) {
  const int nf = static_cast<int>(F.rows()), nv = static_cast<int>(V.rows());
  check_topology(topo, V, F, "connected_patch");
  if (seed < 0 || seed >= nf) throw InvalidParameterError("connected_patch: no face " + std::to_string(seed));
  std::vector<char> seen(static_cast<size_t>(nf), 0);
  std::vector<int> order{seed};
  seen[static_cast<size_t>(seed)] = 1;
  for (size_t i = 0; i < order.size() && static_cast<int>(order.size()) < faces; ++i)
    for (int k = 0; k < 3; ++k) {
      const int v = F(order[i], k);
      for (int j = topo.vertex_face_offsets[v]; j < topo.vertex_face_offsets[v + 1]; ++j) {
        const int g = topo.vertex_faces[static_cast<size_t>(j)];
        if (!seen[static_cast<size_t>(g)] && static_cast<int>(order.size()) < faces) {
          seen[static_cast<size_t>(g)] = 1;
          order.push_back(g);
        }
      }
    }
  std::vector<int> index(static_cast<size_t>(nv), -1);
  TriMesh out;
  out.F.resize(static_cast<Eigen::Index>(order.size()), 3);
  int next = 0;
  for (size_t i = 0; i < order.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      int& j = index[static_cast<size_t>(F(order[i], k))];
      if (j < 0) j = next++;
      out.F(static_cast<Eigen::Index>(i), k) = j;
    }
  out.V.resize(next, 3);
  for (int v = 0; v < nv; ++v)
    if (index[static_cast<size_t>(v)] >= 0) out.V.row(index[static_cast<size_t>(v)]) = V.row(v);
  return out;
}

}  // namespace meshdenoise
