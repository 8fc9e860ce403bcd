#include "meshdenoise/neighborhoods.h"

#include "huge_pages.h"
#include "meshdenoise/errors.h"
#include "neighborhoods_detail.h"

#include <algorithm>
#include <cmath>

#include <omp.h>

namespace meshdenoise {

VertexNeighbors vertex_neighbors(const Topology& topo) {
  const int nv = topo.num_vertices, ne = topo.num_edges();
  VertexNeighbors r;
  r.offsets.assign(static_cast<size_t>(nv) + 1, 0);
  for (int e = 0; e < ne; ++e) {
    const int a = topo.edges(e, 0), b = topo.edges(e, 1);
    if (a == b) continue;
    ++r.offsets[static_cast<size_t>(a) + 1];
    ++r.offsets[static_cast<size_t>(b) + 1];
  }
  for (int v = 0; v < nv; ++v) r.offsets[v + 1] += r.offsets[v];
  r.neighbors.resize(static_cast<size_t>(r.offsets[nv]));
  std::vector<int> fill(r.offsets.begin(), r.offsets.end() - 1);
  for (int e = 0; e < ne; ++e) {
    const int a = topo.edges(e, 0), b = topo.edges(e, 1);
    if (a == b) continue;
    r.neighbors[static_cast<size_t>(fill[a]++)] = b;
    r.neighbors[static_cast<size_t>(fill[b]++)] = a;
  }
  return r;
}

FaceRings face_vertex_rings(const FacesRef& F, const Topology& topo) {
  if (topo.num_faces != F.rows())
    throw InvalidParameterError("face_vertex_rings: the topology was built for " +
                                std::to_string(topo.num_faces) + " faces, the mesh has " +
                                std::to_string(F.rows()));
  check_face_indices(F, topo.num_vertices);
  const int nf = static_cast<int>(F.rows()), nv = topo.num_vertices;
  const std::vector<int>& vo = topo.vertex_face_offsets;
  const std::vector<int>& vf = topo.vertex_faces;
  // Split the faces around every vertex into fans: groups connected across manifold edges that
  // contain the vertex. fan[s] labels incidence slot s of vertex_faces; slot[3f+k] is the slot of
  // face f at its corner k.
  std::vector<int> fan, slot;
  detail::resize_with_huge_pages(fan, vf.size(), -1);
  detail::resize_with_huge_pages(slot, static_cast<size_t>(nf) * 3, -1);
#pragma omp parallel
  {
    std::vector<int> queue;
#pragma omp for schedule(dynamic, 512)
    for (int v = 0; v < nv; ++v) {
      const int begin = vo[v], end = vo[v + 1];
      auto corner_of = [&](int g) {
        int k = 0;
        while (k < 3 && F(g, k) != v) ++k;
        return k;
      };
      // The first slot of face g at v (set by the loop below), or -1 if g is not at v: O(1), so
      // a vertex of valence n costs O(n), not O(n^2).
      auto slot_of = [&](int g) {
        const int k = corner_of(g);
        return k < 3 ? slot[3 * g + k] : -1;
      };
      for (int s = begin; s < end; ++s) {
        const int g = vf[s];
        const int k = corner_of(g);
        if (k < 3 && slot[3 * g + k] < 0) slot[3 * g + k] = s;
      }
      int label = 0;
      for (int s0 = begin; s0 < end; ++s0) {
        if (fan[s0] >= 0) continue;
        fan[s0] = label;
        queue.assign(1, s0);
        for (size_t q = 0; q < queue.size(); ++q) {
          const int g = vf[queue[q]];
          const int k = corner_of(g);
          if (k == 3) continue;
          for (int side = 1; side <= 2; ++side) {  // the two edges of g that contain v
            const int h = topo.face_neighbors(g, (k + side) % 3);
            const int sh = h >= 0 ? slot_of(h) : -1;
            if (sh >= 0 && fan[sh] < 0) {
              fan[sh] = label;
              queue.push_back(sh);
            }
          }
        }
        ++label;
      }
    }
  }
  // Ring of f: the union of f's fans at its three corners, without f. Each thread builds the
  // rings of one contiguous range of faces; the ranges are joined in order.
  FaceRings rings;
  rings.offsets.assign(static_cast<size_t>(nf) + 1, 0);
  std::vector<std::vector<int>> parts(static_cast<size_t>(std::max(1, omp_get_max_threads())));
  std::vector<int> begin_of(parts.size() + 1, nf);
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), threads = omp_get_num_threads();
    const int begin = static_cast<int>(static_cast<long long>(nf) * t / threads);
    const int end = static_cast<int>(static_cast<long long>(nf) * (t + 1) / threads);
    begin_of[t] = begin;
    std::vector<int>& out = parts[t];
    out.clear();
    out.reserve(static_cast<size_t>(end - begin) * 13);
    std::vector<int> ring;
    for (int f = begin; f < end; ++f) {
      ring.clear();
      for (int k = 0; k < 3; ++k) {
        const int s = slot[3 * f + k];
        if (s < 0) continue;  // repeated vertex index: the first corner covers it
        const int v = F(f, k);
        if (vo[v + 1] - vo[v] > kMaxRingValence) {  // only the faces across f's edges at v
          for (int side = 1; side <= 2; ++side) {
            const int h = topo.face_neighbors(f, (k + side) % 3);
            if (h >= 0) ring.push_back(h);
          }
          continue;
        }
        for (int u = vo[v]; u < vo[v + 1]; ++u)
          if (fan[u] == fan[s] && vf[u] != f) ring.push_back(vf[u]);
      }
      std::sort(ring.begin(), ring.end());
      ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
      out.insert(out.end(), ring.begin(), ring.end());
      rings.offsets[f + 1] = static_cast<int>(ring.size());
    }
  }
  for (int f = 0; f < nf; ++f) rings.offsets[f + 1] += rings.offsets[f];
  detail::resize_with_huge_pages(rings.faces, static_cast<size_t>(rings.offsets[nf]));
  for (size_t t = 0; t < parts.size(); ++t)
    if (begin_of[t] < nf)
      std::copy(parts[t].begin(), parts[t].end(), rings.faces.begin() + rings.offsets[begin_of[t]]);
  return rings;
}

double mean_centroid_distance(const VerticesRef& V, const FacesRef& F, const Topology& topo) {
  check_topology(topo, V, F, "mean_centroid_distance");
  const Vectors C = face_centroids(V, F);
  std::vector<double> terms;
  const double d = detail::mean_adjacent_distance([&](int f) { return C.row(f); },
                                                  static_cast<int>(F.rows()), topo, terms);
  return d > 0 ? d : centroid_distance_fallback(V, F);
}

double centroid_distance_fallback(const VerticesRef& V, const FacesRef& F) {
  const double l = mean_edge_length(V, F) / std::sqrt(3.0);
  return l > 0 ? l : 1.0;
}

}  // namespace meshdenoise
