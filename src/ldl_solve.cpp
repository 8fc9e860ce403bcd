#include "ldl_solve.h"

#include <omp.h>

#include <algorithm>
#include <functional>
#include <queue>
#include <stdexcept>

// The kernels below must round as CHOLMOD's do: no fused multiply-adds (CMakeLists.txt sets
// -ffp-contract=off for this file).

namespace meshdenoise::detail {
namespace {

// Which entries of a forward group's columns a pass applies: all of them, those above the
// column's tail (rows below the top), or only the tail (rows in the top, held back).
enum class Entries { All, Head, Tail };

// One group of CHOLMOD's forward solve L Y = Y (unit diagonal), columns j .. j + s - 1, with
// its arithmetic: the group's own rows first, then every row below updated by the sum of the
// group's products. `tail` is the group's first column's first entry in the top.
template <int NC>
void forward_group(const LdlFactorView& L, double* Y, int j, int s, Entries which, int tail) {
  const int* Li = L.i;
  const double* Lx = L.x;
  const int p0 = L.p[j], end0 = p0 + L.nz[j];
  const int begin = which == Entries::Tail ? tail : p0 + s;
  const int end = which == Entries::Head ? tail : end0;
  double* yj = Y + static_cast<long>(NC) * j;
  if (s == 1) {
    double y0[NC];
    for (int c = 0; c < NC; ++c) y0[c] = yj[c];
    for (int a = begin; a < end; ++a) {
      double* yr = Y + static_cast<long>(NC) * Li[a];
      const double l0 = Lx[a];
      for (int c = 0; c < NC; ++c) yr[c] -= l0 * y0[c];
    }
  } else if (s == 2) {
    const int q0 = L.p[j + 1];
    double y0[NC], y1[NC];
    for (int c = 0; c < NC; ++c) {
      y0[c] = yj[c];
      if (which == Entries::Tail) {
        y1[c] = yj[NC + c];
      } else {
        y1[c] = yj[NC + c] - Lx[p0 + 1] * y0[c];
        yj[NC + c] = y1[c];
      }
    }
    // Column j's entry a and column j + 1's entry q0 + 1 + (a - p0 - 2) share a row.
    for (int a = begin, b = q0 + 1 + (begin - p0 - 2); a < end; ++a, ++b) {
      double* yr = Y + static_cast<long>(NC) * Li[a];
      const double l0 = Lx[a], l1 = Lx[b];
      for (int c = 0; c < NC; ++c) yr[c] -= l0 * y0[c] + l1 * y1[c];
    }
  } else {
    const int q0 = L.p[j + 1], r0 = L.p[j + 2];
    double y0[NC], y1[NC], y2[NC];
    for (int c = 0; c < NC; ++c) {
      y0[c] = yj[c];
      if (which == Entries::Tail) {
        y1[c] = yj[NC + c];
        y2[c] = yj[2 * NC + c];
      } else {
        y1[c] = yj[NC + c] - Lx[p0 + 1] * y0[c];
        y2[c] = yj[2 * NC + c] - Lx[p0 + 2] * y0[c] - Lx[q0 + 1] * y1[c];
        yj[NC + c] = y1[c];
        yj[2 * NC + c] = y2[c];
      }
    }
    const int offset = begin - p0 - 3;
    for (int a = begin, b = q0 + 2 + offset, g = r0 + 1 + offset; a < end; ++a, ++b, ++g) {
      double* yr = Y + static_cast<long>(NC) * Li[a];
      const double l0 = Lx[a], l1 = Lx[b], l2 = Lx[g];
      for (int c = 0; c < NC; ++c) yr[c] -= l0 * y0[c] + l1 * y1[c] + l2 * y2[c];
    }
  }
}

// One group of CHOLMOD's backward solve D L^T Y = Y, columns j down to j - s + 1: each column
// gathers from the rows below it, then the group's own coupling.
template <int NC>
void backward_group(const LdlFactorView& L, double* Y, int j, int s) {
  const int* Li = L.i;
  const double* Lx = L.x;
  const int p0 = L.p[j], end = p0 + L.nz[j];
  double* yj = Y + static_cast<long>(NC) * j;
  if (s == 1) {
    const double d = Lx[p0];
    double y0[NC];
    for (int c = 0; c < NC; ++c) y0[c] = yj[c] / d;
    for (int a = p0 + 1; a < end; ++a) {
      const double* yr = Y + static_cast<long>(NC) * Li[a];
      const double l0 = Lx[a];
      for (int c = 0; c < NC; ++c) y0[c] -= l0 * yr[c];
    }
    for (int c = 0; c < NC; ++c) yj[c] = y0[c];
  } else if (s == 2) {
    const int q0 = L.p[j - 1];
    const double d0 = Lx[p0], d1 = Lx[q0], t = Lx[q0 + 1];
    double y0[NC], y1[NC];
    for (int c = 0; c < NC; ++c) {
      y0[c] = yj[c] / d0;
      y1[c] = yj[c - NC] / d1;
    }
    for (int a = p0 + 1, b = q0 + 2; a < end; ++a, ++b) {
      const double* yr = Y + static_cast<long>(NC) * Li[a];
      const double l0 = Lx[a], l1 = Lx[b];
      for (int c = 0; c < NC; ++c) {
        y0[c] -= l0 * yr[c];
        y1[c] -= l1 * yr[c];
      }
    }
    for (int c = 0; c < NC; ++c) {
      y1[c] -= t * y0[c];
      yj[c] = y0[c];
      yj[c - NC] = y1[c];
    }
  } else {
    const int q0 = L.p[j - 1], r0 = L.p[j - 2];
    const double d0 = Lx[p0], d1 = Lx[q0], d2 = Lx[r0];
    const double t0 = Lx[q0 + 1], t1 = Lx[r0 + 1], t2 = Lx[r0 + 2];
    double y0[NC], y1[NC], y2[NC];
    for (int c = 0; c < NC; ++c) {
      y0[c] = yj[c] / d0;
      y1[c] = yj[c - NC] / d1;
      y2[c] = yj[c - 2 * NC] / d2;
    }
    for (int a = p0 + 1, b = q0 + 2, g = r0 + 3; a < end; ++a, ++b, ++g) {
      const double* yr = Y + static_cast<long>(NC) * Li[a];
      const double l0 = Lx[a], l1 = Lx[b], l2 = Lx[g];
      for (int c = 0; c < NC; ++c) {
        y0[c] -= l0 * yr[c];
        y1[c] -= l1 * yr[c];
        y2[c] -= l2 * yr[c];
      }
    }
    for (int c = 0; c < NC; ++c) {
      y1[c] -= t0 * y0[c];
      y2[c] -= t2 * y0[c] + t1 * y1[c];
      yj[c] = y0[c];
      yj[c - NC] = y1[c];
      yj[c - 2 * NC] = y2[c];
    }
  }
}

}  // namespace

SubtreeLdlSolve::SubtreeLdlSolve(const LdlFactorView& L, int parts) {
  const int n = L.n;
  const int* p = L.p;
  const int* Li = L.i;
  const int* nz = L.nz;
  // CHOLMOD's grouping of columns into chains, as its loops find them.
  forward_.push_back(0);
  for (int j = 0; j < n;) {
    const int lnz = nz[j], pj = p[j];
    int s = 3;
    if (lnz < 4 || lnz != nz[j + 1] + 1 || Li[pj + 1] != j + 1) s = 1;
    else if (lnz != nz[j + 2] + 2 || Li[pj + 2] != j + 2) s = 2;
    j += s;
    forward_.push_back(j);
  }
  backward_.push_back(n);
  for (int j = n - 1; j >= 0;) {
    const int lnz = nz[j];
    int s = 3;
    if (j < 4 || lnz != nz[j - 1] - 1 || Li[p[j - 1] + 1] != j) s = 1;
    else if (lnz != nz[j - 2] - 2 || Li[p[j - 2] + 2] != j) s = 2;
    j -= s;
    backward_.push_back(j + 1);
  }
  cuts_ = {0, n};
  tail_.clear();
  if (parts < 2 || n < 8) return;

  // A column position b can end a part only where neither pass has a group across it.
  std::vector<char> boundary(static_cast<size_t>(n) + 1, 0);
  for (int b : forward_) boundary[static_cast<size_t>(b)] |= 1;
  for (int b : backward_) boundary[static_cast<size_t>(b)] |= 2;
  std::vector<int> below(static_cast<size_t>(n) + 1);  // largest boundary <= b of both passes
  for (int b = 0, last = 0; b <= n; ++b) {
    if (boundary[static_cast<size_t>(b)] == 3) last = b;
    below[static_cast<size_t>(b)] = last;
  }
  // In the elimination tree (parent: the first row below the diagonal) a column's rows are its
  // ancestors, numbered above it; so parts [0, e) and [e, E) share no row if no column below e
  // has its parent in [e, E). top(e) is the largest such E: the least parent >= e of a column
  // below e (n if none).
  auto parent = [&](int j) { return nz[j] > 1 ? Li[p[j] + 1] : n; };
  std::vector<double> work(static_cast<size_t>(n) + 1, 0.0);  // entries of columns below b
  for (int j = 0; j < n; ++j) work[static_cast<size_t>(j) + 1] = work[static_cast<size_t>(j)] + nz[j];
  const double total = work[static_cast<size_t>(n)];
  std::priority_queue<int, std::vector<int>, std::greater<int>> parents;
  double best = total;
  int best_top = n;
  for (int e = 1; e < n; ++e) {
    parents.push(parent(e - 1));
    while (parents.top() < e) parents.pop();
    if (boundary[static_cast<size_t>(e)] != 3) continue;
    const int top = below[static_cast<size_t>(parents.top())];
    if (top <= e) continue;
    // Two parts side by side, then the top alone.
    const double t = std::max(work[static_cast<size_t>(e)],
                              work[static_cast<size_t>(top)] - work[static_cast<size_t>(e)]) +
                     (total - work[static_cast<size_t>(top)]);
    if (t < best) {
      best = t;
      best_top = top;
    }
  }
  if (best > 0.9 * total) return;  // no split worth a thread

  // Every valid cut below that top, then the ones nearest to equal shares of the work.
  const int top = best_top;
  std::vector<int> valid;
  int highest = -1;  // the highest parent below the top of the columns passed so far
  for (int e = 1; e < top; ++e) {
    const int up = parent(e - 1);
    if (up < top) highest = std::max(highest, up);
    if (highest < e && boundary[static_cast<size_t>(e)] == 3) valid.push_back(e);
  }
  cuts_ = {0};
  for (int t = 1; t < parts; ++t) {
    const double share = work[static_cast<size_t>(top)] * t / parts;
    auto it = std::lower_bound(valid.begin(), valid.end(), share,
                               [&](int e, double w) { return work[static_cast<size_t>(e)] < w; });
    int e = -1;
    if (it != valid.end()) e = *it;
    if (it != valid.begin()) {
      const int before = *(it - 1);
      if (e < 0 || share - work[static_cast<size_t>(before)] < work[static_cast<size_t>(e)] - share)
        e = before;
    }
    if (e > cuts_.back()) cuts_.push_back(e);
  }
  cuts_.push_back(top);
  if (cuts_.size() < 3) {
    cuts_ = {0, n};
    return;
  }
  tail_.resize(static_cast<size_t>(top));
  for (int j = 0; j < top; ++j)
    tail_[static_cast<size_t>(j)] =
        static_cast<int>(std::lower_bound(Li + p[j], Li + p[j] + nz[j], top) - Li);
  for (int c : cuts_) {
    forward_first_.push_back(
        static_cast<int>(std::lower_bound(forward_.begin(), forward_.end(), c) - forward_.begin()));
    backward_first_.push_back(static_cast<int>(
        std::lower_bound(backward_.begin(), backward_.end(), c, std::greater<int>()) -
        backward_.begin()));
  }
}

void SubtreeLdlSolve::solve(const LdlFactorView& L, const double* B, int nc, double* X) const {
  if (nc == 1) solve_columns<1>(L, B, X);
  else if (nc == 2) solve_columns<2>(L, B, X);
  else if (nc == 3) solve_columns<3>(L, B, X);
  else throw std::logic_error("SubtreeLdlSolve: 1 to 3 right-hand sides");
}

template <int NC>
void SubtreeLdlSolve::solve_columns(const LdlFactorView& L, const double* B, double* X) const {
  const int n = L.n, parts = this->parts();
  y_.resize(static_cast<size_t>(n) * NC);
  double* Y = y_.data();
  const int* perm = L.perm;
  // Rows begin .. end - 1 of P B into Y, and of Y into X = P^T Y.
  auto permute_in = [&](int begin, int end) {
    for (int k = begin; k < end; ++k)
      for (int c = 0; c < NC; ++c)
        Y[static_cast<long>(NC) * k + c] = B[static_cast<long>(n) * c + (perm ? perm[k] : k)];
  };
  auto permute_out = [&](int begin, int end) {
    for (int k = begin; k < end; ++k)
      for (int c = 0; c < NC; ++c)
        X[static_cast<long>(NC) * (perm ? perm[k] : k) + c] = Y[static_cast<long>(NC) * k + c];
  };
  const int groups = static_cast<int>(forward_.size()) - 1;
  auto forward = [&](int k, Entries which) {
    const int j = forward_[static_cast<size_t>(k)];
    forward_group<NC>(L, Y, j, forward_[static_cast<size_t>(k) + 1] - j, which,
                      which == Entries::All ? 0 : tail_[static_cast<size_t>(j)]);
  };
  auto backward = [&](int k) {
    const int j = backward_[static_cast<size_t>(k)] - 1;
    backward_group<NC>(L, Y, j, j + 1 - backward_[static_cast<size_t>(k) + 1]);
  };
  if (parts == 1) {
    permute_in(0, n);
    for (int k = 0; k < groups; ++k) forward(k, Entries::All);
    for (int k = 0; k < static_cast<int>(backward_.size()) - 1; ++k) backward(k);
    permute_out(0, n);
    return;
  }
  // Two parallel regions a solve (each a barrier, which costs most when another process holds
  // a core). Forward: the parts side by side, each permuting its own rows in first (the first
  // part the top's too, which it updates as it goes; the others' updates of the top are held
  // back), then the held-back updates part by part, then the top.
  const std::vector<int>& f = forward_first_;
  const int top = cuts_.back();
#pragma omp parallel for schedule(static, 1) num_threads(parts)
  for (int t = 0; t < parts; ++t) {
    permute_in(cuts_[static_cast<size_t>(t)], cuts_[static_cast<size_t>(t) + 1]);
    if (t == 0) permute_in(top, n);
    for (int k = f[static_cast<size_t>(t)]; k < f[static_cast<size_t>(t) + 1]; ++k)
      forward(k, t == 0 ? Entries::All : Entries::Head);
  }
  for (int t = 1; t < parts; ++t)
    for (int k = f[static_cast<size_t>(t)]; k < f[static_cast<size_t>(t) + 1]; ++k)
      forward(k, Entries::Tail);
  for (int k = f.back(); k < groups; ++k) forward(k, Entries::All);
  // Backward: the top, then the parts side by side, each permuting its rows out.
  const std::vector<int>& b = backward_first_;
  for (int k = 0; k < b.back(); ++k) backward(k);
#pragma omp parallel for schedule(static, 1) num_threads(parts)
  for (int t = 0; t < parts; ++t) {
    for (int k = b[static_cast<size_t>(t) + 1]; k < b[static_cast<size_t>(t)]; ++k) backward(k);
    permute_out(cuts_[static_cast<size_t>(t)], cuts_[static_cast<size_t>(t) + 1]);
    if (t == 0) permute_out(top, n);
  }
}

}  // namespace meshdenoise::detail
