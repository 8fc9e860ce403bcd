// Robust and high fidelity mesh denoising (Yadav et al. 2018b; docs/methods/rhm.md). Every outer
// iteration: one robust bilateral pass over the current face normals, the Sun et al. 2007 vertex
// step towards them, and an isotropic fairing step whose factor decays geometrically.
#include "meshdenoise/rhm.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <omp.h>

#include "meshdenoise/neighborhoods.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/vertex_update.h"
#include "neighborhoods_detail.h"
#include "reorder.h"
#include "thread_budget.h"
#include "timer.h"
#include "vertex_update_detail.h"

namespace meshdenoise {
namespace {

using Vec3 = Eigen::Vector3d;

// The paper's Tukey biweight, (1 - x^2/s^2)^2 for x <= s, else 0.
inline double tukey(double x2, double s2) {
  if (x2 > s2) return 0.0;
  const double t = 1.0 - x2 / s2;
  return t * t;
}

// Vertex one-rings for the fairing step, and which vertices it must leave alone: those on a
// boundary or non-manifold edge (moving them towards the barycentre would shrink the boundary
// or pull sheets together) and unreferenced ones.
struct VertexRings : VertexNeighbors {
  std::vector<char> fixed;
};

VertexRings vertex_rings(const Topology& topo) {
  const int nv = topo.num_vertices, ne = topo.num_edges();
  VertexRings r{vertex_neighbors(topo), std::vector<char>(static_cast<size_t>(nv), 0)};
  for (int e = 0; e < ne; ++e) {
    const int a = topo.edges(e, 0), b = topo.edges(e, 1);
    if (a != b && (topo.is_boundary_edge(e) || topo.is_nonmanifold_edge(e))) r.fixed[a] = r.fixed[b] = 1;
  }
  for (int v = 0; v < nv; ++v)
    if (r.offsets[v] == r.offsets[v + 1]) r.fixed[v] = 1;
  return r;
}

}  // namespace

void RhmOptions::validate() const { check_parameters(*this, method); }

PositionResult rhm_denoise(const VerticesRef& V0, const FacesRef& F, const Topology& topo,
                           const RhmOptions& o, const ProgressCallback& progress) {
  o.validate();
  check_topology(topo, V0, F, "rhm_denoise");
  validate_mesh(TriMeshRef{V0, F});  // a bad mesh fails here, named
  if (!detail::in_locality_order(V0, F))
    return detail::run_reordered(V0, F, [&](const Vertices& V2, const Faces& F2, const Topology& t2,
                                         const detail::MeshOrder&) {
      return rhm_denoise(V2, F2, t2, o, progress);
    });
  // Fewer threads while the cores are contended (same bits).
  detail::ThreadBudget budget;
  detail::Timer clock;
  PositionResult result;
  StageProfile& profile = result.profile;
  const int nf = static_cast<int>(F.rows()), nv = static_cast<int>(V0.rows());
  // Connectivity never changes: the growth steps (vertex rings that never cross a boundary or
  // non-manifold edge) and the fairing rings are built once.
  const FaceRings rings = face_vertex_rings(F, topo);
  const VertexRings vrings = vertex_rings(topo);
  const double s2 = o.sigma_s * o.sigma_s;
  const VertexUpdateOptions sun{VertexUpdateScheme::Sun2007, o.vertex_iterations, 0.001};

  // Per-thread scratch for the neighbourhood growth, allocated once, for the caller's count
  // (the guard may have dropped threads already; it never goes above).
  const int threads = std::max(1, budget.caller_threads());
  std::vector<std::vector<char>> marks(threads, std::vector<char>(static_cast<size_t>(nf), 0));
  std::vector<std::vector<int>> queues(threads), touched(threads);
  std::vector<std::vector<double>> distances(threads);
  // Per face, the faces its last growth examined in order: h if it was within R, ~h if not.
  std::vector<std::vector<int>> examined(static_cast<size_t>(nf));

  Vertices V = V0, faired(V0.rows(), 3);
  std::vector<Vec3> C(nf), N(nf), filtered(nf);
  std::vector<double> A(nf), distance_terms;
  Vectors targets(nf, 3);
  double factor = o.fairing;
  profile.add_seconds("rings", clock.lap());
  for (int it = 0; it < o.iterations; ++it) {
    // Centroids, unit normals and areas: the expressions of face_centroids, face_normals and
    // face_areas, in one parallel pass.
#pragma omp parallel for schedule(static)
    for (int f = 0; f < nf; ++f) {
      const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
      C[f] = ((a + b + c) / 3.0).transpose();
      const Eigen::RowVector3d n = (b - a).cross(c - a);
      const double len = n.norm();
      N[f] = len > 0 ? Vec3((n / len).transpose()) : Vec3::Zero();
      A[f] = 0.5 * len;
    }
    // The radius follows the current mesh (its unit is scale-free), and neighbourhoods are grown
    // afresh on the current centroids (or read off the per-face lists below, which give the same
    // discs): early vertex steps move them by up to the noise level,
    // a sizeable part of a radius of about two centroid spacings.
    // mean_centroid_distance(V, F, topo), from the centroids at hand.
    const double unit = detail::mean_adjacent_distance([&](int f) { return C[f]; }, nf, topo,
                                                       distance_terms);
    const double R = o.radius * (unit > 0 ? unit : centroid_distance_fallback(V, F)), R2 = R * R;
    profile.add_seconds("geometry", clock.lap());

#pragma omp parallel
    {
      const int t = omp_get_thread_num();
      std::vector<char>& mark = marks[t];
      std::vector<int>& queue = queues[t];
      std::vector<int>& seen = touched[t];
      std::vector<double>& d2 = distances[t];  // squared centroid distance of queue[q] to f
      queue.resize(static_cast<size_t>(nf));
      seen.resize(static_cast<size_t>(nf));
      d2.resize(static_cast<size_t>(nf));
#pragma omp for schedule(dynamic, 256)
      for (int f = 0; f < nf; ++f) {
        // Grow from f over edge or vertex neighbours while centroids stay within R: a discrete
        // geodesic disc that cannot jump across a gap or a non-manifold edge.
        // queue, d2 and seen are sized #F once: the growth writes through raw pointers.
        const Vec3 cf = C[f];
        int* que = queue.data();
        double* dist2 = d2.data();
        size_t nq = 1;
        que[0] = f;
        dist2[0] = 0.0;
        // The growth is decided by which faces it examines and which of those lie within R:
        // if every face the last growth from f examined is inside (or outside) again, today's
        // growth examines the same faces in the same order and accepts the same ones, so the
        // queue is the accepted entries of the list, in order. Only otherwise grow afresh.
        std::vector<int>& list = examined[static_cast<size_t>(f)];
        // Branch-free: the entries' sides are unpredictable; a mismatch is checked once at the end.
        bool same = it > 0;
        if (same) {
          bool differs = false;
          for (const int e : list) {
            const int h = e ^ (e >> 31);  // e >= 0 ? e : ~e
            const double dh = (C[h] - cf).squaredNorm();
            const bool inside = e >= 0;
            differs |= (dh <= R2) != inside;
            que[nq] = h;
            dist2[nq] = dh;
            nq += inside ? 1 : 0;
          }
          same = !differs;
        }
        if (!same) {
          int* was = seen.data();
          size_t ns = 0;
          nq = 1;
          mark[f] = 1;
          for (size_t q = 0; q < nq; ++q) {
            const int g = que[q];
            for (int p = rings.offsets[g]; p < rings.offsets[g + 1]; ++p) {
              const int h = rings.faces[p];
              if (mark[h]) continue;
              mark[h] = 1;
              const double dh = (C[h] - cf).squaredNorm();
              const bool inside = dh <= R2;
              was[ns++] = inside ? h : ~h;
              if (inside) {
                que[nq] = h;
                dist2[nq++] = dh;
              }
            }
          }
          mark[f] = 0;
          for (size_t k = 0; k < ns; ++k) mark[was[k] >= 0 ? was[k] : ~was[k]] = 0;
          list.assign(was, was + ns);  // exact size: the lists hold about 37 #F ints on bunny
        }
        // Spatial sigma: the mean centroid distance within this neighbourhood (centre excluded).
        double mean_dist = 0;
        for (size_t q = 1; q < nq; ++q) mean_dist += std::sqrt(dist2[q]);
        Vec3 s = Vec3::Zero();
        if (nq > 1 && mean_dist > 0) {
          mean_dist /= static_cast<double>(nq - 1);
          const double inv = 1.0 / (2.0 * mean_dist * mean_dist);
          const Vec3 nf_ = N[f];
          for (size_t q = 1; q < nq; ++q) {
            const int h = que[q];
            const double w = tukey((nf_ - N[h]).squaredNorm(), s2);
            if (w > 0) s += (A[h] * std::exp(-dist2[q] * inv) * w) * N[h];
          }
        }
        const double len = s.norm();
        filtered[f] = len > 0 ? Vec3(s / len) : N[f];  // no similar neighbour: keep the normal
      }
    }

    profile.add_seconds("filter", clock.lap());
    double change = 0, area_sum = 0;
    for (int f = 0; f < nf; ++f) {
      targets.row(f) = filtered[f].transpose();
      change += A[f] * (filtered[f] - N[f]).squaredNorm();
      area_sum += A[f];
    }
    V = detail::update_vertices_as_given(V, F, topo, targets, sun).V;
    profile.add_seconds("vertex step", clock.lap());

    // Isotropic fairing towards the edge-length-weighted one-ring barycentre (Jacobi).
    if (factor > 0) {
#pragma omp parallel for schedule(static)
      for (int v = 0; v < nv; ++v) {
        faired.row(v) = V.row(v);
        if (vrings.fixed[v]) continue;
        Eigen::RowVector3d b = Eigen::RowVector3d::Zero();
        double wsum = 0;
        for (int p = vrings.offsets[v]; p < vrings.offsets[v + 1]; ++p) {
          const int u = vrings.neighbors[p];
          const double l = (V.row(u) - V.row(v)).norm();
          b += l * V.row(u);
          wsum += l;
        }
        if (wsum > 0) faired.row(v) += factor * (b / wsum - V.row(v));
      }
      V.swap(faired);
    }
    profile.add_seconds("fairing", clock.lap());
    factor *= o.fairing_decay;
    result.iterations = it + 1;
    result.residual = change / std::max(area_sum, 1e-300);
    if (progress) progress({"normals", it + 1, o.iterations, result.residual});
    budget.step();
  }
  profile.add_count("thread drops", budget.drops());
  result.V = std::move(V);
  return result;
}

}  // namespace meshdenoise
