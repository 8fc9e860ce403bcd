// CHOLMOD's simplicial LDL^T solve of A X = B spread over the threads by subtrees of the
// elimination tree (private header), for CholmodFactor.
//
// Why: the vertex update solves 30 times with one factor of ~30M entries at 1.1M faces, and
// each solve streams the factor from memory twice (forward, backward), on one thread in
// cholmod_solve. Splitting B's columns over threads gains little: every thread streams the
// whole factor, which costs nearly as much for one column as for three (556K rows, idle: 81-86
// ms for one column, 113-117 for three, 96-98 for 2 + 1 on two threads). Subtrees of the
// elimination tree are independent in both triangular solves, so each thread streams its own
// part: 68 ms on two.
//
// Same bits as cholmod_solve(CHOLMOD_A): per column, every operation of CHOLMOD's kernels for 1
// to 3 right-hand sides (t_cholmod_lsolve.c, t_cholmod_ltsolve.c of SuiteSparse 5) in the same
// order, including their grouping of chains of up to 3 columns whose patterns nest ("dynamic
// supernodes"), which changes how the products are summed. The only operations whose order the
// threads could change are the forward solve's updates of the rows above the subtrees (the
// "top", rows E..n-1): the first part applies them as it goes, every other part's are held
// back and applied afterwards, part by part in column order, which is the serial order.
#pragma once

#include <vector>

namespace meshdenoise::detail {

/// A simplicial LDL^T factor of P A P^T as CHOLMOD stores it (cholmod_factor, is_ll = 0, not
/// supernodal, its columns' rows ascending with the diagonal D(j) first): column j holds nz[j]
/// entries from p[j], rows i, values x; row k of P A P^T is row perm[k] of A.
struct LdlFactorView {
  int n = 0;
  const int* p = nullptr;
  const int* i = nullptr;
  const double* x = nullptr;
  const int* nz = nullptr;
  const int* perm = nullptr;
};

class SubtreeLdlSolve {
 public:
  /// Splits the columns of L for `parts` threads (depends on L's pattern only). parts() may be
  /// smaller than asked (all parts share one top, so on a nested-dissection ordering more than
  /// two rarely fit), 1 when the tree has no split worth a thread.
  SubtreeLdlSolve(const LdlFactorView& L, int parts);

  int parts() const { return static_cast<int>(cuts_.size()) - 1; }

  /// X = A^-1 B on parts() threads, bit for bit cholmod_solve(CHOLMOD_A, L, B). B n x nc
  /// column-major (leading dimension n), X n x nc row-major, 1 <= nc <= 3; L the factor
  /// planned for (the same pattern).
  void solve(const LdlFactorView& L, const double* B, int nc, double* X) const;

 private:
  template <int NC>
  void solve_columns(const LdlFactorView& L, const double* B, double* X) const;

  // Column groups of CHOLMOD's loops: forward_[k] .. forward_[k + 1] - 1 is one group of the
  // forward solve (ascending), backward_[k] - 1 down to backward_[k + 1] one of the backward
  // solve (descending).
  std::vector<int> forward_, backward_;
  // Part t owns columns cuts_[t] .. cuts_[t + 1] - 1; the top, cuts_.back() .. n - 1, is solved
  // on one thread. The parts' columns have no row in another part.
  std::vector<int> cuts_;
  // Per column below the top: the first entry whose row is in the top.
  std::vector<int> tail_;
  // Group boundaries of each pass where each part (and the top) starts.
  std::vector<int> forward_first_, backward_first_;
  mutable std::vector<double> y_;  // P B, n x nc row-major, solved in place
};

}  // namespace meshdenoise::detail
