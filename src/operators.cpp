#include "meshdenoise/operators.h"

#include "meshdenoise/errors.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace meshdenoise {

FaceOperator::FaceOperator(RegularizerOperator kind, const VerticesRef& V, const FacesRef& F,
                           const Topology& topo)
    : kind_(kind), num_faces_(static_cast<int>(F.rows())), num_edges_(topo.num_edges()) {
  check_topology(topo, V, F, "FaceOperator");
  check_face_indices(F, V.rows());
  const int nf = num_faces_;
  auto edge_length = [&](int e) { return (V.row(topo.edges(e, 0)) - V.row(topo.edges(e, 1))).norm(); };
  std::vector<double> measure;
  switch (kind) {
    case RegularizerOperator::SecondOrder:
      measure.resize(static_cast<size_t>(nf) * 3);
      for (int t = 0; t < nf; ++t)
        for (int k = 0; k < 3; ++k) {
          const int row = 3 * t + k;
          measure[row] = 0.5 * edge_length(topo.face_edges(t, k));
          for (int side : {(k + 1) % 3, (k + 2) % 3}) {
            const int other = topo.face_neighbors(t, side);
            if (other >= 0) terms_.push_back({row, other, t, topo.face_edges(t, side)});
          }
        }
      break;
    case RegularizerOperator::Gradient:
      for (int t = 0; t < nf; ++t)
        for (int k = 0; k < 3; ++k) {
          const int other = topo.face_neighbors(t, k);
          if (other <= t) continue;  // each interior edge once
          const int row = static_cast<int>(measure.size());
          measure.push_back(edge_length(topo.face_edges(t, k)));
          terms_.push_back({row, t, other, topo.face_edges(t, k)});
        }
      break;
    case RegularizerOperator::Laplace: {
      const Eigen::VectorXd area = face_areas(V, F);
      measure.assign(area.data(), area.data() + nf);
      for (int t = 0; t < nf; ++t)
        for (int k = 0; k < 3; ++k) {
          const int other = topo.face_neighbors(t, k);
          if (other >= 0) terms_.push_back({t, other, t, topo.face_edges(t, k)});
        }
      break;
    }
  }
  measure_ = Eigen::Map<const Eigen::VectorXd>(measure.data(), static_cast<Eigen::Index>(measure.size()));

  // Fixed pattern: both entries of every term, kept even when a weight is zero.
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(terms_.size() * 2);
  for (const Term& t : terms_) {
    trip.emplace_back(t.row, t.a, 1.0);
    trip.emplace_back(t.row, t.b, 1.0);
  }
  matrix_.resize(rows(), nf);
  matrix_.setFromTriplets(trip.begin(), trip.end());
  matrix_.makeCompressed();
  auto slot = [&](int row, int col) {
    const int* begin = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[row];
    const int* end = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[row + 1];
    return static_cast<int>(std::lower_bound(begin, end, col) - matrix_.innerIndexPtr());
  };
  slot_a_.reserve(terms_.size());
  slot_b_.reserve(terms_.size());
  for (const Term& t : terms_) {
    slot_a_.push_back(slot(t.row, t.a));
    slot_b_.push_back(slot(t.row, t.b));
  }
}

void FaceOperator::set_weights(const Eigen::VectorXd& edge_weights) {
  if (edge_weights.size() != num_edges_)
    throw InvalidParameterError("FaceOperator::set_weights: " + std::to_string(edge_weights.size()) +
                                " weights for " + std::to_string(num_edges_) + " edges");
  double* values = matrix_.valuePtr();
  std::fill(values, values + matrix_.nonZeros(), 0.0);
  for (size_t i = 0; i < terms_.size(); ++i) {
    const double w = edge_weights(terms_[i].edge);
    values[slot_a_[i]] += w;
    values[slot_b_[i]] -= w;
  }
}

Eigen::VectorXd edge_weights(const Topology& topo, const Vectors& normals, double sigma) {
  Eigen::VectorXd w;
  edge_weights(topo, normals, sigma, w);
  return w;
}

void edge_weights(const Topology& topo, const Vectors& normals, double sigma, Eigen::VectorXd& w) {
  if (normals.rows() != topo.num_faces)
    throw InvalidParameterError("edge_weights: " + std::to_string(normals.rows()) +
                                " normals for " + std::to_string(topo.num_faces) + " faces");
  if (!(sigma > 0)) throw InvalidParameterError("edge_weights: sigma must be > 0 (inf: uniform)");
  const int ne = topo.num_edges();
  w.setZero(ne);
  const bool uniform = std::isinf(sigma);
  const double inv = uniform ? 0.0 : 1.0 / (2.0 * sigma * sigma);
#pragma omp parallel for schedule(static)
  for (int e = 0; e < ne; ++e) {
    if (topo.edge_valence(e) != 2) continue;
    const int f1 = topo.edge_faces[topo.edge_face_offsets[e]];
    const int f2 = topo.edge_faces[topo.edge_face_offsets[e] + 1];
    w(e) = uniform ? 1.0 : std::exp(-(normals.row(f1) - normals.row(f2)).squaredNorm() * inv);
  }
}

}  // namespace meshdenoise
