#include "meshdenoise/topology.h"

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <numeric>

#include "meshdenoise/errors.h"
#include "huge_pages.h"

namespace meshdenoise {
namespace {

struct HalfEdge {
  int lo, hi, face, corner;
};

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Directed edge of face f opposite corner k goes F(f,k+1) -> F(f,k+2).
int edge_from(const FacesRef& F, int f, int k) { return F(f, (k + 1) % 3); }

}  // namespace

Topology build_topology(const FacesRef& F, int num_vertices) {
  Topology t;
  const int nf = static_cast<int>(F.rows());
  t.num_vertices = num_vertices;
  t.num_faces = nf;

  // The half-edges in (lo, hi, face, corner) order, as a comparison sort would give them, in
  // linear time: a counting sort by lo over the half-edges taken in (face, corner) order keeps
  // that order within each lo, and an insertion sort by hi within each lo (a vertex's few edges),
  // stable, then gives (hi, face, corner).
  std::vector<int> start(static_cast<size_t>(num_vertices) + 1, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      int a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3);
      if (a < 0 || a >= num_vertices || b < 0 || b >= num_vertices)
        throw InvalidMeshError("face " + std::to_string(f) + " has a vertex index out of range");
      ++start[static_cast<size_t>(std::min(a, b)) + 1];
    }
  std::partial_sum(start.begin(), start.end(), start.begin());
  const size_t nh = static_cast<size_t>(nf) * 3;
  // Every entry is written below: no zero fill.
  const std::unique_ptr<HalfEdge[]> he(new HalfEdge[nh]);
  detail::advise_huge_pages(he.get(), nh * sizeof(HalfEdge));
  {
    std::vector<int> next(start.begin(), start.end() - 1);
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3), lo = std::min(a, b);
        he[static_cast<size_t>(next[static_cast<size_t>(lo)]++)] = {lo, std::max(a, b), f, k};
      }
  }
  for (int v = 0; v < num_vertices; ++v)
    for (int i = start[static_cast<size_t>(v)] + 1; i < start[static_cast<size_t>(v) + 1]; ++i) {
      const HalfEdge x = he[static_cast<size_t>(i)];
      int j = i;
      for (; j > start[static_cast<size_t>(v)] && he[static_cast<size_t>(j) - 1].hi > x.hi; --j)
        he[static_cast<size_t>(j)] = he[static_cast<size_t>(j) - 1];
      he[static_cast<size_t>(j)] = x;
    }

  t.face_edges.resize(nf, 3);
  t.face_neighbors.setConstant(nf, 3, -1);
  std::vector<std::array<int, 2>> edges;
  edges.reserve(nh / 2 + 16);  // a closed manifold mesh has nh / 2 edges; more only grow
  t.edge_faces.reserve(nh);    // exactly: every half-edge lists its face once
  t.edge_face_offsets.reserve(nh / 2 + 17);
  t.edge_face_offsets.push_back(0);
  for (size_t i = 0; i < nh;) {
    size_t j = i;
    while (j < nh && he[j].lo == he[i].lo && he[j].hi == he[i].hi) ++j;
    const int e = static_cast<int>(edges.size());
    edges.push_back({he[i].lo, he[i].hi});
    for (size_t k = i; k < j; ++k) {
      t.face_edges(he[k].face, he[k].corner) = e;
      t.edge_faces.push_back(he[k].face);
    }
    t.edge_face_offsets.push_back(static_cast<int>(t.edge_faces.size()));
    const size_t valence = j - i;
    if (valence == 1) ++t.num_boundary_edges;
    if (valence > 2) ++t.num_nonmanifold_edges;
    if (valence == 2 && he[i].face != he[i + 1].face) {
      const HalfEdge &x = he[i], &y = he[i + 1];
      t.face_neighbors(x.face, x.corner) = y.face;
      t.face_neighbors(y.face, y.corner) = x.face;
      if (edge_from(F, x.face, x.corner) == edge_from(F, y.face, y.corner))
        ++t.num_inconsistent_edges;
    }
    i = j;
  }
  t.edges.resize(static_cast<Eigen::Index>(edges.size()), 2);
  for (size_t e = 0; e < edges.size(); ++e) {
    t.edges(static_cast<Eigen::Index>(e), 0) = edges[e][0];
    t.edges(static_cast<Eigen::Index>(e), 1) = edges[e][1];
  }

  // Vertex -> faces (CSR).
  t.vertex_face_offsets.assign(static_cast<size_t>(num_vertices) + 1, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ++t.vertex_face_offsets[F(f, k) + 1];
  std::partial_sum(t.vertex_face_offsets.begin(), t.vertex_face_offsets.end(),
                   t.vertex_face_offsets.begin());
  detail::resize_with_huge_pages(t.vertex_faces, static_cast<size_t>(nf) * 3);
  std::vector<int> fill(t.vertex_face_offsets.begin(), t.vertex_face_offsets.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) t.vertex_faces[fill[F(f, k)]++] = f;
  for (int v = 0; v < num_vertices; ++v)
    if (t.vertex_face_offsets[v] == t.vertex_face_offsets[v + 1]) ++t.num_unreferenced_vertices;

  // Components through any shared edge.
  std::vector<int> parent(nf);
  std::iota(parent.begin(), parent.end(), 0);
  for (int e = 0; e < t.num_edges(); ++e) {
    const int first = t.edge_faces[t.edge_face_offsets[e]];
    for (int k = t.edge_face_offsets[e] + 1; k < t.edge_face_offsets[e + 1]; ++k)
      parent[find_root(parent, t.edge_faces[k])] = find_root(parent, first);
  }
  t.face_component.resize(nf);
  std::vector<int> id(nf, -1);
  for (int f = 0; f < nf; ++f) {
    const int r = find_root(parent, f);
    if (id[r] < 0) id[r] = t.num_components++;
    t.face_component(f) = id[r];
  }
  return t;
}

OrientationReport orient_consistently(const VerticesRef& V, Faces& F, const Topology& topo) {
  OrientationReport report;
  const int nf = static_cast<int>(F.rows());
  const Eigen::VectorXd area = face_areas(V, F);
  // sign[f] = +1 keep, -1 flip, relative to the seed of f's patch; 0 = not yet visited.
  std::vector<int> sign(nf, 0), queue;
  queue.reserve(nf);
  for (int seed = 0; seed < nf; ++seed) {
    if (sign[seed] != 0) continue;
    sign[seed] = 1;
    queue.assign(1, seed);
    double kept = 0, flipped = 0;
    bool orientable = true;
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      const int f = queue[qi];
      (sign[f] > 0 ? kept : flipped) += area(f);
      for (int k = 0; k < 3; ++k) {
        const int g = topo.face_neighbors(f, k);
        if (g < 0) continue;
        int kg = 0;
        while (kg < 3 && topo.face_edges(g, kg) != topo.face_edges(f, k)) ++kg;
        const bool same_direction = edge_from(F, f, k) == edge_from(F, g, kg);
        const int want = same_direction ? -sign[f] : sign[f];
        if (sign[g] == 0) {
          sign[g] = want;
          queue.push_back(g);
        } else if (sign[g] != want) {
          orientable = false;
        }
      }
    }
    if (!orientable) ++report.non_orientable_components;
    // Keep the winding that the larger area already has.
    const int flip_sign = kept >= flipped ? -1 : 1;
    for (int f : queue)
      if (sign[f] == flip_sign) {
        std::swap(F(f, 1), F(f, 2));
        ++report.flipped_faces;
      }
  }
  return report;
}

void check_topology(const Topology& topo, const VerticesRef& V, const FacesRef& F, std::string_view who) {
  if (topo.num_vertices != V.rows() || topo.num_faces != F.rows())
    throw InvalidParameterError(std::string(who) + ": the topology was built for " +
                                std::to_string(topo.num_vertices) + " vertices / " +
                                std::to_string(topo.num_faces) + " faces, the mesh has " +
                                std::to_string(V.rows()) + " / " + std::to_string(F.rows()));
}

}  // namespace meshdenoise
