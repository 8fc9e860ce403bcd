#include "normal_system.h"

#include <algorithm>
#include <cmath>

namespace meshdenoise::detail {

template <class Fn>
void NormalSystem::for_each_touching_row(int i, Fn&& f) const {
  for (int r = row_start_[static_cast<size_t>(i)]; r < row_start_[static_cast<size_t>(i) + 1]; ++r)
    if (row_sides_[static_cast<size_t>(r)] != 0) f(r, i, -1);
  const unsigned across = across_[static_cast<size_t>(i)];
  for (int j = 0; j < 3; ++j) {
    const int s = neighbor_(i, j);
    if (s < 0) continue;
    const int js = static_cast<int>(across >> (2 * j) & 3u);
    for (int r = row_start_[static_cast<size_t>(s)]; r < row_start_[static_cast<size_t>(s) + 1]; ++r)
      if (row_sides_[static_cast<size_t>(r)] >> js & 1u) f(r, s, js);
  }
}

NormalSystem::NormalSystem(RegularizerOperator kind, const VerticesRef& V, const FacesRef& F,
                           const Topology& topo)
    : topo_(topo), neighbor_(topo.face_neighbors), side_weight_(Block3::Zero(F.rows(), 3)) {
  const int nf = static_cast<int>(F.rows());
  const auto& nb = neighbor_;
  auto edge_length = [&](int e) {
    return (V.row(topo.edges(e, 0)) - V.row(topo.edges(e, 1))).norm();
  };
  auto bit = [&](int t, int j) { return nb(t, j) >= 0 ? 1u << j : 0u; };

  // Rows, in FaceOperator's order, with their measures.
  std::vector<double> measure;
  row_start_.resize(static_cast<size_t>(nf) + 1);
  switch (kind) {
    case RegularizerOperator::SecondOrder:
      row_sides_.resize(static_cast<size_t>(nf) * 3);
      measure.resize(static_cast<size_t>(nf) * 3);
#pragma omp parallel for schedule(static)
      for (int t = 0; t < nf; ++t) {
        row_start_[static_cast<size_t>(t)] = 3 * t;
        for (int k = 0; k < 3; ++k) {
          row_sides_[static_cast<size_t>(3 * t + k)] =
              static_cast<std::uint8_t>(bit(t, (k + 1) % 3) | bit(t, (k + 2) % 3));
          measure[static_cast<size_t>(3 * t + k)] = 0.5 * edge_length(topo.face_edges(t, k));
        }
      }
      row_start_[static_cast<size_t>(nf)] = 3 * nf;
      break;
    case RegularizerOperator::Gradient:
      for (int t = 0; t < nf; ++t) {
        row_start_[static_cast<size_t>(t)] = static_cast<int>(row_sides_.size());
        for (int k = 0; k < 3; ++k) {
          if (nb(t, k) <= t) continue;  // each interior edge once, at its smaller face
          row_sides_.push_back(static_cast<std::uint8_t>(1u << k));
          measure.push_back(edge_length(topo.face_edges(t, k)));
        }
      }
      row_start_[static_cast<size_t>(nf)] = static_cast<int>(row_sides_.size());
      break;
    case RegularizerOperator::Laplace: {
      const Eigen::VectorXd area = face_areas(V, F);
      measure.assign(area.data(), area.data() + nf);
      row_sides_.resize(static_cast<size_t>(nf));
      for (int t = 0; t < nf; ++t) {
        row_start_[static_cast<size_t>(t)] = t;
        row_sides_[static_cast<size_t>(t)] = static_cast<std::uint8_t>(bit(t, 0) | bit(t, 1) | bit(t, 2));
      }
      row_start_[static_cast<size_t>(nf)] = nf;
      break;
    }
  }
  measure_ = Eigen::Map<const Eigen::VectorXd>(measure.data(), static_cast<Eigen::Index>(measure.size()));

  // The side of each neighbour across which it sees the face (matched by edge, so two faces
  // sharing two edges are told apart).
  across_.assign(static_cast<size_t>(nf), 0);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nf; ++t) {
    unsigned packed = 0;
    for (int j = 0; j < 3; ++j) {
      const int s = nb(t, j);
      if (s < 0) continue;
      int js = 0;
      while (js < 2 && topo.face_edges(s, js) != topo.face_edges(t, j)) ++js;
      packed |= static_cast<unsigned>(js) << (2 * j);
    }
    across_[static_cast<size_t>(t)] = static_cast<std::uint8_t>(packed);
  }

  // Pattern of M: row i holds every face of every row of D touching i, and i itself. The value
  // slots of each touching row's entries (anchor, then its sides) are recorded in visit order.
  // Two passes (count, then fill) so that no per-row container outlives its row.
  auto row_pattern = [&](int i, std::vector<int>& cols) {
    cols.assign(1, i);
    int slots = 0;
    for_each_touching_row(i, [&](int r, int s, int) {
      cols.push_back(s);
      ++slots;
      const unsigned sides = row_sides_[static_cast<size_t>(r)];
      for (int j = 0; j < 3; ++j)
        if (sides >> j & 1u) {
          cols.push_back(nb(s, j));
          ++slots;
        }
    });
    std::sort(cols.begin(), cols.end());
    cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
    return slots;
  };
  std::vector<int> outer(static_cast<size_t>(nf) + 1, 0);
  slot_start_.assign(static_cast<size_t>(nf) + 1, 0);
#pragma omp parallel
  {
    std::vector<int> cols;
#pragma omp for schedule(static)
    for (int i = 0; i < nf; ++i) {
      slot_start_[static_cast<size_t>(i) + 1] = row_pattern(i, cols);
      outer[static_cast<size_t>(i) + 1] = static_cast<int>(cols.size());
    }
  }
  for (int i = 0; i < nf; ++i) {
    outer[static_cast<size_t>(i) + 1] += outer[static_cast<size_t>(i)];
    slot_start_[static_cast<size_t>(i) + 1] += slot_start_[static_cast<size_t>(i)];
  }
  // Rows have at most 13 entries (Laplace; second order 10, gradient 4): slots fit a byte.
  const Eigen::Index nnz = outer.back();
  M_.resize(nf, nf);
  M_.resizeNonZeros(nnz);
  std::copy(outer.begin(), outer.end(), M_.outerIndexPtr());
  slots_.resize(static_cast<size_t>(slot_start_.back()));
  diag_.resize(static_cast<size_t>(nf));
  int* inner = M_.innerIndexPtr();
  std::fill(M_.valuePtr(), M_.valuePtr() + nnz, 0.0);
#pragma omp parallel
  {
    std::vector<int> cols;
#pragma omp for schedule(static)
    for (int i = 0; i < nf; ++i) {
      row_pattern(i, cols);
      std::copy(cols.begin(), cols.end(), inner + outer[static_cast<size_t>(i)]);
      auto local = [&](int col) {
        return static_cast<std::uint8_t>(std::lower_bound(cols.begin(), cols.end(), col) -
                                         cols.begin());
      };
      diag_[static_cast<size_t>(i)] = local(i);
      std::uint8_t* out = slots_.data() + slot_start_[static_cast<size_t>(i)];
      for_each_touching_row(i, [&](int r, int s, int) {
        *out++ = local(s);
        const unsigned sides = row_sides_[static_cast<size_t>(r)];
        for (int j = 0; j < 3; ++j)
          if (sides >> j & 1u) *out++ = local(nb(s, j));
      });
    }
  }
}

void NormalSystem::set_weights(const Block3& N, double sigma) {
  const int nf = static_cast<int>(neighbor_.rows());
  const bool uniform = std::isinf(sigma);
  const double inv = uniform ? 0.0 : 1.0 / (2.0 * sigma * sigma);
  // Each edge once, by its smaller face, written to both sides: the expression of
  // edge_weights(), whose first face is the smaller one.
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nf; ++t) {
    const unsigned across = across_[static_cast<size_t>(t)];
    for (int j = 0; j < 3; ++j) {
      const int s = neighbor_(t, j);
      if (s < 0) {
        side_weight_(t, j) = 0;
        continue;
      }
      if (s < t) continue;
      const double w = uniform ? 1.0 : std::exp(-(N.row(t) - N.row(s)).squaredNorm() * inv);
      side_weight_(t, j) = w;
      side_weight_(s, static_cast<int>(across >> (2 * j) & 3u)) = w;
    }
  }
}

void NormalSystem::set_weights(const Eigen::VectorXd& w) {
  const int nf = static_cast<int>(neighbor_.rows());
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nf; ++t)
    for (int j = 0; j < 3; ++j)
      side_weight_(t, j) = neighbor_(t, j) >= 0 ? w(topo_.face_edges(t, j)) : 0.0;
}

void NormalSystem::assemble(const Eigen::VectorXd& rm, const Eigen::VectorXd& c,
                            const Eigen::VectorXd& c_rhs_scale, const Block3& c_rhs_dir,
                            const Block3& Y, Block3& rhs) {
  const int nf = static_cast<int>(c.size());
  const int* outer = M_.outerIndexPtr();
  double* values = M_.valuePtr();
  rhs.resize(nf, 3);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nf; ++i) {
    double* v = values + outer[i];
    std::fill(v, values + outer[i + 1], 0.0);
    v[diag_[static_cast<size_t>(i)]] = c(i);
    Eigen::RowVector3d b = c_rhs_scale(i) * c_rhs_dir.row(i);
    const std::uint8_t* slot = slots_.data() + slot_start_[static_cast<size_t>(i)];
    for_each_touching_row(i, [&](int r, int s, int role) {
      const unsigned sides = row_sides_[static_cast<size_t>(r)];
      double ws[3] = {0, 0, 0}, sum = 0;
      for (int j = 0; j < 3; ++j)
        if (sides >> j & 1u) {
          ws[j] = side_weight_(s, j);
          sum += ws[j];
        }
      const double di = role < 0 ? -sum : ws[role];  // D(r, i)
      b += di * Y.row(r);
      const double a = rm(r) * di;
      v[*slot++] -= a * sum;
      for (int j = 0; j < 3; ++j)
        if (sides >> j & 1u) v[*slot++] += a * ws[j];
    });
    rhs.row(i) = b;
  }
}

void NormalSystem::apply(const Block3& u, Block3& out) const {
  const int nf = static_cast<int>(row_start_.size()) - 1;
  out.resize(rows(), 3);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nf; ++t)
    for (int r = row_begin(t); r < row_begin(t + 1); ++r) out.row(r) = apply_row(r, t, u);
}

}  // namespace meshdenoise::detail
