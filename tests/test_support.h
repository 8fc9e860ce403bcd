// Helpers shared by the test files: noisy procedural shapes, rigid motions, comparisons, data.
#pragma once

#include <omp.h>
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "meshdenoise/mesh.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"

namespace meshdenoise::test {

/// shape with seeded Gaussian noise of level x mean edge length along the vertex normals.
inline TriMesh with_noise(TriMesh shape, std::uint64_t seed, double level = 0.2) {
  NoiseOptions n;
  n.level = level;
  n.seed = seed;
  shape.V = add_noise(shape.V, shape.F, n);
  return shape;
}

/// m with its faces and vertices in a seeded random order (far from the library's internal one).
inline TriMesh shuffled(const TriMesh& m, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<int> fperm(static_cast<size_t>(m.F.rows())), vperm(static_cast<size_t>(m.V.rows()));
  std::iota(fperm.begin(), fperm.end(), 0);
  std::iota(vperm.begin(), vperm.end(), 0);
  std::shuffle(fperm.begin(), fperm.end(), rng);
  std::shuffle(vperm.begin(), vperm.end(), rng);
  TriMesh out{Vertices(m.V.rows(), 3), Faces(m.F.rows(), 3)};
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) out.V.row(vperm[static_cast<size_t>(v)]) = m.V.row(v);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      out.F(fperm[static_cast<size_t>(f)], k) = vperm[static_cast<size_t>(m.F(f, k))];
  return out;
}

inline Eigen::Matrix3d rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// Largest distance between corresponding rows.
inline double max_row_distance(const Vertices& a, const Vertices& b) {
  return (a - b).rowwise().norm().maxCoeff();
}

/// Sets the OpenMP thread count for its lifetime, then puts the previous one back.
class ScopedThreads {
 public:
  explicit ScopedThreads(int n) : before_(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~ScopedThreads() { omp_set_num_threads(before_); }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int before_;
};

/// A vertex update case: a noisy icosphere(subdivisions), its topology, and the clean face
/// normals as targets.
struct VertexUpdateCase {
  TriMesh clean, mesh;
  Topology topo;
  Vectors targets;
};
inline VertexUpdateCase vertex_update_case(int subdivisions) {
  VertexUpdateCase c;
  c.clean = icosphere(subdivisions);
  c.mesh = with_noise(c.clean, 5, 0.3);
  c.topo = build_topology(c.mesh.F, static_cast<int>(c.mesh.V.rows()));
  c.targets = face_normals(c.clean.V, c.mesh.F);
  return c;
}
/// The subtree-solve case: icosphere(6), 40,962 vertices, above CholmodFactor::kParallelSolveRows.
inline VertexUpdateCase subtree_solve_case() { return vertex_update_case(6); }

/// ../shared/data/pairs/NAME (tests skip themselves when it does not exist).
inline std::filesystem::path pair_dir(const std::string& name) {
  return std::filesystem::path(MESHDENOISE_DATA_DIR) / "pairs" / name;
}

}  // namespace meshdenoise::test
