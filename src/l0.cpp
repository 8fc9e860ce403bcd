#include "meshdenoise/l0.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include <omp.h>
#include <string>

#include "spd_solver.h"
#include "meshdenoise/errors.h"
#include "reorder.h"
#include "thread_budget.h"
#include "timer.h"

namespace meshdenoise {

namespace {

constexpr int kMaxRounds = 10000;

int count_rounds(double beta_min, double beta_max, double rate) {
  int n = 0;
  for (double beta = beta_min; beta < beta_max && n <= kMaxRounds; beta *= rate) ++n;
  return n;
}

// One operator row: edge (p1, p3) with opposite vertices p2 (first face) and p4 (second face),
// stored in the paper's order {p1, p2, p3, p4}.
struct Quad {
  std::array<int, 4> v;
  int f0, f1;       // the two faces
  bool consistent;  // the faces traverse the edge in opposite directions
};

using Coef = std::array<double, 4>;
using Row3 = Eigen::RowVector3d;
using SpMat = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

// Rows of D: manifold-interior edges whose four vertices are distinct. Boundary and non-manifold
// edges (valence != 2) and faces with repeated vertices get no row.
std::vector<Quad> operator_quads(const FacesRef& F, const Topology& topo) {
  std::vector<Quad> quads;
  quads.reserve(static_cast<size_t>(topo.num_edges()));
  auto corner_of = [&](int f, int e) {
    for (int k = 0; k < 3; ++k)
      if (topo.face_edges(f, k) == e) return k;
    return -1;
  };
  for (int e = 0; e < topo.num_edges(); ++e) {
    if (topo.edge_valence(e) != 2) continue;
    const int f0 = topo.edge_faces[topo.edge_face_offsets[e]];
    const int f1 = topo.edge_faces[topo.edge_face_offsets[e] + 1];
    if (f0 == f1) continue;
    const int k0 = corner_of(f0, e), k1 = corner_of(f1, e);
    if (k0 < 0 || k1 < 0) continue;
    const int a = topo.edges(e, 0), b = topo.edges(e, 1);
    const int o0 = F(f0, k0), o1 = F(f1, k1);
    if (a == b || o0 == o1 || o0 == a || o0 == b || o1 == a || o1 == b) continue;
    // Face f traverses its edge k from F(f, k+1) to F(f, k+2).
    const bool consistent = F(f0, (k0 + 1) % 3) == F(f1, (k1 + 2) % 3);
    quads.push_back({{a, o0, b, o1}, f0, f1, consistent});
  }
  return quads;
}

// Area-based edge operator of He and Schaefer 2013 for one edge. Written through the feet q2, q4
// of p2, p4 on the line p1p3 (parameters t2, t4):
//   D p = (S134 (p2 - q2) + S123 (p4 - q4)) / (S123 + S134),
// which expands to the paper's coefficients and vanishes exactly when the two triangles are
// coplanar with p2, p4 on opposite sides. Guards keep degenerate geometry finite: a collapsed
// edge takes t = 1/2 and two collapsed triangles take equal weights.
Coef area_coefficients(const Vertices& P, const Quad& q) {
  const Row3 p1 = P.row(q.v[0]), p2 = P.row(q.v[1]), p3 = P.row(q.v[2]), p4 = P.row(q.v[3]);
  constexpr double tiny = 1e-14;  // in units of l̄^2
  const Row3 e = p3 - p1;
  const double l2 = e.squaredNorm();
  const double s123 = 0.5 * (p2 - p1).cross(e).norm();
  const double s134 = 0.5 * e.cross(p4 - p1).norm();
  const double s = s123 + s134;
  const double w2 = s > tiny ? s134 / s : 0.5;
  const double w4 = s > tiny ? s123 / s : 0.5;
  const double t2 = l2 > tiny ? (p2 - p1).dot(e) / l2 : 0.5;
  const double t4 = l2 > tiny ? (p4 - p1).dot(e) / l2 : 0.5;
  return {-(w2 * (1 - t2) + w4 * (1 - t4)), w2, -(w2 * t2 + w4 * t4), w4};
}

void compute_coefficients(const Vertices& P, const std::vector<Quad>& quads,
                          std::vector<Coef>& coef) {
  coef.resize(quads.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < static_cast<long>(quads.size()); ++i)
    coef[i] = area_coefficients(P, quads[i]);
}

Row3 apply(const Coef& c, const Quad& q, const Vertices& P) {
  return c[0] * P.row(q.v[0]) + c[1] * P.row(q.v[1]) + c[2] * P.row(q.v[2]) + c[3] * P.row(q.v[3]);
}

// R(e) p = p1 - p2 + p3 - p4: pulls each quad towards a parallelogram.
constexpr std::array<double, 4> kR = {1.0, -1.0, 1.0, -1.0};

Row3 apply_r(const Quad& q, const Vertices& P) {
  return P.row(q.v[0]) - P.row(q.v[1]) + P.row(q.v[2]) - P.row(q.v[3]);
}

// Mean angle between the two face normals over the operator edges (radians), orientation-neutral.
double mean_dihedral_angle(const Vertices& P, const FacesRef& F, const std::vector<Quad>& quads) {
  const Vectors N = face_normals(P, F);
  double sum = 0;
  long count = 0;
  for (const Quad& q : quads) {
    const Row3 n0 = N.row(q.f0), n1 = N.row(q.f1);
    if (n0.squaredNorm() == 0 || n1.squaredNorm() == 0) continue;
    const double c = std::clamp((q.consistent ? 1.0 : -1.0) * n0.dot(n1), -1.0, 1.0);
    sum += std::acos(c);
    ++count;
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

// CSR lists of `keys` grouped by `bucket(key)`, each list in the order the keys are given.
struct Lists {
  std::vector<int> offsets, keys;
};

template <class Bucket>
Lists group_by(int buckets, int count, Bucket&& bucket) {
  Lists l;
  l.offsets.assign(static_cast<size_t>(buckets) + 1, 0);
  for (int key = 0; key < count; ++key) ++l.offsets[bucket(key) + 1];
  for (int b = 0; b < buckets; ++b) l.offsets[b + 1] += l.offsets[b];
  l.keys.resize(static_cast<size_t>(count));
  std::vector<int> fill(l.offsets.begin(), l.offsets.end() - 1);
  for (int key = 0; key < count; ++key) l.keys[fill[bucket(key)]++] = key;
  return l;
}

// I + a R^T R + beta D^T D, both triangles stored (CG reads all of it, LDL^T the lower half),
// with a pattern fixed by the quads and, per quad, the value slots of its 4 x 4 vertex pairs, so
// every round only rewrites values. The columns are split into ranges, one per thread; each range
// walks the quads touching it in quad order and adds only the terms of its own columns, so every
// value gets the serial scatter's terms in the serial order, whatever the number of ranges.
class SystemMatrix {
 public:
  SystemMatrix(int n, const std::vector<Quad>& quads) : quads_(quads) {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<size_t>(n) + 12 * quads.size());
    for (int i = 0; i < n; ++i) t.emplace_back(i, i, 0.0);
    for (const Quad& q : quads)
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          if (r != c) t.emplace_back(q.v[r], q.v[c], 0.0);
    A_.resize(n, n);
    A_.setFromTriplets(t.begin(), t.end());
    A_.makeCompressed();
    diag_.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) diag_[i] = slot(i, i);
    slots_.resize(quads.size());
#pragma omp parallel for schedule(static)
    for (long k = 0; k < static_cast<long>(quads.size()); ++k)
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) slots_[k][4 * r + c] = slot(quads[k].v[r], quads[k].v[c]);
    const int parts = std::max(1, std::min(omp_get_max_threads(), n));
    first_column_.resize(static_cast<size_t>(parts) + 1);
    for (int p = 0; p <= parts; ++p)
      first_column_[p] = static_cast<int>(static_cast<long long>(n) * p / parts);
    touching_.resize(static_cast<size_t>(parts));
    for (size_t k = 0; k < quads.size(); ++k) {
      std::array<int, 4> part{};
      for (int c = 0; c < 4; ++c)
        part[c] = static_cast<int>(std::upper_bound(first_column_.begin(), first_column_.end(),
                                                    quads[k].v[c]) - first_column_.begin()) - 1;
      std::sort(part.begin(), part.end());
      for (int c = 0; c < 4; ++c)
        if (c == 0 || part[c] != part[c - 1]) touching_[part[c]].push_back(static_cast<int>(k));
    }
  }

  const SpMat& assemble(const std::vector<Coef>& coef, double a, double beta) {
    double* val = A_.valuePtr();
    const int parts = static_cast<int>(touching_.size());
#pragma omp parallel for schedule(static, 1)
    for (int p = 0; p < parts; ++p) {
      const int lo = first_column_[p], hi = first_column_[p + 1];
      std::fill(val + A_.outerIndexPtr()[lo], val + A_.outerIndexPtr()[hi], 0.0);
      for (int i = lo; i < hi; ++i) val[diag_[i]] = 1.0;
      for (const int k : touching_[p]) {
        const Coef& c = coef[k];
        for (int j = 0; j < 4; ++j) {
          const int col = quads_[k].v[j];
          if (col < lo || col >= hi) continue;
          for (int r = 0; r < 4; ++r)
            val[slots_[k][4 * r + j]] += a * kR[r] * kR[j] + beta * c[r] * c[j];
        }
      }
    }
    return A_;
  }

 private:
  int slot(int row, int col) const {
    const int* begin = A_.innerIndexPtr() + A_.outerIndexPtr()[col];
    const int* end = A_.innerIndexPtr() + A_.outerIndexPtr()[col + 1];
    return static_cast<int>(std::lower_bound(begin, end, row) - A_.innerIndexPtr());
  }

  const std::vector<Quad>& quads_;
  SpMat A_;  // symmetric, both triangles: slot (row, col) lies in outer index col (row-major
             // for the incomplete Cholesky; the arrays of the column-major matrix)
  std::vector<int> diag_;
  std::vector<std::array<int, 16>> slots_;
  std::vector<int> first_column_;           // column ranges, one per part
  std::vector<std::vector<int>> touching_;  // per part, the quads with a vertex in it, ascending
};

// E_beta(p, delta) of L0Round, for the current operator coefficients.
double penalty_energy(const Vertices& P, const Vertices& P0, const std::vector<Quad>& quads,
                      const std::vector<Coef>& coef, const Vectors& delta, double a, double beta,
                      double lambda, int nonzero) {
  double e = (P - P0).squaredNorm() + lambda * nonzero;
  for (size_t k = 0; k < quads.size(); ++k)
    e += a * apply_r(quads[k], P).squaredNorm() +
         beta *
             (apply(coef[k], quads[k], P) - delta.row(static_cast<Eigen::Index>(k))).squaredNorm();
  return e;
}

double l0_energy(const Vertices& P, const Vertices& P0, const std::vector<Quad>& quads,
                 const std::vector<Coef>& coef, double lambda, double threshold) {
  int count = 0;
  for (size_t k = 0; k < quads.size(); ++k)
    if (apply(coef[k], quads[k], P).squaredNorm() >= threshold) ++count;
  return (P - P0).squaredNorm() + lambda * count;
}

}  // namespace

void L0Options::validate() const {
  check_parameters(*this, method);
  if (!(beta_min < beta_max))
    throw InvalidParameterError("l0: beta-min = " + format_number(beta_min) +
                                " must be below beta-max = " + format_number(beta_max));
  if (count_rounds(beta_min, beta_max, beta_rate) > kMaxRounds)
    throw InvalidParameterError("l0: beta-rate = " + format_number(beta_rate) + " gives more than " +
                                std::to_string(kMaxRounds) + " rounds from beta-min to beta-max");
}

L0Result l0_denoise(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                    const L0Options& options, const ProgressCallback& progress) {
  options.validate();
  check_topology(topo, V, F, "l0_denoise");
  validate_mesh(TriMeshRef{V, F});  // a bad mesh fails here, named
  if (!detail::in_locality_order(V, F))
    return detail::run_reordered(V, F, [&](const Vertices& V2, const Faces& F2, const Topology& t2,
                                         const detail::MeshOrder&) {
      return l0_denoise(V2, F2, t2, options, progress);
    });
  detail::Timer clock;
  L0Result result;
  StageProfile& profile = result.profile;
  result.V = V;
  L0Report* report = &result.report;
  const int n = static_cast<int>(V.rows());
  const double lbar = mean_edge_length(V, F);
  if (n == 0 || !(lbar > 0) || !std::isfinite(lbar)) return result;

  // Work in units of l̄ about the centroid: the method is then exactly scale invariant and the
  // round-off is the same for any placement of the mesh.
  // From the owning copy: a column sum over V's free strides would round differently. The
  // centroid and the system are the referenced vertices': an unreferenced one far away would
  // otherwise move the origin and dominate |b|, and with it the CG's stopping point.
  const bool all_referenced = topo.num_unreferenced_vertices == 0;
  Row3 centre = result.V.colwise().mean();
  if (!all_referenced) {
    Row3 sum = Row3::Zero();
    for (int v = 0; v < n; ++v)
      if (topo.is_referenced(v)) sum += result.V.row(v);
    centre = sum / static_cast<double>(n - topo.num_unreferenced_vertices);
  }
  Vertices P0 = (V.rowwise() - centre) / lbar;
  for (int v = 0; !all_referenced && v < n; ++v)
    if (!topo.is_referenced(v)) P0.row(v).setZero();  // put back unchanged at the end
  const std::vector<Quad> quads = operator_quads(F, topo);
  const double gamma = mean_dihedral_angle(P0, F, quads);
  const double lambda = options.lambda * gamma;
  const int total = count_rounds(options.beta_min, options.beta_max, options.beta_rate);
  const double final_threshold = lambda / options.beta_max;

  std::vector<Coef> coef;
  compute_coefficients(P0, quads, coef);
  report->mean_edge_length = lbar;
  report->mean_dihedral_angle = gamma;
  report->lambda = lambda;
  report->operator_edges = static_cast<int>(quads.size());
  report->initial_l0_energy = l0_energy(P0, P0, quads, coef, lambda, final_threshold);
  if (quads.empty()) return result;

  SystemMatrix system(n, quads);
  // Corner 4 k + r: vertex quads[k].v[r].
  const Lists corners = group_by(n, static_cast<int>(4 * quads.size()), [&](int key) {
    return quads[static_cast<size_t>(key >> 2)].v[static_cast<size_t>(key & 3)];
  });
  detail::SpdSolver solver(
      {options.solver, options.cg_tolerance, options.cg_max_iterations, "l0_denoise position system",
       options.cg_preconditioner});

  const long m = static_cast<long>(quads.size());
  Vertices P = P0;
  Vectors delta(m, 3);
  double beta = options.beta_min;
  double a = options.regularizer * gamma;
  profile.add_seconds("setup", clock.lap());
  // Fewer threads while the cores are contended (same bits: the matrix's column ranges, fixed
  // above, are walked by however many threads run). Built after the matrix, whose ranges
  // follow the thread count.
  detail::ThreadBudget threads;
  for (int round = 0; round < total; ++round, beta *= options.beta_rate, a *= 0.5) {
    if (!options.fixed_operator && round > 0) compute_coefficients(P, quads, coef);
    profile.add_seconds("coefficients", clock.lap());

    // Threshold step: delta minimises beta |Dp - delta|^2 + lambda |delta|_0 edge by edge.
    const double threshold = lambda / beta;
    int nonzero = 0;
#pragma omp parallel for schedule(static) reduction(+ : nonzero)
    for (long k = 0; k < m; ++k) {
      const Row3 d = apply(coef[k], quads[k], P);
      const bool keep = d.squaredNorm() >= threshold;
      delta.row(k) = keep ? d : Row3::Zero();
      nonzero += keep ? 1 : 0;
    }

    // Position step: (I + a R^T R + beta D^T D) p = p* + beta D^T delta, three right-hand sides;
    // each vertex gathers its quads' terms in quad order (the order of a scatter over the quads).
    Vertices rhs(n, 3);
#pragma omp parallel for schedule(static)
    for (int v = 0; v < n; ++v) {
      Row3 b = P0.row(v);
      for (int t = corners.offsets[v]; t < corners.offsets[v + 1]; ++t) {
        const int k = corners.keys[t] >> 2, r = corners.keys[t] & 3;
        if (delta.row(k).isZero()) continue;
        b += beta * coef[k][r] * delta.row(k);
      }
      rhs.row(v) = b;
    }
    profile.add_seconds("threshold", clock.lap());
    Vertices next = P;
    const SpMat& A = system.assemble(coef, a, beta);
    profile.add_seconds("assembly", clock.lap());
    const detail::SpdSolveReport solved = solver.solve(A, rhs, next);
    const int iterations = solved.cg_iterations;
    profile.add_count("cg iterations", iterations);
    profile.add_count("factorisations", solved.factorised ? 1 : 0);
    profile.add_seconds("solve", clock.lap());
    if (!next.allFinite())
      throw InvalidMeshError("l0_denoise: non-finite positions in round " +
                             std::to_string(round + 1));

    const double residual = std::sqrt((next - P).squaredNorm() / n);
    if (options.record_rounds) {
      L0Round r;
      r.beta = beta;
      r.alpha = a;
      r.nonzero = nonzero;
      r.energy_before = penalty_energy(P, P0, quads, coef, delta, a, beta, lambda, nonzero);
      r.energy_after = penalty_energy(next, P0, quads, coef, delta, a, beta, lambda, nonzero);
      std::vector<Coef> coef_next;
      if (!options.fixed_operator) compute_coefficients(next, quads, coef_next);
      r.l0_energy = l0_energy(next, P0, quads, !options.fixed_operator ? coef_next : coef, lambda,
                              final_threshold);
      r.residual = residual;
      r.solver_iterations = iterations;
      report->rounds.push_back(r);
    }
    P = std::move(next);
    result.iterations = round + 1;
    result.residual = residual;
    profile.add_seconds("record", clock.lap());
    if (progress) progress(Progress{"positions", round + 1, total, residual});
    threads.step();
  }
  profile.add_count("thread drops", threads.drops());
  result.V = (P * lbar).rowwise() + centre;
  for (int v = 0; !all_referenced && v < n; ++v)
    if (!topo.is_referenced(v)) result.V.row(v) = V.row(v);
  return result;
}

}  // namespace meshdenoise
