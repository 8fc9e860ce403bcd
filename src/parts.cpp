#include "meshdenoise/parts.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "meshdenoise/errors.h"

namespace meshdenoise {

namespace {

int find_root(std::vector<int>& parent, int x) {
  while (parent[static_cast<size_t>(x)] != x) {
    parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    x = parent[static_cast<size_t>(x)];
  }
  return x;
}

MeshPart whole_mesh(const TriMeshRef& mesh) {
  MeshPart p;
  p.faces.resize(static_cast<size_t>(mesh.F.rows()));
  std::iota(p.faces.begin(), p.faces.end(), 0);
  std::vector<char> used(static_cast<size_t>(mesh.V.rows()), 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[static_cast<size_t>(mesh.F(f, k))] = 1;
  for (size_t v = 0; v < used.size(); ++v)
    if (used[v]) p.vertices.push_back(static_cast<int>(v));
  return p;
}

// Whether at most one vertex-connected set of faces has kScaleSpreadMinFaces faces or more:
// then the mesh is one part whatever its components' scales, and no topology is needed.
bool at_most_one_large_set(const TriMeshRef& mesh) {
  std::vector<int> parent(static_cast<size_t>(mesh.V.rows()));
  std::iota(parent.begin(), parent.end(), 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 1; k < 3; ++k) {
      const int x = find_root(parent, mesh.F(f, 0)), y = find_root(parent, mesh.F(f, k));
      if (x != y) parent[static_cast<size_t>(std::max(x, y))] = std::min(x, y);
    }
  std::vector<int> faces(parent.size(), 0);
  int large = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    if (++faces[static_cast<size_t>(find_root(parent, mesh.F(f, 0)))] == kScaleSpreadMinFaces &&
        ++large > 1)
      return false;
  return true;
}

}  // namespace

std::vector<MeshPart> scale_parts(const TriMeshRef& mesh) {
  validate_mesh(mesh);
  if (at_most_one_large_set(mesh)) return {whole_mesh(mesh)};
  const Topology topo = build_topology(mesh.F, static_cast<int>(mesh.V.rows()));
  if (component_scale_spread(mesh.V, topo, kScaleSpreadMinFaces) <= kScalePartSpread)
    return {whole_mesh(mesh)};
  // Components that share a vertex (joined at a point, not an edge) cannot be parted.
  const ComponentEdgeLengths c = component_edge_lengths(mesh.V, topo);
  const int nc = topo.num_components;
  std::vector<int> parent(static_cast<size_t>(nc));
  std::iota(parent.begin(), parent.end(), 0);
  for (int v = 0; v < topo.num_vertices; ++v) {
    const int b = topo.vertex_face_offsets[static_cast<size_t>(v)];
    const int e = topo.vertex_face_offsets[static_cast<size_t>(v) + 1];
    for (int i = b + 1; i < e; ++i) {
      const int x = find_root(parent, topo.face_component[topo.vertex_faces[static_cast<size_t>(b)]]);
      const int y = find_root(parent, topo.face_component[topo.vertex_faces[static_cast<size_t>(i)]]);
      if (x != y) parent[static_cast<size_t>(std::max(x, y))] = std::min(x, y);
    }
  }
  // Joined sets: faces, edges, length sums.
  std::vector<int> set_of(static_cast<size_t>(nc)), faces, edges;
  std::vector<double> length;
  std::vector<int> root_set(static_cast<size_t>(nc), -1);
  for (int k = 0; k < nc; ++k) {
    const int r = find_root(parent, k);
    if (root_set[static_cast<size_t>(r)] < 0) {
      root_set[static_cast<size_t>(r)] = static_cast<int>(faces.size());
      faces.push_back(0), edges.push_back(0), length.push_back(0);
    }
    const size_t s = static_cast<size_t>(root_set[static_cast<size_t>(r)]);
    set_of[static_cast<size_t>(k)] = static_cast<int>(s);
    faces[s] += c.faces[static_cast<size_t>(k)];
    edges[s] += c.edges[static_cast<size_t>(k)];
    length[s] += c.length_sum[static_cast<size_t>(k)];
  }
  const size_t ns = faces.size();
  auto mean = [&](size_t s) { return edges[s] > 0 ? length[s] / edges[s] : 0.0; };
  // Large sets grouped from the finest up.
  std::vector<size_t> large;
  for (size_t s = 0; s < ns; ++s)
    if (faces[s] >= kScaleSpreadMinFaces && mean(s) > 0) large.push_back(s);
  std::stable_sort(large.begin(), large.end(), [&](size_t a, size_t b) { return mean(a) < mean(b); });
  std::vector<int> group(ns, -1);
  std::vector<double> group_length, group_edges;
  double finest = 0;
  for (size_t s : large) {
    if (group_length.empty() || mean(s) > kScalePartSpread * finest) {
      finest = mean(s);
      group_length.push_back(0), group_edges.push_back(0);
    }
    group[s] = static_cast<int>(group_length.size()) - 1;
    group_length.back() += length[s];
    group_edges.back() += edges[s];
  }
  const int ng = static_cast<int>(group_length.size());
  if (ng < 2) return {whole_mesh(mesh)};  // only with zero-length edges in the way
  for (size_t s = 0; s < ns; ++s) {
    if (group[s] >= 0) continue;
    int best = 0;  // a set with no length joins the finest group
    if (mean(s) > 0) {
      double best_d = INFINITY;
      for (int g = 0; g < ng; ++g) {
        const double d = std::abs(std::log(mean(s) * group_edges[static_cast<size_t>(g)] /
                                           group_length[static_cast<size_t>(g)]));
        if (d < best_d) best_d = d, best = g;
      }
    }
    group[s] = best;
  }
  std::vector<int> part_of(static_cast<size_t>(nc));  // per component
  for (int k = 0; k < nc; ++k)
    part_of[static_cast<size_t>(k)] = group[static_cast<size_t>(set_of[static_cast<size_t>(k)])];
  const auto part_of_face = [&](int f) { return static_cast<size_t>(part_of[static_cast<size_t>(topo.face_component[f])]); };
  std::vector<MeshPart> parts(static_cast<size_t>(ng));
  for (int f = 0; f < static_cast<int>(mesh.F.rows()); ++f) parts[part_of_face(f)].faces.push_back(f);
  for (int v = 0; v < topo.num_vertices; ++v)
    if (topo.is_referenced(v))
      parts[part_of_face(topo.vertex_faces[static_cast<size_t>(topo.vertex_face_offsets[static_cast<size_t>(v)])])]
          .vertices.push_back(v);
  std::stable_sort(parts.begin(), parts.end(),
                   [](const MeshPart& a, const MeshPart& b) { return a.faces.size() > b.faces.size(); });
  return parts;
}

MeshPart near_part(const TriMeshRef& mesh, const std::vector<char>& far) {
  if (far.size() != static_cast<size_t>(mesh.V.rows()))
    throw InvalidParameterError("near_part: one flag per vertex is needed");
  MeshPart p;
  std::vector<char> used(far.size(), 0);
  for (int f = 0; f < static_cast<int>(mesh.F.rows()); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    if (far[static_cast<size_t>(a)] || far[static_cast<size_t>(b)] || far[static_cast<size_t>(c)])
      continue;
    p.faces.push_back(f);
    used[static_cast<size_t>(a)] = used[static_cast<size_t>(b)] = used[static_cast<size_t>(c)] = 1;
  }
  for (size_t v = 0; v < used.size(); ++v)
    if (used[v]) p.vertices.push_back(static_cast<int>(v));
  return p;
}

FarHoldOut hold_out_far_faces(const TriMeshRef& mesh) {
  FarHoldOut h;
  const std::vector<char> far = far_vertex_flags(mesh.V, mesh.F);
  h.far_vertices = static_cast<int>(std::count(far.begin(), far.end(), 1));
  if (h.far_vertices == 0) return h;
  h.near = near_part(mesh, far);
  if (h.near.faces.empty()) h.near = MeshPart{};
  else h.mesh = part_mesh(mesh, h.near);
  return h;
}

TriMesh part_mesh(const TriMeshRef& mesh, const MeshPart& part) {
  for (const int v : part.vertices)
    if (v < 0 || v >= mesh.V.rows())
      throw InvalidParameterError("part_mesh: the part's vertex " + std::to_string(v) +
                                  " is not one of the mesh's " + std::to_string(mesh.V.rows()));
  for (const int f : part.faces)
    if (f < 0 || f >= mesh.F.rows())
      throw InvalidParameterError("part_mesh: the part's face " + std::to_string(f) +
                                  " is not one of the mesh's " + std::to_string(mesh.F.rows()));
  check_face_indices(mesh.F, mesh.V.rows());
  std::vector<int> index(static_cast<size_t>(mesh.V.rows()), -1);
  TriMesh m{Vertices(static_cast<Eigen::Index>(part.vertices.size()), 3),
            Faces(static_cast<Eigen::Index>(part.faces.size()), 3)};
  for (size_t i = 0; i < part.vertices.size(); ++i) {
    index[static_cast<size_t>(part.vertices[i])] = static_cast<int>(i);
    m.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(part.vertices[i]);
  }
  for (size_t i = 0; i < part.faces.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const int v = index[static_cast<size_t>(mesh.F(part.faces[i], k))];
      if (v < 0) throw InvalidParameterError("part_mesh: a face of the part uses a vertex outside it");
      m.F(static_cast<Eigen::Index>(i), k) = v;
    }
  return m;
}

namespace {
void add_unfold(UnfoldReport& to, const UnfoldReport& r) {
  to.folded_before += r.folded_before;
  to.folded_after += r.folded_after;
  to.moved_vertices += r.moved_vertices;
  to.rounds = std::max(to.rounds, r.rounds);
}
}  // namespace

DenoiseResult denoise_parts(const TriMeshRef& mesh, const std::vector<MeshPart>& parts,
                            const std::vector<MethodOptions>& options,
                            const ProgressCallback& progress, std::vector<PartResult>* parts_out) {
  if (options.size() != parts.size())
    throw InvalidParameterError("denoise_parts: one MethodOptions per part is needed");
  validate_mesh(mesh);
  DenoiseResult whole;
  whole.V = mesh.V;
  std::vector<PartResult> done;
  std::vector<char> in_part(static_cast<size_t>(mesh.F.rows()), 0);
  for (size_t i = 0; i < parts.size(); ++i) {
    const MeshPart& part = parts[i];
    const TriMesh m = part_mesh(mesh, part);  // checks the part's ids
    for (const int f : part.faces) in_part[static_cast<size_t>(f)] = 1;
    PartResult pr{static_cast<int>(m.F.rows()), static_cast<int>(m.V.rows()), options[i],
                  denoise(m, options[i], progress)};
    const DenoiseResult& r = pr.result;
    for (size_t v = 0; v < part.vertices.size(); ++v)
      whole.V.row(part.vertices[v]) = r.V.row(static_cast<Eigen::Index>(v));
    if (r.normals.rows() > 0) {
      if (whole.normals.rows() == 0) whole.normals = Vectors::Zero(mesh.F.rows(), 3);
      for (size_t f = 0; f < part.faces.size(); ++f)
        whole.normals.row(part.faces[f]) = r.normals.row(static_cast<Eigen::Index>(f));
    }
    if (i == 0) whole.iterations = r.iterations, whole.residual = r.residual;
    whole.seconds += r.seconds;
    whole.seconds_normals += r.seconds_normals;
    whole.seconds_vertices += r.seconds_vertices;
    for (const DenoiseCountField& c : kDenoiseCountFields) whole.*c.member += r.*c.member;
    add_unfold(whole.unfold_input, r.unfold_input);
    add_unfold(whole.unfold_output, r.unfold_output);
    for (const auto& [name, s] : r.profile.seconds) whole.profile.add_seconds(name, s);
    for (const auto& [name, n] : r.profile.counts) whole.profile.add_count(name, n);
    if (parts_out) done.push_back(std::move(pr));
  }
  if (parts_out) *parts_out = std::move(done);
  if (whole.normals.rows() > 0 && std::count(in_part.begin(), in_part.end(), 0) > 0) {
    const Vectors own = face_normals(whole.V, mesh.F);
    for (size_t f = 0; f < in_part.size(); ++f)
      if (!in_part[f]) whole.normals.row(static_cast<Eigen::Index>(f)) = own.row(static_cast<Eigen::Index>(f));
  }
  return whole;
}

}  // namespace meshdenoise
