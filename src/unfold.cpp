#include "meshdenoise/unfold.h"

#include <Eigen/Core>
#include <algorithm>

namespace meshdenoise {
namespace {

using Row = Eigen::RowVector3d;

// Sums in lexicographic order of the terms: the same bits however the mesh is numbered, so
// unfold() on the caller's mesh equals denoise()'s repair on its renumbered copy.
Row canonical_sum(std::vector<Row>& terms) {
  std::sort(terms.begin(), terms.end(), [](const Row& a, const Row& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  Row s = Row::Zero();
  for (const Row& t : terms) s += t;
  return s;
}

Row cross_of(const Vertices& V, const FacesRef& F, Eigen::Index f) {
  const Row a = V.row(F(f, 0));
  return (Row(V.row(F(f, 1))) - a).cross(Row(V.row(F(f, 2))) - a);
}

// Per face its cross product, per vertex the sum over its faces, and the folded flags.
struct Fold {
  Vectors c, m;
  std::vector<char> folded;
  int count = 0;
};

Fold find_folds(const Vertices& V, const FacesRef& F, const Topology& topo) {
  const Eigen::Index nf = F.rows(), nv = V.rows();
  Fold r;
  r.c.resize(nf, 3);
  r.m.resize(nv, 3);
  r.folded.assign(nf, 0);
#pragma omp parallel for schedule(static)
  for (Eigen::Index f = 0; f < nf; ++f) r.c.row(f) = cross_of(V, F, f);
#pragma omp parallel
  {
    std::vector<Row> terms;
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < nv; ++i) {
      terms.clear();
      for (int k = topo.vertex_face_offsets[i]; k < topo.vertex_face_offsets[i + 1]; ++k)
        terms.push_back(r.c.row(topo.vertex_faces[k]));
      r.m.row(i) = canonical_sum(terms);
    }
  }
  int count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (Eigen::Index f = 0; f < nf; ++f) {
    bool all = true;
    for (int k = 0; k < 3 && all; ++k) all = r.c.row(f).dot(r.m.row(F(f, k))) < 0;
    r.folded[f] = all;
    count += all;
  }
  r.count = count;
  return r;
}

// Vertices on a boundary or non-manifold edge: their ring centroid lies off the surface's side.
std::vector<char> pinned_vertices(const Topology& topo) {
  std::vector<char> pinned(topo.num_vertices, 0);
  for (int e = 0; e < topo.num_edges(); ++e)
    if (topo.edge_valence(e) != 2) pinned[topo.edges(e, 0)] = pinned[topo.edges(e, 1)] = 1;
  return pinned;
}

}  // namespace

std::vector<char> folded_faces(const VerticesRef& V, const FacesRef& F, const Topology& topo) {
  check_topology(topo, V, F, "folded_faces");
  return find_folds(Vertices(V), F, topo).folded;
}

UnfoldReport unfold(Vertices& V, const FacesRef& F, const Topology& topo) {
  check_topology(topo, V, F, "unfold");
  UnfoldReport report;
  Fold fold = find_folds(V, F, topo);
  report.folded_before = fold.count;
  if (fold.count == 0) return report;
  const std::vector<char> pinned = pinned_vertices(topo);
  const Eigen::Index nv = V.rows();
  std::vector<char> moving(nv);
  Vectors step(nv, 3);
  for (int round = 0; round < UnfoldOptions::kMaxRounds && fold.count > 0; ++round) {
    std::fill(moving.begin(), moving.end(), 0);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      if (fold.folded[f])
        for (int k = 0; k < 3; ++k) moving[F(f, k)] = !pinned[F(f, k)];
    int moved = 0;
    // Steps from this round's positions, then applied together (a Jacobi sweep).
#pragma omp parallel reduction(+ : moved)
    {
      std::vector<Row> corners;
#pragma omp for schedule(static)
      for (Eigen::Index i = 0; i < nv; ++i) {
        step.row(i).setZero();
        const double len = fold.m.row(i).norm();
        if (!moving[i] || !(len > 0)) continue;
        corners.clear();
        for (int k = topo.vertex_face_offsets[i]; k < topo.vertex_face_offsets[i + 1]; ++k) {
          const int f = topo.vertex_faces[k];
          for (int j = 0; j < 3; ++j)
            if (F(f, j) != i) corners.push_back(V.row(F(f, j)));
        }
        if (corners.empty()) continue;
        const Row centroid = canonical_sum(corners) / static_cast<double>(corners.size());
        const Row n = fold.m.row(i) / len;
        Row d = centroid - Row(V.row(i));
        d -= d.dot(n) * n;
        step.row(i) = d;
        ++moved;
      }
    }
    if (moved == 0) break;
    for (Eigen::Index i = 0; i < nv; ++i)
      if (moving[i]) V.row(i) += step.row(i);
    report.moved_vertices += moved;
    report.rounds = round + 1;
    fold = find_folds(V, F, topo);
  }
  report.folded_after = fold.count;
  return report;
}

}  // namespace meshdenoise
