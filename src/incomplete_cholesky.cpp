#include "incomplete_cholesky.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "huge_pages.h"

namespace meshdenoise::detail {

int IncompleteCholesky::parts_for(Eigen::Index n) {
  // 8 parts (balanced on 1, 2, 4 or 8 threads) once each holds a few thousand rows; the
  // interface, swept on one thread, is then a few percent of the rows on mesh-like patterns.
  return n >= 8 * 4096 ? 8 : 1;
}

void IncompleteCholesky::analyse(const Matrix& A) {
  if (!A.isCompressed()) throw std::logic_error("IncompleteCholesky: needs a compressed matrix");
  n_ = static_cast<int>(A.rows());
  const int parts = parts_for(n_);
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  auto part = [&](int i) {
    return static_cast<int>(static_cast<long long>(i) * parts / std::max(n_, 1));
  };
  std::vector<char> interface(static_cast<size_t>(n_), 0);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n_; ++i)
    for (int e = outer[i]; e < outer[i + 1]; ++e)
      if (part(inner[e]) != part(i)) interface[static_cast<size_t>(i)] = 1;
  perm_.clear();
  perm_.reserve(static_cast<size_t>(n_));
  part_start_.assign(static_cast<size_t>(parts) + 2, 0);
  for (int i = 0, p = 0; p <= parts; ++p) {  // rows of part p are contiguous
    part_start_[static_cast<size_t>(p)] = static_cast<int>(perm_.size());
    for (; p < parts && i < n_ && part(i) == p; ++i)
      if (!interface[static_cast<size_t>(i)]) perm_.push_back(i);
  }
  for (int i = 0; i < n_; ++i)
    if (interface[static_cast<size_t>(i)]) perm_.push_back(i);
  part_start_[static_cast<size_t>(parts) + 1] = n_;
  pos_.assign(static_cast<size_t>(n_), 0);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n_; ++k) pos_[static_cast<size_t>(perm_[static_cast<size_t>(k)])] = k;

  // L's rows: the entries of A's row that come earlier in the order, sorted by position.
  outer_.assign(static_cast<size_t>(n_) + 1, 0);
  diag_from_.assign(static_cast<size_t>(n_), -1);
  int no_diagonal = 0;
#pragma omp parallel for schedule(static) reduction(+ : no_diagonal)
  for (int k = 0; k < n_; ++k) {
    const int i = perm_[static_cast<size_t>(k)];
    int count = 0;
    for (int e = outer[i]; e < outer[i + 1]; ++e) {
      if (inner[e] == i) diag_from_[static_cast<size_t>(k)] = e;
      if (pos_[static_cast<size_t>(inner[e])] < k) ++count;
    }
    no_diagonal += diag_from_[static_cast<size_t>(k)] < 0 ? 1 : 0;
    outer_[static_cast<size_t>(k) + 1] = count;
  }
  if (no_diagonal > 0)
    throw std::logic_error("IncompleteCholesky: the pattern needs every diagonal entry");
  for (int k = 0; k < n_; ++k) outer_[static_cast<size_t>(k) + 1] += outer_[static_cast<size_t>(k)];
  resize_with_huge_pages(col_, static_cast<size_t>(outer_.back()));
  resize_with_huge_pages(from_, col_.size());
  resize_with_huge_pages(value_, col_.size());
  inv_diag_.assign(static_cast<size_t>(n_), 1.0);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n_; ++k) {
    const int i = perm_[static_cast<size_t>(k)];
    int out = outer_[static_cast<size_t>(k)];
    for (int e = outer[i]; e < outer[i + 1]; ++e)
      if (pos_[static_cast<size_t>(inner[e])] < k) {
        col_[static_cast<size_t>(out)] = inner[e];
        from_[static_cast<size_t>(out)] = e;
        ++out;
      }
    const int b = outer_[static_cast<size_t>(k)];
    for (int x = b + 1; x < out; ++x)  // insertion sort by position (rows are short)
      for (int y = x; y > b && pos_[static_cast<size_t>(col_[static_cast<size_t>(y - 1)])] >
                                   pos_[static_cast<size_t>(col_[static_cast<size_t>(y)])];
           --y) {
        std::swap(col_[static_cast<size_t>(y - 1)], col_[static_cast<size_t>(y)]);
        std::swap(from_[static_cast<size_t>(y - 1)], from_[static_cast<size_t>(y)]);
      }
  }
  analyse_columns(A);
  analyse_pairs();
  analysed_ = true;
}

void IncompleteCholesky::analyse_columns(const Matrix& A) {
  // Column k's entries (k', k) are the entries of A's row perm_[k] later in the order (A's
  // pattern is symmetric), each found in L's row k' by its column.
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  column_start_.assign(static_cast<size_t>(n_) + 1, 0);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n_; ++k) {
    const int i = perm_[static_cast<size_t>(k)];
    int count = 0;
    for (int e = outer[i]; e < outer[i + 1]; ++e)
      if (pos_[static_cast<size_t>(inner[e])] > k) ++count;
    column_start_[static_cast<size_t>(k) + 1] = count;
  }
  for (int k = 0; k < n_; ++k)
    column_start_[static_cast<size_t>(k) + 1] += column_start_[static_cast<size_t>(k)];
  if (static_cast<size_t>(column_start_.back()) != col_.size())
    throw std::logic_error("IncompleteCholesky: the pattern must be symmetric");
  resize_with_huge_pages(column_row_, col_.size());
  resize_with_huge_pages(column_entry_, col_.size());
  int missing = 0;
#pragma omp parallel for schedule(static) reduction(+ : missing)
  for (int k = 0; k < n_; ++k) {
    const int i = perm_[static_cast<size_t>(k)];
    const int b = column_start_[static_cast<size_t>(k)];
    int out = b;
    for (int e = outer[i]; e < outer[i + 1]; ++e) {
      const int row = inner[e], kr = pos_[static_cast<size_t>(row)];
      if (kr <= k) continue;
      int entry = -1;
      for (int f = outer_[static_cast<size_t>(kr)]; f < outer_[static_cast<size_t>(kr) + 1]; ++f)
        if (col_[static_cast<size_t>(f)] == i) entry = f;
      missing += entry < 0 ? 1 : 0;
      column_row_[static_cast<size_t>(out)] = row;
      column_entry_[static_cast<size_t>(out)] = entry;
      ++out;
    }
    for (int x = b + 1; x < out; ++x)  // insertion sort by descending position (columns are short)
      for (int y = x; y > b && pos_[static_cast<size_t>(column_row_[static_cast<size_t>(y - 1)])] <
                                   pos_[static_cast<size_t>(column_row_[static_cast<size_t>(y)])];
           --y) {
        std::swap(column_row_[static_cast<size_t>(y - 1)], column_row_[static_cast<size_t>(y)]);
        std::swap(column_entry_[static_cast<size_t>(y - 1)], column_entry_[static_cast<size_t>(y)]);
      }
  }
  if (missing > 0) throw std::logic_error("IncompleteCholesky: the pattern must be symmetric");
}

void IncompleteCholesky::analyse_pairs() {
  // The pairs (entry of row k, entry of row j) of every entry (k, j): columns that both rows have.
  // Counted, then written, row by row in parallel; mark holds, per row of A, its entry in the
  // current row k (-1 when none), one array per thread. Each entry's pairs keep one order.
  int longest = 0;
  for (int k = 0; k < n_; ++k)
    longest = std::max(longest, outer_[static_cast<size_t>(k) + 1] - outer_[static_cast<size_t>(k)]);
  narrow_pairs_ = longest <= 256;
  auto for_pairs = [&](int k, std::vector<int>& mark, auto&& emit) {
    const int eb = outer_[static_cast<size_t>(k)], ee = outer_[static_cast<size_t>(k) + 1];
    for (int e = eb; e < ee; ++e) mark[static_cast<size_t>(col_[static_cast<size_t>(e)])] = e;
    for (int e = eb; e < ee; ++e) {
      const int kj = pos_[static_cast<size_t>(col_[static_cast<size_t>(e)])];
      for (int f = outer_[static_cast<size_t>(kj)]; f < outer_[static_cast<size_t>(kj) + 1]; ++f) {
        const int m = mark[static_cast<size_t>(col_[static_cast<size_t>(f)])];
        if (m >= 0) emit(e, m, f, outer_[static_cast<size_t>(kj)]);
      }
    }
    for (int e = eb; e < ee; ++e) mark[static_cast<size_t>(col_[static_cast<size_t>(e)])] = -1;
  };
  pair_start_.assign(col_.size() + 1, 0);
#pragma omp parallel
  {
    std::vector<int> mark(static_cast<size_t>(n_), -1);
#pragma omp for schedule(static)
    for (int k = 0; k < n_; ++k)
      for_pairs(k, mark, [&](int e, int, int, int) { ++pair_start_[static_cast<size_t>(e) + 1]; });
  }
  for (size_t e = 0; e < col_.size(); ++e) pair_start_[e + 1] += pair_start_[e];
  const size_t slots = 2 * static_cast<size_t>(pair_start_.back());
  pairs_.clear();
  pairs_narrow_.clear();
  if (narrow_pairs_)
    resize_with_huge_pages(pairs_narrow_, slots);
  else
    resize_with_huge_pages(pairs_, slots);
#pragma omp parallel
  {
    std::vector<int> mark(static_cast<size_t>(n_), -1);
    std::vector<int> next;  // the write position of each entry of row k
#pragma omp for schedule(static)
    for (int k = 0; k < n_; ++k) {
      const int eb = outer_[static_cast<size_t>(k)], ee = outer_[static_cast<size_t>(k) + 1];
      next.assign(pair_start_.begin() + eb, pair_start_.begin() + ee);
      // fb: the first entry of row j, the row of entry f.
      for_pairs(k, mark, [&](int e, int m, int f, int fb) {
        const size_t t = static_cast<size_t>(next[static_cast<size_t>(e - eb)]++);
        if (narrow_pairs_) {
          pairs_narrow_[2 * t] = static_cast<std::uint8_t>(m - eb);
          pairs_narrow_[2 * t + 1] = static_cast<std::uint8_t>(f - fb);
        } else {
          pairs_[2 * t] = m;
          pairs_[2 * t + 1] = f;
        }
      });
    }
  }
}

// Up-looking: L(k, j) = (A(k, j) - sum_m L(k, m) L(j, m)) / L(j, j) over the entries m of row j
// that row k also has (they come before j, so they are done), then the pivot; the pairs of
// entries are listed at analyse(), so a refresh is one pass of multiply-adds.
template <bool Narrow>
bool IncompleteCholesky::factorise_rows(const Matrix& A, double shift, int begin, int end) {
  const double* a = A.valuePtr();
  for (int k = begin; k < end; ++k) {
    double square = 0;
    const int eb = outer_[static_cast<size_t>(k)];
    for (int e = eb; e < outer_[static_cast<size_t>(k) + 1]; ++e) {
      const int kj = pos_[static_cast<size_t>(col_[static_cast<size_t>(e)])];
      const int fb = outer_[static_cast<size_t>(kj)];
      double s = a[from_[static_cast<size_t>(e)]];
      for (int t = pair_start_[static_cast<size_t>(e)]; t < pair_start_[static_cast<size_t>(e) + 1]; ++t) {
        const size_t m = Narrow ? static_cast<size_t>(eb + pairs_narrow_[2 * static_cast<size_t>(t)])
                                : static_cast<size_t>(pairs_[2 * static_cast<size_t>(t)]);
        const size_t f = Narrow ? static_cast<size_t>(fb + pairs_narrow_[2 * static_cast<size_t>(t) + 1])
                                : static_cast<size_t>(pairs_[2 * static_cast<size_t>(t) + 1]);
        s -= static_cast<double>(value_[m]) * static_cast<double>(value_[f]);
      }
      const float v = static_cast<float>(s * inv_diag_[static_cast<size_t>(kj)]);
      value_[static_cast<size_t>(e)] = v;
      square += static_cast<double>(v) * static_cast<double>(v);
    }
    const double akk = a[diag_from_[static_cast<size_t>(k)]] * (1.0 + shift);
    const double pivot = akk - square;
    if (!(pivot > 1e-12 * akk)) return false;  // also catches NaN and akk <= 0
    inv_diag_[static_cast<size_t>(k)] = 1.0 / std::sqrt(pivot);
  }
  return true;
}

double IncompleteCholesky::factorise(const Matrix& A) {
  const int parts = static_cast<int>(part_start_.size()) - 2;
  double shift = 0;
  auto rows = [&](int begin, int end) {
    return narrow_pairs_ ? factorise_rows<true>(A, shift, begin, end)
                         : factorise_rows<false>(A, shift, begin, end);
  };
  for (int attempt = 0; attempt < 40; ++attempt) {
    int failed = 0;
#pragma omp parallel for schedule(static) reduction(+ : failed)
    for (int p = 0; p < parts; ++p)
      failed += rows(part_start_[static_cast<size_t>(p)], part_start_[static_cast<size_t>(p) + 1])
                    ? 0 : 1;
    if (failed == 0 && rows(part_start_[static_cast<size_t>(parts)], n_)) return shift;
    shift = shift == 0 ? 1e-3 : 2 * shift;
  }
  // Not positive even with a shift of 1e9 diag(A): no factor; the preconditioner is then the
  // diagonal (Jacobi), and CG's own failure, if any, leads to the Cholesky fallback.
  std::fill(value_.begin(), value_.end(), 0.0f);
  const double* a = A.valuePtr();
  for (int k = 0; k < n_; ++k) {
    const double d = a[diag_from_[static_cast<size_t>(k)]];
    inv_diag_[static_cast<size_t>(k)] = d > 0 ? 1.0 / std::sqrt(d) : 1.0;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace meshdenoise::detail
