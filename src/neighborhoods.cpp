#include "meshdenoise/neighborhoods.h"

#include <algorithm>
#include <cmath>

namespace meshdenoise {

FaceRings face_vertex_rings(const FacesRef& F, const Topology& topo) {
  const int nf = static_cast<int>(F.rows()), nv = topo.num_vertices;
  const std::vector<int>& vo = topo.vertex_face_offsets;
  const std::vector<int>& vf = topo.vertex_faces;
  // Split the faces around every vertex into fans: groups connected across manifold edges that
  // contain the vertex. fan[s] labels incidence slot s of vertex_faces; slot[3f+k] is the slot of
  // face f at its corner k.
  std::vector<int> fan(vf.size(), -1), slot(static_cast<size_t>(nf) * 3, -1);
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
      auto slot_of = [&](int g) {
        for (int s = begin; s < end; ++s)
          if (vf[s] == g) return s;
        return -1;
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
  // Ring of f: the union of f's fans at its three corners, without f.
  FaceRings rings;
  rings.offsets.assign(static_cast<size_t>(nf) + 1, 0);
  rings.faces.reserve(static_cast<size_t>(nf) * 13);
  std::vector<int> ring;
  for (int f = 0; f < nf; ++f) {
    ring.clear();
    for (int k = 0; k < 3; ++k) {
      const int s = slot[3 * f + k];
      if (s < 0) continue;  // repeated vertex index: the first corner covers it
      const int v = F(f, k);
      for (int t = vo[v]; t < vo[v + 1]; ++t)
        if (fan[t] == fan[s] && vf[t] != f) ring.push_back(vf[t]);
    }
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    rings.faces.insert(rings.faces.end(), ring.begin(), ring.end());
    rings.offsets[f + 1] = static_cast<int>(rings.faces.size());
  }
  return rings;
}

double mean_centroid_distance(const VerticesRef& V, const FacesRef& F, const Topology& topo) {
  const Vectors C = face_centroids(V, F);
  double sum = 0;
  long long count = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int g = topo.face_neighbors(f, k);
      if (g > f) {
        sum += (C.row(f) - C.row(g)).norm();
        ++count;
      }
    }
  if (count > 0 && sum > 0) return sum / static_cast<double>(count);
  const double l = mean_edge_length(V, F) / std::sqrt(3.0);
  return l > 0 ? l : 1.0;
}

}  // namespace meshdenoise
