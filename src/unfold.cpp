#include "meshdenoise/unfold.h"

#include <Eigen/Core>

#include "meshdenoise/errors.h"
#include <algorithm>
#include <array>

namespace meshdenoise {
namespace {

using Row = Eigen::RowVector3d;

bool lex_less(const Row& a, const Row& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

// Sums in lexicographic order of the terms: the same bits however the mesh is numbered, so
// unfold() on the caller's mesh equals denoise()'s repair on its renumbered copy.
Row canonical_sum(std::vector<Row>& terms) {
  std::sort(terms.begin(), terms.end(), lex_less);
  Row s = Row::Zero();
  for (const Row& t : terms) s += t;
  return s;
}

// The state of the search, kept up to date around each round's moves: per face its cross
// product and folded flag, per vertex the sum of its faces' cross products.
class Folds {
 public:
  // V is viewed, not copied: unfold() moves its rows between the updates.
  Folds(const VerticesRef& V, const FacesRef& F, const Topology& topo,
        const std::vector<char>* keep = nullptr)
      : V_(V), F_(F), topo_(topo), keep_(keep), c_(F.rows(), 3), m_(V.rows(), 3),
        folded_(F.rows(), 0) {
    const Eigen::Index nf = F.rows(), nv = V.rows();
#pragma omp parallel for schedule(static)
    for (Eigen::Index f = 0; f < nf; ++f) c_.row(f) = cross(f);
#pragma omp parallel
    {
      std::vector<Row> terms;
#pragma omp for schedule(static)
      for (Eigen::Index i = 0; i < nv; ++i) m_.row(i) = vertex_sum(i, terms);
    }
    int count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
    for (Eigen::Index f = 0; f < nf; ++f) count += folded_[f] = is_folded(f);
    count_ = count;
  }

  int count() const { return count_; }
  const std::vector<char>& flags() const { return folded_; }
  Row m(int i) const { return m_.row(i); }

  // After the vertices in `moved` changed: their faces' cross products, those faces' vertices'
  // sums, and the flags of every face at one of those vertices.
  void update(const std::vector<int>& moved) {
    std::vector<int> faces = faces_at(moved), vertices;
    for (int f : faces) c_.row(f) = cross(f);
    for (int f : faces)
      for (int k = 0; k < 3; ++k) vertices.push_back(F_(f, k));
    unique(vertices);
    std::vector<Row> terms;
    for (int i : vertices) m_.row(i) = vertex_sum(i, terms);
    for (int f : faces_at(vertices)) {
      const char now = is_folded(f);
      count_ += now - folded_[f];
      folded_[f] = now;
    }
  }

 private:
  Row cross(Eigen::Index f) const {
    const Row a = V_.row(F_(f, 0));
    return (Row(V_.row(F_(f, 1))) - a).cross(Row(V_.row(F_(f, 2))) - a);
  }
  Row vertex_sum(Eigen::Index i, std::vector<Row>& terms) const {
    terms.clear();
    for (int k = topo_.vertex_face_offsets[i]; k < topo_.vertex_face_offsets[i + 1]; ++k)
      terms.push_back(c_.row(topo_.vertex_faces[k]));
    return canonical_sum(terms);
  }
  char is_folded(Eigen::Index f) const {
    if (keep_ && (*keep_)[static_cast<size_t>(f)]) return 0;
    for (int k = 0; k < 3; ++k)
      if (!(c_.row(f).dot(m_.row(F_(f, k))) < 0)) return 0;
    return 1;
  }
  std::vector<int> faces_at(const std::vector<int>& vertices) const {
    std::vector<int> faces;
    for (int i : vertices)
      for (int k = topo_.vertex_face_offsets[i]; k < topo_.vertex_face_offsets[i + 1]; ++k)
        faces.push_back(topo_.vertex_faces[k]);
    unique(faces);
    return faces;
  }
  static void unique(std::vector<int>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }

  VerticesRef V_;
  FacesRef F_;
  const Topology& topo_;
  const std::vector<char>* keep_;
  Vectors c_, m_;
  std::vector<char> folded_;
  int count_ = 0;
};

// Vertices on a boundary or non-manifold edge: their ring centroid lies off the surface's side.
std::vector<char> pinned_vertices(const Topology& topo) {
  std::vector<char> pinned(topo.num_vertices, 0);
  for (int e = 0; e < topo.num_edges(); ++e)
    if (topo.is_boundary_edge(e) || topo.is_nonmanifold_edge(e))
      pinned[topo.edges(e, 0)] = pinned[topo.edges(e, 1)] = 1;
  return pinned;
}

}  // namespace

std::vector<char> folded_faces(const VerticesRef& V, const FacesRef& F, const Topology& topo) {
  check_topology(topo, V, F, "folded_faces");
  if (!V.allFinite()) throw InvalidMeshError("folded_faces: V has non-finite coordinates");
  return Folds(V, F, topo).flags();
}

int count_folded_faces(const VerticesRef& V, const FacesRef& F, const Topology& topo) {
  check_topology(topo, V, F, "count_folded_faces");
  if (!V.allFinite()) throw InvalidMeshError("count_folded_faces: V has non-finite coordinates");
  return Folds(V, F, topo).count();
}

UnfoldReport unfold(Vertices& V, const FacesRef& F, const Topology& topo) {
  return unfold(V, F, topo, std::vector<char>());
}

UnfoldReport unfold(Vertices& V, const FacesRef& F, const Topology& topo,
                    const std::vector<char>& keep) {
  check_topology(topo, V, F, "unfold");
  if (!keep.empty() && keep.size() != static_cast<size_t>(F.rows()))
    throw InvalidParameterError("unfold: keep has " + std::to_string(keep.size()) +
                                " flags for " + std::to_string(F.rows()) + " faces");
  // The sort of canonical_sum needs ordered values (a method's NaN would make it undefined).
  if (!V.allFinite()) throw InvalidMeshError("unfold: V has non-finite coordinates");
  UnfoldReport report;
  Folds folds(V, F, topo, keep.empty() ? nullptr : &keep);
  report.folded_before = report.folded_after = folds.count();
  if (folds.count() == 0) return report;
  const std::vector<char> pinned = pinned_vertices(topo);
  std::vector<int> moving;
  std::vector<Row> steps, corners;
  for (int round = 0; round < UnfoldOptions::kMaxRounds && folds.count() > 0; ++round) {
    moving.clear();
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      if (folds.flags()[f])
        for (int k = 0; k < 3; ++k)
          if (!pinned[F(f, k)]) moving.push_back(F(f, k));
    std::sort(moving.begin(), moving.end());
    moving.erase(std::unique(moving.begin(), moving.end()), moving.end());
    // Steps from this round's positions, then applied together (a Jacobi sweep).
    steps.assign(moving.size(), Row::Zero());
    for (size_t s = 0; s < moving.size(); ++s) {
      const int i = moving[s];
      const Row m = folds.m(i);
      const double len = m.norm();
      if (!(len > 0)) continue;
      corners.clear();
      for (int k = topo.vertex_face_offsets[i]; k < topo.vertex_face_offsets[i + 1]; ++k) {
        const int f = topo.vertex_faces[k];
        for (int j = 0; j < 3; ++j)
          if (F(f, j) != i) corners.push_back(V.row(F(f, j)));
      }
      if (corners.empty()) continue;
      const Row centroid = canonical_sum(corners) / static_cast<double>(corners.size());
      const Row n = m / len;
      Row d = centroid - Row(V.row(i));
      d -= d.dot(n) * n;
      steps[s] = d;
    }
    // Only the vertices that move count; a round that moves none cannot change the next one.
    std::vector<int> moved;
    for (size_t s = 0; s < moving.size(); ++s)
      if (steps[s] != Row::Zero()) {
        V.row(moving[s]) += steps[s];
        moved.push_back(moving[s]);
      }
    if (moved.empty()) break;
    report.moved_vertices += static_cast<int>(moved.size());
    report.rounds = round + 1;
    folds.update(moved);
  }
  report.folded_after = folds.count();
  return report;
}

}  // namespace meshdenoise
