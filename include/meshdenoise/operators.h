// Weighted difference operators on face fields (paper sections 3 and 4.3). Each operator maps a
// per-face field (#F) to per-element values (#M): lines, edges or faces, each with a measure.
// Faces are coupled only across manifold-interior edges (Topology::face_neighbors).
#pragma once

#include <Eigen/Sparse>
#include <array>
#include <string_view>
#include <vector>

#include "meshdenoise/enum_names.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise/topology.h"

namespace meshdenoise {

enum class RegularizerOperator {
  /// ASO's anisotropic second-order difference over the 3T midpoint lines (paper eq. 2):
  /// D(u)|l = w(e+)(u(t+) - u(t)) + w(e-)(u(t-) - u(t)), terms dropped at boundary edges.
  /// Line 3t+k of face t joins the midpoints of face_edges(t,k+1) and face_edges(t,k+2);
  /// its measure len(l) is half the length of face_edges(t,k).
  SecondOrder,
  /// First differences across interior edges (model 8; Zhang et al. 2015a):
  /// G(u)|e = w(e)(u(t1) - u(t2)), measure len(e). One row per manifold-interior edge.
  Gradient,
  /// Laplacian coordinates over faces (model 9; after Zheng et al. 2011):
  /// L(u)|t = sum over edge neighbours j of w(e_tj)(u(j) - u(t)), measure area(t).
  Laplace,
};

template <>
struct EnumNames<RegularizerOperator> {
  static constexpr std::array<std::string_view, 3> names{"second-order", "gradient", "laplace"};
};

/// A difference operator with a fixed sparsity pattern whose values depend on edge weights.
/// Row r is  sum over its terms of w(edge) * (u(a) - u(b)).
class FaceOperator {
 public:
  FaceOperator(RegularizerOperator kind, const VerticesRef& V, const FacesRef& F,
               const Topology& topo);

  RegularizerOperator kind() const { return kind_; }
  int rows() const { return static_cast<int>(measure_.size()); }
  int cols() const { return num_faces_; }
  /// #M element measures: len(l), len(e) or area(t).
  const Eigen::VectorXd& measure() const { return measure_; }
  /// Sets the values for edge weights w (#E, one per unique edge; only interior ones are read).
  /// The pattern is identical for every w, including structurally kept zeros. Initially all zero.
  /// InvalidParameterError unless w has #E entries.
  void set_weights(const Eigen::VectorXd& edge_weights);
  /// Rows x #F matrix for the weights last set.
  const Eigen::SparseMatrix<double, Eigen::RowMajor>& matrix() const { return matrix_; }

 private:
  struct Term {
    int row, a, b, edge;  // row += w(edge) * (u(a) - u(b))
  };
  RegularizerOperator kind_;
  int num_faces_ = 0;
  int num_edges_ = 0;  // of the topology: the length set_weights() takes
  std::vector<Term> terms_;
  Eigen::VectorXd measure_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> matrix_;
  std::vector<int> slot_a_, slot_b_;  // position of each term's entries in matrix_.valuePtr()
};

/// Edge weights w(e) = exp(-|n1 - n2|^2 / (2 sigma^2)) from per-face normals (#F x 3) for every
/// manifold-interior edge; 0 for boundary and non-manifold edges. sigma = inf gives all ones.
/// InvalidParameterError unless normals has #F rows and sigma > 0.
Eigen::VectorXd edge_weights(const Topology& topo, const Vectors& normals, double sigma);
/// The same, written into w (resized to #E) to reuse its storage across iterations.
void edge_weights(const Topology& topo, const Vectors& normals, double sigma, Eigen::VectorXd& w);

}  // namespace meshdenoise
