// The N-step system of ASO's ALM loop (aso.cpp), assembled from the edge weights without
// materialising D (private header):
//   M = diag(c) + r D^T diag(m) D,   rhs = c_rhs + D^T Y,
// with D the FaceOperator of the same kind. Rows of D are anchored at faces: row r of face t is
//   D(u)|r = sum over the sides j of r of w(face_edges(t, j)) (u(face_neighbors(t, j)) - u(t)),
// sides without a neighbour left out. Second order: rows 3t+k with sides k+1, k+2 (eq. 2);
// Laplace: row t with every side; gradient: one row per interior edge, at its side k of the
// smaller face t (FaceOperator's row times -1, which D^T L D does not see and which the ALM's
// splitting variable and multiplier absorb). Rows, their order and their measures are
// FaceOperator's, so test_normal_system compares the two.
//
// Row i of M and of rhs are gathered from the rows of D that touch face i (its own rows and the
// rows of its edge neighbours that reach across to it), so assembly is parallel over faces with
// no scatter, and its value slots are fixed at construction: each step rewrites values only.
#pragma once

#include <Eigen/Core>
#include <Eigen/Sparse>
#include <cmath>
#include <cstdint>
#include <vector>

#include "meshdenoise/mesh.h"
#include "meshdenoise/operators.h"
#include "meshdenoise/topology.h"

namespace meshdenoise::detail {

using Block3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

class NormalSystem {
 public:
  NormalSystem(RegularizerOperator kind, const VerticesRef& V, const FacesRef& F,
               const Topology& topo);

  /// Rows of D (#M), their measures (FaceOperator::measure()).
  int rows() const { return static_cast<int>(row_sides_.size()); }
  const Eigen::VectorXd& measure() const { return measure_; }
  /// Rows of face t: row_begin(t) .. row_begin(t + 1).
  int row_begin(int t) const { return row_start_[static_cast<size_t>(t)]; }

  /// Sets the edge weights from unit normals N (#F x 3): w(e) = exp(-|n1 - n2|^2 / (2 sigma^2))
  /// on every manifold-interior edge, 1 for sigma = inf (the values of edge_weights()).
  void set_weights(const Block3& N, double sigma);
  /// Sets the edge weights to w (#E, as from edge_weights()).
  void set_weights(const Eigen::VectorXd& w);

  /// 1 / (2 sigma^2), the weights' exponent factor; 0 for sigma = inf (every weight 1).
  static double weight_inverse(double sigma) {
    return std::isinf(sigma) ? 0.0 : 1.0 / (2.0 * sigma * sigma);
  }
  /// set_weights(N, sigma) split over a pass over the faces that still reads the current
  /// weights (ASO's P-step, which then need not be a pass of its own): stage_weights(t, ...)
  /// for every face t, in any order or in parallel, writes the sides of t without a neighbour
  /// (0) and the edges of t whose other face is larger (inv = weight_inverse(sigma); written to
  /// both sides) into `next` (#F x 3, any values on entry: every entry is
  /// written once); commit_weights(next) then swaps it with the current weights, the values of
  /// set_weights(N, sigma) bit for bit, and leaves the old ones in `next`. The caller lends
  /// `next`, so an array that is dead during the pass (ASO's right-hand side) costs no memory.
  void stage_weights(int t, const Block3& N, double inv, Block3& next) const {
    const unsigned across = across_[static_cast<size_t>(t)];
    for (int j = 0; j < 3; ++j) {
      const int s = neighbor_(t, j);
      if (s == t) next(t, j) = 0;
      if (s <= t) continue;  // no neighbour, or the smaller face's edge
      const double w = inv == 0 ? 1.0 : std::exp(-(N.row(t) - N.row(s)).squaredNorm() * inv);
      next(t, j) = w;
      next(s, static_cast<int>(across >> (2 * j) & 3u)) = w;
    }
  }
  void commit_weights(Block3& next) { side_weight_.swap(next); }

  /// Writes M's values for the weights set last, and rhs = c_rhs + D^T Y, where c_rhs row t is
  /// c_rhs_scale(t) * c_rhs_dir(t) (#F x 3) and Y is #M x 3; m = measure(), c: #F.
  void assemble(double r, const Eigen::VectorXd& c,
                const Eigen::VectorXd& c_rhs_scale, const Block3& c_rhs_dir, const Block3& Y,
                Block3& rhs);
  /// assemble() through the general path for every face; assemble() takes a shorter one, the
  /// same sums in the same order, for the second-order faces whose touching rows reach 10
  /// distinct faces (distinct_faces() of them: all but those with a missing neighbour or a
  /// vertex of valence 3 or 4, where two of those faces coincide). Tests compare the two bit
  /// for bit.
  void assemble_general(double r, const Eigen::VectorXd& c, const Eigen::VectorXd& c_rhs_scale,
                        const Block3& c_rhs_dir, const Block3& Y, Block3& rhs);
  int distinct_faces() const;
  /// M for the last assemble(): both triangles, compressed, the same pattern every time.
  const Eigen::SparseMatrix<double, Eigen::RowMajor>& matrix() const { return M_; }

  /// (D u)|r for row r of face t, with the weights set last.
  Eigen::RowVector3d apply_row(int r, int t, const Block3& u) const {
    const unsigned list = row_sides_[static_cast<size_t>(r)];
    const Eigen::RowVector3d ut = u.row(t);
    Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
    for (int q = 0; q < sides_per_row_; ++q) {
      const int j = static_cast<int>(list >> (2 * q) & 3u);
      s += side_weight_(t, j) * (u.row(neighbor_(t, j)) - ut);  // 0 without a neighbour
    }
    return s;
  }
  /// (D u)|r for every row r of face t, into out[r - row_begin(t)]: apply_row's sums, bit for
  /// bit, with each side's term computed once (second order: a side's term is in two rows).
  void apply_face(int t, const Block3& u, Eigen::RowVector3d* out) const {
    if (!second_order_) {
      for (int r = row_begin(t); r < row_begin(t + 1); ++r) out[r - row_begin(t)] = apply_row(r, t, u);
      return;
    }
    const Eigen::RowVector3d ut = u.row(t);
    Eigen::RowVector3d d[3];
    for (int j = 0; j < 3; ++j) d[j] = side_weight_(t, j) * (u.row(neighbor_(t, j)) - ut);
    // Row 3t+k has sides k+1, k+2 in increasing order (the constructor's row_sides_).
    out[0] = d[1] + d[2];
    out[1] = d[0] + d[2];
    out[2] = d[0] + d[1];
  }
  /// D u for every row (#M x 3).
  void apply(const Block3& u, Block3& out) const;

 private:
  // Calls f(r, s, role) for every row r of D touching face i: r belongs to face s, and role is
  // -1 when s == i is its anchor, else the position in r's side list of the side of s that
  // faces i.
  template <class Fn>
  void for_each_touching_row(int i, Fn&& f) const;
  template <int NS>
  void assemble_face(int i, double r, const Eigen::VectorXd& c, const Eigen::VectorXd& c_rhs_scale,
                     const Block3& c_rhs_dir, const Block3& Y, Block3& rhs);
  void assemble_distinct_face(int i, double r, const Eigen::VectorXd& c,
                              const Eigen::VectorXd& c_rhs_scale, const Block3& c_rhs_dir,
                              const Block3& Y, Block3& rhs);
  void assemble_with(double r, const Eigen::VectorXd& c, const Eigen::VectorXd& c_rhs_scale,
                     const Block3& c_rhs_dir, const Block3& Y, Block3& rhs, bool general);
  template <int NS>
  void assemble_rows(double r, const Eigen::VectorXd& c,
                     const Eigen::VectorXd& c_rhs_scale, const Block3& c_rhs_dir, const Block3& Y,
                     Block3& rhs, bool general);

  const Topology& topo_;
  // topo.face_neighbors with the face itself where there is none: a missing term is then
  // w (u(t) - u(t)) with w = 0, so every row has the same number of sides, present or not.
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> neighbor_;
  Block3 side_weight_;  // #F x 3: w of side j's edge, 0 where there is no neighbour
  int sides_per_row_ = 2;  // second order 2, Laplace 3, gradient 1
  bool second_order_ = false;
  std::vector<int> row_start_;             // #F + 1
  std::vector<std::uint8_t> row_sides_;    // #M: the row's sides, 2 bits each, increasing
  std::vector<std::uint8_t> across_;       // #F: bits 2j..2j+1 = side of the neighbour across j
  std::vector<int> slot_start_;            // #F + 1 into slots_
  std::vector<std::uint8_t> slots_;        // per touching row: anchor, then its sides; in M row
  std::vector<std::uint8_t> diag_;         // #F: position of the diagonal in M's row
  std::vector<std::uint8_t> distinct_;     // #F: 1 where assemble_distinct_face applies
  Eigen::VectorXd measure_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> M_;
};

}  // namespace meshdenoise::detail
