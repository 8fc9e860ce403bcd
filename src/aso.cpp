#include "meshdenoise/aso.h"

#include "meshdenoise/parts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "huge_pages.h"
#include "normal_system.h"
#include "proximal_map.h"
#include "spd_solver.h"
#include "thread_budget.h"
#include "timer.h"
#include "meshdenoise/errors.h"
#include "reorder.h"

namespace meshdenoise {
namespace {

using detail::Block3;

// The stall rule (AsoOptions::stall_window): true when the smallest of the last W changes is not
// 10% below the smallest of the W before. With dynamic weights the change can settle on a plateau
// above the tolerance, where further iterations move the result without a trend; a slow but
// steady fall (large meshes) goes on (docs/methods/aso.md, "Stopping").
constexpr double kStallRatio = 0.9;
bool stalled(const std::vector<double>& changes, int window) {
  const size_t W = static_cast<size_t>(window);
  if (W == 0 || changes.size() < 2 * W) return false;
  const auto end = changes.end();
  return *std::min_element(end - W, end) >= kStallRatio * *std::min_element(end - 2 * W, end - W);
}

// Sums f(i) over 0 <= i < n in fixed blocks, in parallel, then the blocks in order: the result
// does not depend on the number of threads.
template <class Fn>
double blocked_sum(Eigen::Index n, Fn&& f) {
  constexpr Eigen::Index block = 4096;
  const Eigen::Index blocks = (n + block - 1) / block;
  std::vector<double> partial(static_cast<size_t>(blocks), 0.0);
#pragma omp parallel for schedule(static)
  for (Eigen::Index k = 0; k < blocks; ++k) {
    double s = 0;
    for (Eigen::Index i = k * block; i < std::min(n, (k + 1) * block); ++i) s += f(i);
    partial[static_cast<size_t>(k)] = s;
  }
  double sum = 0;
  for (double s : partial) sum += s;
  return sum;
}

// Guide normals G (#F x 3) from unit normals N: per face t, m_t = the unit direction of the sum
// over the faces s sharing a vertex with t of area(s) N(s), counted once per shared vertex (t
// three times, its edge neighbours twice); then G(t) = the same sum with each term also weighted
// by exp(-|m_t - N(s)|^2 / 2h^2), normalised. Slivers, whose own normals the noise turns anywhere,
// weigh little; the kernel keeps the faces across a sharp edge out of the mean of the faces next
// to it. A vanishing sum keeps the previous value. Gathered per vertex or per face, never
// scattered: the same bits on any number of threads.
void guide_normals(const FacesRef& F, const Topology& topo, const Eigen::VectorXd& area,
                   const Block3& N, double h, Block3& vertex_sum, Block3& G) {
  const Eigen::Index nv = static_cast<Eigen::Index>(topo.vertex_face_offsets.size()) - 1;
  const Eigen::Index nf = F.rows();
  // Calls f(s) for every face s at vertex v, once per face.
  auto for_faces_at = [&](int v, auto&& f) {
    const int begin = topo.vertex_face_offsets[static_cast<size_t>(v)];
    for (int i = begin; i < topo.vertex_face_offsets[static_cast<size_t>(v) + 1]; ++i) {
      const int s = topo.vertex_faces[static_cast<size_t>(i)];
      if (i > begin && topo.vertex_faces[static_cast<size_t>(i) - 1] == s) continue;  // per corner
      f(s);
    }
  };
  auto unit_or = [](const Eigen::RowVector3d& g, const Eigen::RowVector3d& fallback) {
    const double len = g.norm();
    return len > 1e-300 ? Eigen::RowVector3d(g / len) : fallback;
  };
  vertex_sum.resize(nv, 3);
  G.resize(nf, 3);
#pragma omp parallel for schedule(static)
  for (Eigen::Index v = 0; v < nv; ++v) {
    Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
    for_faces_at(static_cast<int>(v), [&](int f) { s += area(f) * N.row(f); });
    vertex_sum.row(v) = s;
  }
  const double inv = 1.0 / (2.0 * h * h);
#pragma omp parallel for schedule(static)
  for (Eigen::Index t = 0; t < nf; ++t) {
    const Eigen::RowVector3d mean = unit_or(
        vertex_sum.row(F(t, 0)) + vertex_sum.row(F(t, 1)) + vertex_sum.row(F(t, 2)), N.row(t));
    Eigen::RowVector3d g = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 3; ++k)
      for_faces_at(F(t, k), [&](int f) {
        g += area(f) * std::exp(-(mean - N.row(f)).squaredNorm() * inv) * N.row(f);
      });
    G.row(t) = unit_or(g, mean);
  }
}

}  // namespace

void AsoOptions::validate() const { check_parameters(*this, method); }

const std::vector<Preset<AsoOptions>>& AsoOptions::presets() {
  static const std::vector<Preset<AsoOptions>> table = [] {
    AsoOptions smooth;
    smooth.alpha = 8.0;
    smooth.sigma = 3.0;
    smooth.penalty = 0.8;
    smooth.stall_window = 15;  // chosen on 65 inputs and the 1.1M recipe (aso.md, "Stopping")
    return std::vector<Preset<AsoOptions>>{
        {"cad", "sharp features (CAD parts): the defaults", AsoOptions{}},
        {"smooth", "organic shapes and scans", smooth}};
  }();
  return table;
}

AsoOptions AsoOptions::preset(std::string_view name) {
  std::string names;
  for (const auto& p : presets()) {
    if (p.name == name) return p.options;
    names += (names.empty() ? "" : " or ") + std::string(p.name);
  }
  throw InvalidParameterError("unknown ASO preset '" + std::string(name) + "' (expected " +
                              names + ")");
}

double alpha_bbox_equivalent(double alpha, const VerticesRef& V, const FacesRef& F) {
  const FarHoldOut far = hold_out_far_faces(TriMeshRef{V, F});
  if (far.held_out())
    return alpha * bounding_box_diagonal(far.mesh.V, far.mesh.F) / mean_edge_length(far.mesh.V, far.mesh.F);
  return alpha * bounding_box_diagonal(V, F) / mean_edge_length(V, F);
}

NormalFilterResult aso_filter_normals(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                                      const AsoOptions& o, const ProgressCallback& progress) {
  o.validate();
  check_topology(topo, V, F, "aso_filter_normals");
  validate_mesh(TriMeshRef{V, F});  // a bad mesh fails here, named
  if (!detail::in_locality_order(V, F))
    return detail::run_reordered(V, F, [&](const Vertices& V2, const Faces& F2, const Topology& t2,
                                         const detail::MeshOrder&) {
      return aso_filter_normals(V2, F2, t2, o, progress);
    });
  detail::ThreadBudget threads;  // fewer threads while the cores are contended (same bits)
  detail::Timer clock;
  NormalFilterResult result;
  StageProfile& profile = result.profile;
  const Eigen::Index nf = F.rows();
  // Unit mean edge length: areas scale by 1/l^2, lengths by 1/l; normals are unchanged.
  const double l = mean_edge_length(V, F);
  if (!(l > 0)) throw InvalidMeshError("the mesh has zero mean edge length (all its vertices in one place)");
  Block3 Nin;  // row-major internally: a face's normal is one cache line, not three
  Eigen::VectorXd area;
  std::optional<detail::NormalSystem> system_storage;
  {
    const Vertices Vs = V / l;
    Nin = face_normals(Vs, F);
    area = face_areas(Vs, F);
    system_storage.emplace(o.regularizer, Vs, F, topo);
  }
  detail::NormalSystem& system = *system_storage;
  const double area_sum = std::max(area.sum(), 1e-300);
  const Eigen::VectorXd& m = system.measure();
  const double sigma = !o.isotropic ? o.sigma : std::numeric_limits<double>::infinity();
  // Weights from the normals themselves (the paper), or from their guide normals.
  Block3 ring_sum, guide;
  auto set_weights = [&](const Block3& normals) {
    if (!o.guided_weights || o.isotropic) return system.set_weights(normals, sigma);
    guide_normals(F, topo, area, normals, o.guide_sigma, ring_sum, guide);
    system.set_weights(guide, sigma);
  };
  set_weights(Nin);
  // The paper's weights from the new normals are computed in the P-step's pass (which reads
  // the old ones), staged in the right-hand side's array, dead from the solve to the next
  // assembly; guide normals need a pass of their own first.
  const bool dynamic_weights = !o.fixed_weights && !o.isotropic;
  const bool staged_weights = dynamic_weights && !o.guided_weights;
  const double weight_inv = detail::NormalSystem::weight_inverse(sigma);
  // Inexact N-steps: solve to a residual proportional to how far the normals still move
  // (docs/methods/aso.md, "Solver accuracy"); c = 0 is the fixed floor.
  // Incomplete Cholesky refactorised every step: the factor costs about one application, and a stale
  // one moves the ALM's stopping point (docs/results/performance.md).
  std::optional<detail::SpdSolver> solver_storage;
  solver_storage.emplace(
      detail::SpdSolverOptions{o.solver, AsoOptions::kCgFloor, 2000, "ASO N-step", o.cg_preconditioner});
  detail::SpdSolver& solver = *solver_storage;

  // N-step: (alpha A + r D^T L D) N = alpha A Nin + D^T L (r P + lambda), then normalise.
  // Tiny diagonal shift keeps M definite for zero-area faces without neighbours.
  const Eigen::VectorXd alpha_area = o.alpha * area;
  const Eigen::VectorXd fidelity =
      alpha_area.array() + 1e-10 * o.alpha * std::max(area.mean(), 1e-300);
  const double r = o.penalty, measure_sum = std::max(m.sum(), 1e-300);
  const detail::ProximalMap prox(o.norm, r, o.huber_delta);  // the P-step's, per row

  // Work arrays live across iterations (no per-iteration allocation). Y = L (r P + lambda) is
  // all the next N-step needs of P, so P itself is never stored.
  const Eigen::Index rows = system.rows();
  Block3 X = Nin, rhs(nf, 3), lambda(rows, 3), Y(rows, 3);
  for (Block3* b : {&lambda, &Y}) {
    detail::advise_huge_pages(b->data(), static_cast<size_t>(b->size()) * sizeof(double));
    b->setZero();
  }
  Block3 N = Nin;
  profile.add_seconds("operator", clock.lap());
  std::vector<double> changes;  // per iteration, for the stall rule
  for (int k = 1; k <= o.iterations; ++k) {
    system.assemble(o.penalty, fidelity, alpha_area, Nin, Y, rhs);
    profile.add_seconds("assembly", clock.lap());
    const detail::SpdSolveReport report = solver.solve(system.matrix(), rhs, X);
    profile.add_count("cg iterations", report.cg_iterations);
    profile.add_count("factorisations", report.factorised ? 1 : 0);
    profile.add_seconds("solve", clock.lap());

    // Normalise, and the area-weighted mean squared change (against zero at k = 1).
    const bool first = k == 1;
    const double change = blocked_sum(nf, [&](Eigen::Index t) {
      const double len = X.row(t).norm();
      const Eigen::RowVector3d n =
          len > 1e-300 ? Eigen::RowVector3d(X.row(t) / len) : Eigen::RowVector3d::Zero();
      const double d = first ? n.squaredNorm() : (n - N.row(t)).squaredNorm();
      N.row(t) = n;
      return area(t) / area_sum * d;
    });
    profile.add_seconds("normalise", clock.lap());
    solver.set_cg_tolerance(std::clamp(o.cg_tolerance * std::sqrt(change), AsoOptions::kCgFloor,
                                           AsoOptions::kCgCeiling));

    // P-step: the proximal map of the norm at W = D N - lambda / r; then the multiplier, and Y
    // for the next N-step. Rows of face t are contiguous.
    const double res2 = blocked_sum(nf, [&](Eigen::Index t) {
      double s = 0;
      const int ti = static_cast<int>(t);
      Eigen::RowVector3d DN_rows[3];  // a face has at most 3 rows (second order, Laplace)
      system.apply_face(ti, N, DN_rows);
      const int begin = system.row_begin(ti), count = system.row_begin(ti + 1) - begin;
      for (int q = 0; q < count; ++q) {
        const int i = begin + q;
        // Fixed-size views of the row (element-wise the same operations as on lambda.row(i)).
        Eigen::Map<Eigen::RowVector3d> L(lambda.data() + 3 * static_cast<Eigen::Index>(i));
        Eigen::Map<Eigen::RowVector3d> Yi(Y.data() + 3 * static_cast<Eigen::Index>(i));
        const Eigen::RowVector3d& DN = DN_rows[q];
        const Eigen::RowVector3d W = DN - L / r;
        const Eigen::RowVector3d P = prox(W);
        const Eigen::RowVector3d gap = P - DN;
        L += r * gap;
        s += m(i) * gap.squaredNorm();
        Yi = m(i) * (r * P + L);
      }
      if (staged_weights) system.stage_weights(ti, N, weight_inv, rhs);  // rhs is dead here
      return s;
    });
    if (staged_weights) system.commit_weights(rhs);
    profile.add_seconds("shrinkage", clock.lap());
    if (dynamic_weights && !staged_weights) {
      set_weights(N);
      profile.add_seconds("weights", clock.lap());
    }

    result.change = change;
    result.residual = std::sqrt(res2 / measure_sum);
    result.iterations = k;
    if (progress) progress({"normals", k, o.iterations, result.change});
    threads.step();
    clock.lap();
    if (result.change < o.tolerance) break;
    changes.push_back(change);
    if (stalled(changes, o.stall_window)) break;
  }
  profile.add_count("thread drops", threads.drops());
  // The system, its factor and the work arrays go before the copy into the result (a column-major
  // #F x 3 array), which would otherwise raise the stage's peak memory.
  solver_storage.reset();
  system_storage.reset();
  for (Block3* b : {&X, &rhs, &lambda, &Y, &Nin, &ring_sum, &guide}) b->resize(0, 3);
  result.normals = N;
  return result;
}

}  // namespace meshdenoise
