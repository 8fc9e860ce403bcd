#include "meshdenoise/topology.h"

#include "mesh_detail.h"

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <numeric>

#include "meshdenoise/errors.h"
#include "huge_pages.h"

namespace meshdenoise {
namespace {

// Passes run in parallel from this many items; below it a parallel region costs more than the
// pass (the auto trial's patches, and every call while the cores are contended). The results
// do not depend on it.
constexpr long kParallelItems = 20000;

struct HalfEdge {
  int lo, hi, face, corner;
};

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Directed edge of face f opposite corner k goes F(f,k+1) -> F(f,k+2).
int edge_from(const FacesRef& F, int f, int k) { return F(f, (k + 1) % 3); }

bool repeats_a_vertex(const FacesRef& F, int f) {
  return F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2);
}

// A face that repeats a vertex ([a, a, b], as vertex clustering leaves them) has no area and
// lies along its edges twice: counted as incidences, it made a real edge (a, b) non-manifold and
// its self-loop (a, a) a boundary. Its incidences are therefore dropped from edge_faces (it keeps
// its face_edges and gets no face_neighbors), and the counts and the pairing are redone. Meshes
// without such faces (nearly all) are left as built.
void without_repeated_vertex_faces(const FacesRef& F, Topology& t) {
  const int nf = t.num_faces, ne = t.num_edges();
  bool any = false;
#pragma omp parallel for schedule(static) reduction(|| : any) if (nf >= kParallelItems)
  for (int f = 0; f < nf; ++f) any = any || repeats_a_vertex(F, f);
  if (!any) return;
  std::vector<int> offsets(static_cast<size_t>(ne) + 1, 0), faces;
  faces.reserve(t.edge_faces.size());
  t.face_neighbors.setConstant(-1);
  int boundary = 0, nonmanifold = 0, inconsistent = 0;
  auto corner_of = [&](int f, int e) {  // a face with three distinct corners has e once
    int k = 0;
    while (k < 3 && t.face_edges(f, k) != e) ++k;
    return k;
  };
  for (int e = 0; e < ne; ++e) {
    const size_t begin = faces.size();
    for (int i = t.edge_face_offsets[static_cast<size_t>(e)]; i < t.edge_face_offsets[static_cast<size_t>(e) + 1]; ++i)
      if (!repeats_a_vertex(F, t.edge_faces[static_cast<size_t>(i)])) faces.push_back(t.edge_faces[static_cast<size_t>(i)]);
    const size_t valence = faces.size() - begin;
    offsets[static_cast<size_t>(e) + 1] = static_cast<int>(faces.size());
    if (valence == 1) ++boundary;
    if (valence > 2) ++nonmanifold;
    if (valence == 2) {
      const int f = faces[begin], g = faces[begin + 1], kf = corner_of(f, e), kg = corner_of(g, e);
      t.face_neighbors(f, kf) = g;
      t.face_neighbors(g, kg) = f;
      if (edge_from(F, f, kf) == edge_from(F, g, kg)) ++inconsistent;
    }
  }
  t.edge_face_offsets = std::move(offsets);
  t.edge_faces = std::move(faces);
  t.num_boundary_edges = boundary;
  t.num_nonmanifold_edges = nonmanifold;
  t.num_inconsistent_edges = inconsistent;
}

}  // namespace

Topology build_topology(const FacesRef& F, int num_vertices) {
  Topology t;
  const int nf = static_cast<int>(F.rows());
  t.num_vertices = num_vertices;
  t.num_faces = nf;

  // The half-edges in (lo, hi, face, corner) order, as a comparison sort would give them, in
  // linear time and in parallel: a counting sort by lo (positions within a bucket claimed
  // atomically, in any order), then each bucket (a vertex's few edges) sorted by the whole key.
  std::vector<int> start(static_cast<size_t>(num_vertices) + 1, 0);
  int first_bad = nf;
#pragma omp parallel for schedule(static) reduction(min : first_bad) if (nf >= kParallelItems)
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k);
      if (a < 0 || a >= num_vertices) {
        first_bad = std::min(first_bad, f);
        continue;
      }
      const int b = F(f, (k + 1) % 3);
      if (b < 0 || b >= num_vertices) continue;  // found at its own corner
#pragma omp atomic
      ++start[static_cast<size_t>(std::min(a, b)) + 1];
    }
  if (first_bad < nf)
    throw InvalidMeshError("face " + std::to_string(first_bad) + " has a vertex index out of range");
  std::partial_sum(start.begin(), start.end(), start.begin());
  const size_t nh = static_cast<size_t>(nf) * 3;
  // Every entry is written below: no zero fill.
  const std::unique_ptr<HalfEdge[]> he(new HalfEdge[nh]);
  detail::advise_huge_pages(he.get(), nh * sizeof(HalfEdge));
  {
    std::vector<int> next(start.begin(), start.end() - 1);
#pragma omp parallel for schedule(static) if (nf >= kParallelItems)
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3), lo = std::min(a, b);
        int slot;
#pragma omp atomic capture
        slot = next[static_cast<size_t>(lo)]++;
        he[static_cast<size_t>(slot)] = {lo, std::max(a, b), f, k};
      }
  }
  auto before = [](const HalfEdge& x, const HalfEdge& y) {
    return x.hi != y.hi ? x.hi < y.hi : x.face != y.face ? x.face < y.face : x.corner < y.corner;
  };
#pragma omp parallel for schedule(static) if (num_vertices >= kParallelItems)
  for (int v = 0; v < num_vertices; ++v)
    for (int i = start[static_cast<size_t>(v)] + 1; i < start[static_cast<size_t>(v) + 1]; ++i) {
      const HalfEdge x = he[static_cast<size_t>(i)];
      int j = i;
      for (; j > start[static_cast<size_t>(v)] && before(x, he[static_cast<size_t>(j) - 1]); --j)
        he[static_cast<size_t>(j)] = he[static_cast<size_t>(j) - 1];
      he[static_cast<size_t>(j)] = x;
    }

  // Edges: each run of equal (lo, hi) is one, numbered in order. In parallel over chunks of the
  // half-edges cut at run starts: the runs starting in each chunk are counted first, so every
  // chunk knows its first edge number. A half-edge's entry in edge_faces is its own position.
  auto run_start = [&](size_t i) {
    return i == 0 || he[i].lo != he[i - 1].lo || he[i].hi != he[i - 1].hi;
  };
  const int chunks = nh >= 65536 ? 64 : 1;
  std::vector<size_t> chunk_begin(static_cast<size_t>(chunks) + 1, nh);
  for (int c = 0; c < chunks; ++c) {
    size_t i = nh * static_cast<size_t>(c) / static_cast<size_t>(chunks);
    while (i < nh && !run_start(i)) ++i;
    chunk_begin[static_cast<size_t>(c)] = i;
  }
  std::vector<int> chunk_edges(static_cast<size_t>(chunks) + 1, 0);
#pragma omp parallel for schedule(dynamic, 1) if (chunks > 1)
  for (int c = 0; c < chunks; ++c) {
    int count = 0;
    for (size_t i = chunk_begin[static_cast<size_t>(c)]; i < chunk_begin[static_cast<size_t>(c) + 1]; ++i)
      count += run_start(i) ? 1 : 0;
    chunk_edges[static_cast<size_t>(c) + 1] = count;
  }
  std::partial_sum(chunk_edges.begin(), chunk_edges.end(), chunk_edges.begin());
  const int ne = chunk_edges.back();
  t.face_edges.resize(nf, 3);
  t.face_neighbors.setConstant(nf, 3, -1);
  t.edges.resize(ne, 2);
  t.edge_faces.resize(nh);
  t.edge_face_offsets.resize(static_cast<size_t>(ne) + 1);
  t.edge_face_offsets[static_cast<size_t>(ne)] = static_cast<int>(nh);
  int boundary = 0, nonmanifold = 0, inconsistent = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : boundary, nonmanifold, inconsistent) if (chunks > 1)
  for (int c = 0; c < chunks; ++c) {
    int e = chunk_edges[static_cast<size_t>(c)];
    const size_t end = chunk_begin[static_cast<size_t>(c) + 1];
    for (size_t i = chunk_begin[static_cast<size_t>(c)]; i < end; ++e) {
      size_t j = i;
      while (j < end && he[j].lo == he[i].lo && he[j].hi == he[i].hi) ++j;
      t.edges(e, 0) = he[i].lo;
      t.edges(e, 1) = he[i].hi;
      t.edge_face_offsets[static_cast<size_t>(e)] = static_cast<int>(i);
      for (size_t k = i; k < j; ++k) {
        t.face_edges(he[k].face, he[k].corner) = e;
        t.edge_faces[k] = he[k].face;
      }
      const size_t valence = j - i;
      if (valence == 1) ++boundary;
      if (valence > 2) ++nonmanifold;
      if (valence == 2 && he[i].face != he[i + 1].face) {
        const HalfEdge &x = he[i], &y = he[i + 1];
        t.face_neighbors(x.face, x.corner) = y.face;
        t.face_neighbors(y.face, y.corner) = x.face;
        if (edge_from(F, x.face, x.corner) == edge_from(F, y.face, y.corner)) ++inconsistent;
      }
      i = j;
    }
  }
  t.num_boundary_edges = boundary;
  t.num_nonmanifold_edges = nonmanifold;
  t.num_inconsistent_edges = inconsistent;
  without_repeated_vertex_faces(F, t);

  // Vertex -> faces (CSR), each vertex's faces in increasing order (a face twice if it has the
  // vertex at two corners): positions claimed atomically, then each list sorted.
  t.vertex_face_offsets.assign(static_cast<size_t>(num_vertices) + 1, 0);
#pragma omp parallel for schedule(static) if (nf >= kParallelItems)
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
#pragma omp atomic
      ++t.vertex_face_offsets[static_cast<size_t>(F(f, k)) + 1];
    }
  std::partial_sum(t.vertex_face_offsets.begin(), t.vertex_face_offsets.end(),
                   t.vertex_face_offsets.begin());
  detail::resize_with_huge_pages(t.vertex_faces, static_cast<size_t>(nf) * 3);
  {
    std::vector<int> fill(t.vertex_face_offsets.begin(), t.vertex_face_offsets.end() - 1);
#pragma omp parallel for schedule(static) if (nf >= kParallelItems)
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        int slot;
#pragma omp atomic capture
        slot = fill[static_cast<size_t>(F(f, k))]++;
        t.vertex_faces[static_cast<size_t>(slot)] = f;
      }
  }
  int unreferenced = 0;
#pragma omp parallel for schedule(static) reduction(+ : unreferenced) if (num_vertices >= kParallelItems)
  for (int v = 0; v < num_vertices; ++v) {
    const auto b = t.vertex_faces.begin() + t.vertex_face_offsets[static_cast<size_t>(v)];
    const auto e = t.vertex_faces.begin() + t.vertex_face_offsets[static_cast<size_t>(v) + 1];
    std::sort(b, e);
    unreferenced += b == e ? 1 : 0;
  }
  t.num_unreferenced_vertices = unreferenced;

  // Components through any shared edge; a face that repeats a vertex, listed at no edge, joins
  // the faces at its vertices.
  std::vector<int> parent(nf);
  std::iota(parent.begin(), parent.end(), 0);
  for (int e = 0; e < t.num_edges(); ++e) {
    if (t.edge_valence(e) == 0) continue;
    const int first = t.edge_faces[t.edge_face_offsets[e]];
    for (int k = t.edge_face_offsets[e] + 1; k < t.edge_face_offsets[e + 1]; ++k)
      parent[find_root(parent, t.edge_faces[k])] = find_root(parent, first);
  }
  if (static_cast<int>(t.edge_faces.size()) < 3 * nf)
    for (int f = 0; f < nf; ++f) {
      if (!repeats_a_vertex(F, f)) continue;
      for (int k = 0; k < 3; ++k) {
        const int v = F(f, k);
        for (int i = t.vertex_face_offsets[static_cast<size_t>(v)];
             i < t.vertex_face_offsets[static_cast<size_t>(v) + 1]; ++i) {
          const int g = t.vertex_faces[static_cast<size_t>(i)];
          if (repeats_a_vertex(F, g)) continue;
          parent[find_root(parent, f)] = find_root(parent, g);  // one face there is enough
          break;
        }
      }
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

double mean_edge_length(const VerticesRef& V, const FacesRef& F, const Topology& topo) {
  check_topology(topo, V, F, "mean_edge_length");
  // mean_edge_length(V, F) takes each edge at its first occurrence (F(f, k), F(f, k + 1)),
  // face by face: the edge opposite corner k + 2.
  std::vector<char> seen(static_cast<size_t>(topo.num_edges()), 0);
  double sum = 0;
  long long count = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = std::min(F(f, k), F(f, (k + 1) % 3)), j = std::max(F(f, k), F(f, (k + 1) % 3));
      char& s = seen[static_cast<size_t>(topo.face_edges(f, (k + 2) % 3))];
      if (i == j || s) continue;
      s = 1;
      sum += (V.row(i) - V.row(j)).norm();
      ++count;
    }
  return count ? sum / static_cast<double>(count) : 0.0;
}

int count_degenerate_faces(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                           double tol) {
  const double l = mean_edge_length(V, F, topo);
  return detail::count_faces_of_area_at_most(V, F, tol * l * l);
}

ComponentEdgeLengths component_edge_lengths(const VerticesRef& V, const Topology& topo) {
  if (V.rows() != topo.num_vertices)
    throw InvalidParameterError("component_edge_lengths: the topology is of another mesh");
  const size_t nc = static_cast<size_t>(topo.num_components);
  ComponentEdgeLengths c{std::vector<int>(nc, 0), std::vector<int>(nc, 0), std::vector<double>(nc, 0.0)};
  for (Eigen::Index f = 0; f < topo.face_component.size(); ++f)
    ++c.faces[static_cast<size_t>(topo.face_component[f])];
  for (int e = 0; e < topo.num_edges(); ++e) {
    const int a = topo.edges(e, 0), b = topo.edges(e, 1);
    // A self-loop (a face repeating a vertex; mean_edge_length skips it too), or an edge that
    // only such faces have: no face is listed there to name its component.
    if (a == b || topo.edge_valence(e) == 0) continue;
    const int first = topo.edge_faces[static_cast<size_t>(topo.edge_face_offsets[e])];
    const size_t k = static_cast<size_t>(topo.face_component[first]);
    c.length_sum[k] += (V.row(a) - V.row(b)).norm();
    ++c.edges[k];
  }
  return c;
}

double component_scale_spread(const VerticesRef& V, const Topology& topo, int min_faces) {
  const ComponentEdgeLengths c = component_edge_lengths(V, topo);
  double lo = 0, hi = 0;
  int large = 0;
  for (size_t k = 0; k < c.faces.size(); ++k) {
    if (c.faces[k] < min_faces || c.edges[k] == 0) continue;
    const double mean = c.length_sum[k] / c.edges[k];
    lo = large ? std::min(lo, mean) : mean;
    hi = large ? std::max(hi, mean) : mean;
    ++large;
  }
  return large < 2 || !(lo > 0) ? 1.0 : hi / lo;
}

OrientationReport orient_consistently(const VerticesRef& V, Faces& F, const Topology& topo) {
  check_topology(topo, V, F, "orient_consistently");
  check_face_indices(F, V.rows());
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
