#include "meshdenoise/vertex_update.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "meshdenoise/errors.h"
#include "huge_pages.h"
#include "spd_solver.h"
#include "thread_budget.h"
#include "timer.h"
#include "reorder.h"
#include "vertex_update_detail.h"

namespace meshdenoise {
namespace {

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

void validate(const VertexUpdateOptions& o, const FacesRef& F, const Vectors& targets) {
  o.validate();
  if (targets.rows() != F.rows())
    throw InvalidParameterError("target normals must have one row per face");
  for (Eigen::Index f = 0; f < targets.rows(); ++f) {
    if (!targets.row(f).allFinite())
      throw InvalidParameterError("target normal of face " + std::to_string(f) +
                                  " is not finite (NaN or inf)");
    // Unit or zero (no target): a longer one scales the face's projection, and x1000 had
    // given an all-NaN result.
    const double n = targets.row(f).norm();
    if (n != 0 && std::abs(n - 1) > 1e-3)
      throw InvalidParameterError("target normal of face " + std::to_string(f) + " has length " +
                                  std::to_string(n) + "; unit (or zero) normals are expected");
  }
}

using RowVertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

double normal_deviation(const Vertices& X, const FacesRef& F, const Vectors& targets) {
  const Vectors n = face_normals(X, F);
  double sum = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) sum += (n.row(f) - targets.row(f)).squaredNorm();
  return std::sqrt(sum / static_cast<double>(std::max<Eigen::Index>(1, F.rows())));
}

// The same from row-major positions, in parallel over fixed blocks (the same value for any
// number of threads; it may differ from normal_deviation in the last bits).
double normal_deviation_rows(const RowVertices& X, const FacesRef& F, const Vectors& targets) {
  const Eigen::Index nf = F.rows(), block = 4096, blocks = (nf + block - 1) / block;
  std::vector<double> partial(static_cast<size_t>(blocks), 0.0);
#pragma omp parallel for schedule(static)
  for (Eigen::Index k = 0; k < blocks; ++k) {
    double sum = 0;
    for (Eigen::Index f = k * block; f < std::min(nf, (k + 1) * block); ++f) {
      const Eigen::RowVector3d a = X.row(F(f, 0)), b = X.row(F(f, 1)), c = X.row(F(f, 2));
      const Eigen::RowVector3d n = (b - a).cross(c - a);
      const double len = n.norm();
      const Eigen::RowVector3d u = len > 0 ? Eigen::RowVector3d(n / len) : Eigen::RowVector3d::Zero();
      sum += (u - targets.row(f)).squaredNorm();
    }
    partial[static_cast<size_t>(k)] = sum;
  }
  double sum = 0;
  for (double p : partial) sum += p;
  return std::sqrt(sum / static_cast<double>(std::max<Eigen::Index>(1, nf)));
}

// A^T A = sum_f S_f^T (I - 11^T/3) S_f + w I, built row by row from the vertex-face incidence
// (symmetric: the rows are also the columns). Each entry sums equal terms (2/3 or -1/3, then w
// on the diagonal), so it equals the triplet assembly bit for bit.
Eigen::SparseMatrix<double> vertex_system(const FacesRef& F, const Topology& topo, Eigen::Index nv,
                                          double w) {
  std::vector<int> outer(static_cast<size_t>(nv) + 1, 0);
  auto row = [&](Eigen::Index v, std::vector<std::pair<int, double>>& entries) {
    entries.clear();
    auto add = [&](int u, double x) {
      for (auto& [col, value] : entries)
        if (col == u) {
          value += x;
          return;
        }
      entries.emplace_back(u, x);
    };
    const int begin = topo.vertex_face_offsets[static_cast<size_t>(v)];
    for (int i = begin; i < topo.vertex_face_offsets[static_cast<size_t>(v) + 1]; ++i) {
      const int f = topo.vertex_faces[static_cast<size_t>(i)];
      if (i > begin && topo.vertex_faces[static_cast<size_t>(i) - 1] == f) continue;  // listed per corner
      for (int a = 0; a < 3; ++a) {
        if (F(f, a) != v) continue;
        for (int b = 0; b < 3; ++b) add(F(f, b), a == b ? 2.0 / 3.0 : -1.0 / 3.0);
      }
    }
    add(static_cast<int>(v), w);
    std::sort(entries.begin(), entries.end());
  };
#pragma omp parallel
  {
    std::vector<std::pair<int, double>> entries;
#pragma omp for schedule(static)
    for (Eigen::Index v = 0; v < nv; ++v) {
      row(v, entries);
      outer[static_cast<size_t>(v) + 1] = static_cast<int>(entries.size());
    }
  }
  for (Eigen::Index v = 0; v < nv; ++v) outer[static_cast<size_t>(v) + 1] += outer[static_cast<size_t>(v)];
  Eigen::SparseMatrix<double> M(nv, nv);
  M.resizeNonZeros(outer.back());
  std::copy(outer.begin(), outer.end(), M.outerIndexPtr());
#pragma omp parallel
  {
    std::vector<std::pair<int, double>> entries;
#pragma omp for schedule(static)
    for (Eigen::Index v = 0; v < nv; ++v) {
      row(v, entries);
      int k = outer[static_cast<size_t>(v)];
      for (const auto& [col, value] : entries) {
        M.innerIndexPtr()[k] = col;
        M.valuePtr()[k++] = value;
      }
    }
  }
  return M;
}

// The corner 3 f + k each entry of topo.vertex_faces stands for: the faces around a vertex are
// listed once per corner at it, in face order and, within a face, in corner order. The
// right-hand side then gathers B by these indices without reading F in every iteration, and a
// face that repeats a vertex contributes each of its corners there once, as in the matrix.
std::vector<int> listed_corners(const FacesRef& F, const Topology& topo) {
  std::vector<int> corners(topo.vertex_faces.size());
  const Eigen::Index nv = static_cast<Eigen::Index>(topo.vertex_face_offsets.size()) - 1;
#pragma omp parallel for schedule(static)
  for (Eigen::Index v = 0; v < nv; ++v) {
    const int begin = topo.vertex_face_offsets[static_cast<size_t>(v)];
    int k = 0;
    for (int i = begin; i < topo.vertex_face_offsets[static_cast<size_t>(v) + 1]; ++i) {
      const int f = topo.vertex_faces[static_cast<size_t>(i)];
      // The next corner of f at v after the previous listing's (a new face starts at corner 0).
      k = (i > begin && topo.vertex_faces[static_cast<size_t>(i) - 1] == f) ? k + 1 : 0;
      while (k < 2 && F(f, k) != v) ++k;
      corners[static_cast<size_t>(i)] = 3 * f + k;
    }
  }
  return corners;
}

// Zhang et al. 2018: per face, the mean-centred corners P are projected onto the target plane; a
// face flipped against its target is collapsed onto its best-fitting line in that plane, an
// orientation-neutral target that lets the neighbours pull it back.
Vertices zhang2018(const VerticesRef& Vin, const FacesRef& F, const Topology& topo,
                   const Vectors& targets, const VertexUpdateOptions& o,
                   const ProgressCallback& progress, StageProfile& profile) {
  // Solved about the referenced vertices' centroid: the right-hand side w V0 + B and the CG's
  // residual cancel to about w (w ~ 1e-3) of their terms, so in absolute coordinates a mesh
  // 1e8 from the origin lost ~3000x the round-off of its coordinates (a flat plane moved 5e-5).
  Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
  long referenced = 0;
  for (int v = 0; v < topo.num_vertices; ++v)
    if (topo.is_referenced(v)) centre += Vin.row(v), ++referenced;
  if (referenced > 0) centre /= static_cast<double>(referenced);
  const Vertices centred = Vin.rowwise() - centre;
  const VerticesRef V0 = centred;

  detail::ThreadBudget threads;  // fewer threads while the cores are contended (same bits)
  detail::Timer clock;
  const Eigen::Index nv = V0.rows(), nf = F.rows();
  const double w = std::max(o.fidelity, 1e-9) * static_cast<double>(nf) /
                   static_cast<double>(std::max<Eigen::Index>(1, nv));
  // The matrix is fixed for all iterations: one factorisation, or one incomplete Cholesky
  // factor for the CG steps.
  const bool cg = o.solver == VertexSolver::ConjugateGradient ||
                  (o.solver == VertexSolver::Automatic && nv >= kIterativeVertexRows);
  detail::SpdSolverOptions so;  // CG: SpdSolver's iteration cap, then its CHOLMOD fallback
  so.who = "vertex update";
  so.method = cg ? LinearSolver::ConjugateGradient : LinearSolver::Cholesky;
  if (cg) {
    so.cg_tolerance = kVertexStepReduction;
    so.preconditioner = CgPreconditioner::IncompleteCholesky;
    so.fixed_matrix = true;
  }
  detail::SpdSolver solver(so);
  detail::IncompleteCholesky::Matrix M;  // CG: row-major rows for the residual and the CG
  if (cg) M = vertex_system(F, topo, nv, w);
  else solver.factorize(vertex_system(F, topo, nv, w));
  profile.add_seconds("factor", clock.lap());

  const std::vector<int> corners = listed_corners(F, topo);
  RowVertices X = V0;  // row-major: a face's corners are three cache lines, not nine
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> B(nf, 9);
  detail::advise_huge_pages(B.data(), static_cast<size_t>(B.size()) * sizeof(double));
  Eigen::MatrixXd rhs(cg ? 0 : nv, 3);
  RowVertices residual(cg ? nv : 0, 3), step(cg ? nv : 0, 3);  // CG: M step = rhs - M X
  long cg_iterations = 0;
  for (int it = 0; it < o.iterations; ++it) {
#pragma omp parallel for schedule(static)
    for (Eigen::Index f = 0; f < nf; ++f) {
      RowMat3 P;
      for (int k = 0; k < 3; ++k) P.row(k) = X.row(F(f, k));
      const Eigen::RowVector3d mean = P.colwise().mean();
      P.rowwise() -= mean;
      const Eigen::RowVector3d m = targets.row(f);
      RowMat3 T = P;
      if (m.squaredNorm() > 0) {
        T = P - (P * m.transpose()) * m;
        const Eigen::RowVector3d n = (P.row(1) - P.row(0)).cross(P.row(2) - P.row(0));
        if (n.dot(m) < 0) {
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(T.transpose() * T);
          const Eigen::Vector3d d = es.eigenvectors().col(2);
          T = (T * d) * d.transpose();
        }
      }
      B.row(f) = Eigen::Map<const Eigen::Matrix<double, 1, 9>>(T.data());
    }
    profile.add_seconds("iterations/projection", clock.lap());
#pragma omp parallel for schedule(static)
    for (Eigen::Index v = 0; v < nv; ++v) {
      Eigen::RowVector3d s = w * V0.row(v);
      for (int i = topo.vertex_face_offsets[v]; i < topo.vertex_face_offsets[v + 1]; ++i)
        s += Eigen::Map<const Eigen::RowVector3d>(B.data() + 3 * Eigen::Index{corners[i]});
      if (cg) {  // the residual of X: the step's right-hand side, in the same pass
        for (int k = M.outerIndexPtr()[v]; k < M.outerIndexPtr()[v + 1]; ++k)
          s -= M.valuePtr()[k] * X.row(M.innerIndexPtr()[k]);
        residual.row(v) = s;
      } else {
        rhs.row(v) = s;
      }
    }
    profile.add_seconds("iterations/rhs", clock.lap());
    if (cg) {
      // The step from zero, so the tolerance is relative to the step's own initial residual
      // (not to |rhs|, which grows with the distance of the mesh from the origin).
      step.setZero();
      cg_iterations += solver.solve(M, residual, step).cg_iterations;
      X += step;
    } else {
      solver.solve_factored(rhs, X);
    }
    profile.add_seconds("iterations/solve", clock.lap());
    if (progress) progress({"vertices", it + 1, o.iterations, normal_deviation_rows(X, F, targets)});
    threads.step();
    profile.add_seconds("iterations/progress", clock.lap());
  }
  profile.add_count("thread drops", threads.drops());
  if (cg) profile.add_count("cg iterations", cg_iterations);
  Vertices out = X.rowwise() + centre;
  for (int v = 0; v < topo.num_vertices; ++v)  // unreferenced: exactly where they were
    if (!topo.is_referenced(v)) out.row(v) = Vin.row(v);
  return out;
}

// Sun et al. 2007: x_i += 1/|F(i)| sum_j n_j (n_j . (c_j - x_i)), all from the previous positions.
Vertices sun2007(const VerticesRef& V0, const FacesRef& F, const Topology& topo, const Vectors& targets,
                 const VertexUpdateOptions& o, const ProgressCallback& progress,
                 StageProfile& profile) {
  detail::ThreadBudget threads;
  detail::Timer clock;
  Vertices X = V0, next = V0;
  const Eigen::Index nv = V0.rows();
  for (int it = 0; it < o.iterations; ++it) {
    const Vectors c = face_centroids(X, F);
#pragma omp parallel for schedule(static)
    for (Eigen::Index v = 0; v < nv; ++v) {
      Eigen::RowVector3d delta = Eigen::RowVector3d::Zero();
      int count = 0;
      for (int i = topo.vertex_face_offsets[v]; i < topo.vertex_face_offsets[v + 1]; ++i) {
        const int f = topo.vertex_faces[i];
        const Eigen::RowVector3d n = targets.row(f);
        if (n.squaredNorm() == 0) continue;
        delta += n * n.dot(c.row(f) - X.row(v));
        ++count;
      }
      next.row(v) = count ? Eigen::RowVector3d(X.row(v) + delta / count) : Eigen::RowVector3d(X.row(v));
    }
    X.swap(next);
    profile.add_seconds("iterations", clock.lap());
    if (progress) progress({"vertices", it + 1, o.iterations, normal_deviation(X, F, targets)});
    threads.step();
    profile.add_seconds("iterations/progress", clock.lap());
  }
  profile.add_count("thread drops", threads.drops());
  return X;
}

}  // namespace

void VertexUpdateOptions::validate() const { check_parameters(*this, "vertex update"); }

PositionResult update_vertices(const VerticesRef& V0, const FacesRef& F, const Topology& topo,
                               const Vectors& target_normals, const VertexUpdateOptions& options,
                               const ProgressCallback& progress) {
  validate(options, F, target_normals);
  check_topology(topo, V0, F, "update_vertices");
  validate_mesh(TriMeshRef{V0, F});
  if (!detail::in_locality_order(V0, F))
    return detail::run_reordered(V0, F, [&](const Vertices& V2, const Faces& F2, const Topology& t2,
                                         const detail::MeshOrder& order) {
      return update_vertices(V2, F2, t2, detail::faces_from_input_order(target_normals, order), options, progress);
    });
  PositionResult result =
      detail::update_vertices_as_given(V0, F, topo, target_normals, options, progress);
  result.residual = normal_deviation(result.V, F, target_normals);
  return result;
}

namespace detail {

PositionResult update_vertices_as_given(const VerticesRef& V0, const FacesRef& F,
                                        const Topology& topo, const Vectors& target_normals,
                                        const VertexUpdateOptions& options,
                                        const ProgressCallback& progress) {
  PositionResult result;
  result.V = options.scheme == VertexUpdateScheme::Zhang2018
                 ? zhang2018(V0, F, topo, target_normals, options, progress, result.profile)
                 : sun2007(V0, F, topo, target_normals, options, progress, result.profile);
  result.iterations = options.iterations;
  return result;
}

}  // namespace detail

}  // namespace meshdenoise
