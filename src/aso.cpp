#include "meshdenoise/aso.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "spd_solver.h"
#include "meshdenoise/errors.h"

namespace meshdenoise {
namespace {

using SpRow = Eigen::SparseMatrix<double, Eigen::RowMajor>;
using Block3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Assembles M = diag(c) + D^T diag(m) D into a pattern fixed at construction: the pattern of D
// never changes, so every (row of D, pair of its entries) maps to a fixed slot of M.
class NormalMatrix {
 public:
  explicit NormalMatrix(const SpRow& D) {
    // Row i of M couples the faces that share a row of D with face i; built straight into CSR.
    const int n = static_cast<int>(D.cols());
    const Eigen::SparseMatrix<double> Dc = D;  // column access: the rows of D touching face i
    std::vector<int> outer(n + 1, 0), inner, cols;
    for (int i = 0; i < n; ++i) {
      cols.assign(1, i);
      for (Eigen::SparseMatrix<double>::InnerIterator it(Dc, i); it; ++it)
        for (int p = D.outerIndexPtr()[it.row()]; p < D.outerIndexPtr()[it.row() + 1]; ++p)
          cols.push_back(D.innerIndexPtr()[p]);
      std::sort(cols.begin(), cols.end());
      cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
      inner.insert(inner.end(), cols.begin(), cols.end());
      outer[i + 1] = static_cast<int>(inner.size());
    }
    std::vector<double> ones(inner.size(), 1.0);
    M_ = Eigen::Map<const SpRow>(n, n, static_cast<Eigen::Index>(inner.size()), outer.data(),
                                 inner.data(), ones.data());
    diag_.resize(n);
    for (int i = 0; i < n; ++i) diag_[i] = slot(i, i);
    row_start_.reserve(static_cast<size_t>(D.rows()) + 1);
    row_start_.push_back(0);
    for (int r = 0; r < D.rows(); ++r) {
      for (int p = D.outerIndexPtr()[r]; p < D.outerIndexPtr()[r + 1]; ++p)
        for (int q = D.outerIndexPtr()[r]; q < D.outerIndexPtr()[r + 1]; ++q)
          pairs_.push_back({slot(D.innerIndexPtr()[p], D.innerIndexPtr()[q]), p, q});
      row_start_.push_back(static_cast<int>(pairs_.size()));
    }
  }

  const SpRow& assemble(const SpRow& D, const Eigen::VectorXd& m, const Eigen::VectorXd& c) {
    double* v = M_.valuePtr();
    std::fill(v, v + M_.nonZeros(), 0.0);
    for (int i = 0; i < c.size(); ++i) v[diag_[i]] = c(i);
    const double* d = D.valuePtr();
    for (int r = 0; r < D.rows(); ++r)
      for (int k = row_start_[r]; k < row_start_[r + 1]; ++k)
        v[pairs_[k].slot] += m(r) * d[pairs_[k].p] * d[pairs_[k].q];
    return M_;
  }

 private:
  struct Pair {
    int slot, p, q;
  };
  int slot(int row, int col) const {
    const int* b = M_.innerIndexPtr() + M_.outerIndexPtr()[row];
    const int* e = M_.innerIndexPtr() + M_.outerIndexPtr()[row + 1];
    return static_cast<int>(std::lower_bound(b, e, col) - M_.innerIndexPtr());
  }
  SpRow M_;
  std::vector<int> diag_, row_start_;
  std::vector<Pair> pairs_;
};

void normalize_rows(const Block3& X, Vectors& N) {
  const Eigen::Index n = X.rows();
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < n; ++i) {
    const double len = X.row(i).norm();
    N.row(i) = len > 1e-300 ? Eigen::RowVector3d(X.row(i) / len) : Eigen::RowVector3d::Zero();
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

double alpha_bbox_equivalent(double alpha, const Vertices& V, const Faces& F) {
  return alpha * bounding_box_diagonal(V, F) / mean_edge_length(V, F);
}

NormalFilterResult aso_filter_normals(const Vertices& V, const Faces& F, const Topology& topo,
                                      const AsoOptions& o, const ProgressCallback& progress) {
  o.validate();
  check_topology(topo, V, F, "aso_filter_normals");
  const Eigen::Index nf = F.rows();
  // Unit mean edge length: areas scale by 1/l^2, lengths by 1/l; normals are unchanged.
  const double l = mean_edge_length(V, F);
  if (!(l > 0)) throw InvalidMeshError("ASO: mesh has zero mean edge length");
  const Vertices Vs = V / l;
  const Vectors Nin = face_normals(Vs, F);
  const Eigen::VectorXd area = face_areas(Vs, F);
  const Eigen::VectorXd area_fraction = area / std::max(area.sum(), 1e-300);

  FaceOperator op(o.regularizer, Vs, F, topo);
  const Eigen::VectorXd& m = op.measure();
  const double sigma = !o.isotropic ? o.sigma : std::numeric_limits<double>::infinity();
  Eigen::VectorXd w;
  edge_weights(topo, Nin, sigma, w);
  op.set_weights(w);
  const SpRow* D = &op.matrix();
  NormalMatrix normal_matrix(*D);
  // 1e-6 relative: tighter tolerances changed fandisk-0.3's MSAE in the fifth digit only.
  detail::SpdSolver solver({o.solver, 1e-6, 2000, "ASO N-step"});

  // Tiny diagonal shift keeps M definite for zero-area faces without neighbours.
  const Eigen::VectorXd fidelity =
      (o.alpha * area).array() + 1e-10 * o.alpha * std::max(area.mean(), 1e-300);
  const Block3 fidelity_rhs = Nin.array().colwise() * (o.alpha * area).array();
  const Eigen::VectorXd rm = o.penalty * m;
  const double r = o.penalty, measure_sum = std::max(m.sum(), 1e-300);

  // Work arrays live across iterations (no per-iteration allocation).
  const Eigen::Index rows = op.rows();
  Block3 X = Nin, rhs(nf, 3), P = Block3::Zero(rows, 3), lambda = P, DN = P, Y = P;
  Vectors N = Nin, Nprev = Vectors::Zero(nf, 3);
  NormalFilterResult result;
  for (int k = 1; k <= o.iterations; ++k) {
    // N-step: (alpha A + r D^T L D) N = alpha A Nin + D^T L (r P + lambda), then normalise.
    const SpRow& M = normal_matrix.assemble(*D, rm, fidelity);
#pragma omp parallel for schedule(static)
    for (Eigen::Index i = 0; i < rows; ++i) Y.row(i) = m(i) * (r * P.row(i) + lambda.row(i));
    rhs = fidelity_rhs;
    rhs.noalias() += D->transpose() * Y;
    solver.solve(M, rhs, X);
    normalize_rows(X, N);

    // P-step: shrinkage of W = D N - lambda / r with threshold 1/r; then the multiplier.
    DN.noalias() = *D * N;
    double res2 = 0;
#pragma omp parallel for schedule(static) reduction(+ : res2)
    for (Eigen::Index i = 0; i < rows; ++i) {
      const Eigen::RowVector3d W = DN.row(i) - lambda.row(i) / r;
      const double len = W.norm();
      P.row(i) = len > 1.0 / r ? Eigen::RowVector3d((1.0 - 1.0 / (r * len)) * W)
                               : Eigen::RowVector3d::Zero();
      const Eigen::RowVector3d gap = P.row(i) - DN.row(i);
      lambda.row(i) += r * gap;
      res2 += m(i) * gap.squaredNorm();
    }
    if (!o.fixed_weights && !o.isotropic) {
      edge_weights(topo, N, sigma, w);
      op.set_weights(w);
      D = &op.matrix();
    }

    double change = 0;
#pragma omp parallel for schedule(static) reduction(+ : change)
    for (Eigen::Index t = 0; t < nf; ++t)
      change += area_fraction(t) * (N.row(t) - Nprev.row(t)).squaredNorm();
    result.change = change;
    result.residual = std::sqrt(res2 / measure_sum);
    result.iterations = k;
    if (progress) progress({"normals", k, o.iterations, result.change});
    if (result.change < o.tolerance) break;
    Nprev = N;
  }
  result.normals = std::move(N);
  return result;
}

}  // namespace meshdenoise
