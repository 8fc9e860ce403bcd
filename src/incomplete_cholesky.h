// Zero fill-in incomplete Cholesky, A ~ L L^T on A's own pattern (private header): the
// preconditioner of SpdSolver's CG for systems whose pattern stays fixed while the values change
// (ASO's N-step). analyse() fixes the elimination order once; factorise() refreshes the values.
//
// Order: the rows are cut into a fixed number of contiguous parts (a function of the size only);
// a row coupled to a row of another part is an interface row. Interior rows of every part come
// first, part by part in their own order, then all interface rows. Interior rows of different
// parts are then never coupled in L, so the factorisation and both triangular sweeps run over the
// parts in parallel and finish with the interface rows on one thread. Every operation has one
// fixed order, so results depend neither on the number of threads nor on how many columns are
// solved together. (Dropping the couplings between parts instead, block Jacobi, doubled the CG
// iterations on the N-step; the interface-last order lost none against the natural order.)
// Breakdown (a pivot that is not positive, possible since N-step matrices are not M-matrices):
// the factorisation is redone for A + s diag(A), s = 1e-3, doubled until it succeeds.
#pragma once

#include <Eigen/Sparse>
#include <omp.h>

#include <array>
#include <cstdint>
#include <vector>

namespace meshdenoise::detail {

class IncompleteCholesky {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

  /// Fixes the order and L's pattern for A's pattern (both triangles stored, compressed).
  void analyse(const Matrix& A);
  bool analysed() const { return analysed_; }
  /// L's values from A (pattern as at analyse()). Returns the diagonal shift s used (0 mostly).
  double factorise(const Matrix& A);

  /// z = (L L^T)^-1 r for NC interleaved columns (n x NC row-major arrays); returns r . z per
  /// column, summed in the fixed order of the sweeps. Threads over the parts when `parallel`.
  template <int NC>
  std::array<double, NC> solve(const double* r, double* z, bool parallel) const;

  /// Parts of the order (a function of the row count only).
  static int parts_for(Eigen::Index n);

 private:
  template <int NC>
  void forward(const double* r, double* z, int begin, int end) const;
  template <int NC>
  void backward(const double* r, double* z, int begin, int end, double* rz) const;
  template <bool Narrow>
  bool factorise_rows(const Matrix& A, double shift, int begin, int end);
  void analyse_columns(const Matrix& A);
  void analyse_pairs();

  int n_ = 0;
  bool analysed_ = false;
  std::vector<int> perm_;        // position k -> row
  std::vector<int> pos_;         // row -> position
  std::vector<int> part_start_;  // positions of part p's interior rows; the last range: interface
  std::vector<int> outer_;       // per position k: L's off-diagonal entries of row perm_[k]
  std::vector<int> col_;         // their columns (rows of A, earlier in the order), by position
  std::vector<int> from_;        // A's value slot of each off-diagonal entry
  std::vector<int> diag_from_;   // A's value slot of row perm_[k]'s diagonal
  std::vector<float> value_;     // L's off-diagonal values (single precision: a preconditioner
                                 // needs no more, and the sweeps read 4 bytes less per entry)
  std::vector<double> inv_diag_; // 1 / L(k, k), per position
  // L by columns, for the backward sweep's gather: per position k (column_start_), the entries
  // (k', k) with k' > k in descending k', as the row perm_[k'] and the entry's index in col_.
  // Gathering z(k) from them subtracts the terms in the order the row form scatters them.
  std::vector<int> column_start_, column_row_, column_entry_;
  // Per off-diagonal entry (k, j) (pair_start_), the pairs (entry (k, m), entry (j, m)) for each
  // m of both rows with m < j: as offsets into rows k and j (1 byte each) when every row of L has
  // at most 256 entries (pairs_narrow_, as on mesh operators), else as entry indices (pairs_).
  std::vector<int> pair_start_;
  bool narrow_pairs_ = false;
  std::vector<std::uint8_t> pairs_narrow_;
  std::vector<int> pairs_;
};

template <int NC>
void IncompleteCholesky::forward(const double* r, double* z, int begin, int end) const {
  for (int k = begin; k < end; ++k) {
    const int i = perm_[static_cast<size_t>(k)];
    double s[NC];
    for (int c = 0; c < NC; ++c) s[c] = r[NC * i + c];
    for (int e = outer_[static_cast<size_t>(k)]; e < outer_[static_cast<size_t>(k) + 1]; ++e) {
      const double v = static_cast<double>(value_[static_cast<size_t>(e)]);
      const double* zj = z + NC * col_[static_cast<size_t>(e)];
      for (int c = 0; c < NC; ++c) s[c] -= v * zj[c];
    }
    const double d = inv_diag_[static_cast<size_t>(k)];
    for (int c = 0; c < NC; ++c) z[NC * i + c] = s[c] * d;
  }
}

// L^T solve in place: z(k) = (y(k) - sum over k' > k of L(k', k) z(k')) / L(k, k), gathered
// over L's columns, the terms in descending k' (the order in which a sweep over L's rows would
// scatter them, so both forms give the same bits). Adds r . z of the rows begin..end (in
// descending order) to rz.
template <int NC>
void IncompleteCholesky::backward(const double* r, double* z, int begin, int end, double* rz) const {
  for (int k = end - 1; k >= begin; --k) {
    const int i = perm_[static_cast<size_t>(k)];
    double s[NC];
    for (int c = 0; c < NC; ++c) s[c] = z[NC * i + c];
    for (int t = column_start_[static_cast<size_t>(k)]; t < column_start_[static_cast<size_t>(k) + 1];
         ++t) {
      const double v = static_cast<double>(value_[static_cast<size_t>(column_entry_[static_cast<size_t>(t)])]);
      const double* zj = z + NC * column_row_[static_cast<size_t>(t)];
      for (int c = 0; c < NC; ++c) s[c] -= v * zj[c];
    }
    const double d = inv_diag_[static_cast<size_t>(k)];
    for (int c = 0; c < NC; ++c) {
      const double zi = s[c] * d;
      z[NC * i + c] = zi;
      rz[c] += r[NC * i + c] * zi;
    }
  }
}

template <int NC>
std::array<double, NC> IncompleteCholesky::solve(const double* r, double* z, bool parallel) const {
  const int parts = static_cast<int>(part_start_.size()) - 2;  // the last range is the interface
  // Forward: interiors in parallel (L y = r with y in z), then the interface.
#pragma omp parallel for schedule(static) if (parallel)
  for (int p = 0; p < parts; ++p)
    forward<NC>(r, z, part_start_[static_cast<size_t>(p)], part_start_[static_cast<size_t>(p) + 1]);
  forward<NC>(r, z, part_start_[static_cast<size_t>(parts)], n_);
  // Backward: the interface first (every part's rows read it), then the interiors.
  std::vector<double> rz(static_cast<size_t>(parts + 1) * NC, 0.0);
  backward<NC>(r, z, part_start_[static_cast<size_t>(parts)], n_, rz.data() + NC * parts);
#pragma omp parallel for schedule(static) if (parallel)
  for (int p = 0; p < parts; ++p)
    backward<NC>(r, z, part_start_[static_cast<size_t>(p)], part_start_[static_cast<size_t>(p) + 1],
                 rz.data() + NC * p);
  std::array<double, NC> sum{};
  for (int p = 0; p <= parts; ++p)
    for (int c = 0; c < NC; ++c) sum[static_cast<size_t>(c)] += rz[static_cast<size_t>(NC * p + c)];
  return sum;
}

}  // namespace meshdenoise::detail
