#include "normal_system.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

#include "huge_pages.h"

namespace meshdenoise::detail {

namespace {
template <int K>
using Int = std::integral_constant<int, K>;
}  // namespace

// Touching rows of face i, in a fixed order: its own rows, then for each side j with a
// neighbour s the rows of s that have s's side facing i, in row order.
template <class Fn>
[[gnu::always_inline]] inline void NormalSystem::for_each_touching_row(int i, Fn&& f) const {
  for (int r = row_start_[static_cast<size_t>(i)]; r < row_start_[static_cast<size_t>(i) + 1]; ++r)
    f(r, i, -1);
  const unsigned across = across_[static_cast<size_t>(i)];
  for (int j = 0; j < 3; ++j) {
    const int s = neighbor_(i, j);
    if (s == i) continue;  // no neighbour across side j
    const unsigned js = across >> (2 * j) & 3u;
    if (second_order_) {
      // Rows 3s+k with k != js have side js: k = js+1 lists (js+2, js) sorted, k = js+2 lists
      // (js, js+1) sorted; js's position in each, without data-dependent branches.
      const int k1 = static_cast<int>((js + 1) % 3), k2 = static_cast<int>((js + 2) % 3);
      f(3 * s + k1, s, js == 2 ? 1 : (js + 2) % 3 < js ? 1 : 0);
      f(3 * s + k2, s, js == 2 ? 1 : 0);
      continue;
    }
    for (int r = row_start_[static_cast<size_t>(s)]; r < row_start_[static_cast<size_t>(s) + 1]; ++r) {
      const unsigned list = row_sides_[static_cast<size_t>(r)];
      for (int q = 0; q < sides_per_row_; ++q)
        if ((list >> (2 * q) & 3u) == js) f(r, s, q);
    }
  }
}

NormalSystem::NormalSystem(RegularizerOperator kind, const VerticesRef& V, const FacesRef& F,
                           const Topology& topo)
    : topo_(topo), neighbor_(topo.face_neighbors), side_weight_(Block3::Zero(F.rows(), 3)) {
  const int nf = static_cast<int>(F.rows());
  for (int t = 0; t < nf; ++t)
    for (int j = 0; j < 3; ++j)
      if (neighbor_(t, j) < 0) neighbor_(t, j) = t;
  auto edge_length = [&](int e) {
    return (V.row(topo.edges(e, 0)) - V.row(topo.edges(e, 1))).norm();
  };

  // Rows, in FaceOperator's order, with their measures; sides listed in increasing order.
  std::vector<double> measure;  // gradient rows (their count is known at the end)
  row_start_.resize(static_cast<size_t>(nf) + 1);
  switch (kind) {
    case RegularizerOperator::SecondOrder:
      sides_per_row_ = 2;
      second_order_ = true;
      row_sides_.resize(static_cast<size_t>(nf) * 3);
      measure_.resize(static_cast<Eigen::Index>(nf) * 3);
#pragma omp parallel for schedule(static)
      for (int t = 0; t < nf; ++t) {
        row_start_[static_cast<size_t>(t)] = 3 * t;
        for (int k = 0; k < 3; ++k) {
          const unsigned a = static_cast<unsigned>(std::min((k + 1) % 3, (k + 2) % 3));
          const unsigned b = static_cast<unsigned>(std::max((k + 1) % 3, (k + 2) % 3));
          row_sides_[static_cast<size_t>(3 * t + k)] = static_cast<std::uint8_t>(a | b << 2);
          measure_(3 * static_cast<Eigen::Index>(t) + k) = 0.5 * edge_length(topo.face_edges(t, k));
        }
      }
      row_start_[static_cast<size_t>(nf)] = 3 * nf;
      break;
    case RegularizerOperator::Gradient:
      sides_per_row_ = 1;
      for (int t = 0; t < nf; ++t) {
        row_start_[static_cast<size_t>(t)] = static_cast<int>(row_sides_.size());
        for (int k = 0; k < 3; ++k) {
          if (topo.face_neighbors(t, k) <= t) continue;  // each interior edge once
          row_sides_.push_back(static_cast<std::uint8_t>(k));
          measure.push_back(edge_length(topo.face_edges(t, k)));
        }
      }
      row_start_[static_cast<size_t>(nf)] = static_cast<int>(row_sides_.size());
      measure_ = Eigen::Map<const Eigen::VectorXd>(measure.data(), static_cast<Eigen::Index>(measure.size()));
      break;
    case RegularizerOperator::Laplace: {
      sides_per_row_ = 3;
      measure_ = face_areas(V, F);
      row_sides_.assign(static_cast<size_t>(nf), static_cast<std::uint8_t>(0u | 1u << 2 | 2u << 4));
      for (int t = 0; t <= nf; ++t) row_start_[static_cast<size_t>(t)] = t;
      break;
    }
  }

  // The side of each neighbour that faces the face (matched by edge, so two faces sharing two
  // edges are told apart).
  across_.assign(static_cast<size_t>(nf), 0);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nf; ++t) {
    unsigned packed = 0;
    for (int j = 0; j < 3; ++j) {
      const int s = neighbor_(t, j);
      if (s == t) continue;
      int js = 0;
      while (js < 2 && topo.face_edges(s, js) != topo.face_edges(t, j)) ++js;
      packed |= static_cast<unsigned>(js) << (2 * j);
    }
    across_[static_cast<size_t>(t)] = static_cast<std::uint8_t>(packed);
  }

  // Pattern of M: row i holds every face of every row of D touching i (a missing neighbour
  // stands for the row's own face, whose weight is 0). Each touching row records the slots of
  // its anchor and its sides. At most 9 touching rows of 3 entries (second order; Laplace 4 x 4,
  // gradient 3 x 2), so a row of M has at most 27 distinct entries and slots fit a byte.
  using Cols = std::array<int, 32>;
  auto row_pattern = [&](int i, Cols& cols) {
    int n = 0;
    auto add = [&](int col) {  // distinct entries only: rows of M are short, a scan is enough
      for (int k = 0; k < n; ++k)
        if (cols[static_cast<size_t>(k)] == col) return;
      cols[static_cast<size_t>(n++)] = col;
    };
    add(i);
    for_each_touching_row(i, [&](int r, int s, int) {
      add(s);
      const unsigned list = row_sides_[static_cast<size_t>(r)];
      for (int q = 0; q < sides_per_row_; ++q) add(neighbor_(s, static_cast<int>(list >> (2 * q) & 3u)));
    });
    for (int a = 1; a < n; ++a)  // insertion sort
      for (int b = a; b > 0 && cols[static_cast<size_t>(b - 1)] > cols[static_cast<size_t>(b)]; --b)
        std::swap(cols[static_cast<size_t>(b - 1)], cols[static_cast<size_t>(b)]);
    return n;
  };
  std::vector<int> outer(static_cast<size_t>(nf) + 1, 0);
  slot_start_.assign(static_cast<size_t>(nf) + 1, 0);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nf; ++i) {
    Cols cols;
    outer[static_cast<size_t>(i) + 1] = row_pattern(i, cols);
    int touching = 0;
    for_each_touching_row(i, [&](int, int, int) { ++touching; });
    slot_start_[static_cast<size_t>(i) + 1] = touching * (1 + sides_per_row_);
  }
  for (int i = 0; i < nf; ++i) {
    outer[static_cast<size_t>(i) + 1] += outer[static_cast<size_t>(i)];
    slot_start_[static_cast<size_t>(i) + 1] += slot_start_[static_cast<size_t>(i)];
  }
  const Eigen::Index nnz = outer.back();
  M_.resize(nf, nf);
  M_.resizeNonZeros(nnz);
  advise_huge_pages(M_.valuePtr(), static_cast<size_t>(nnz) * sizeof(double));
  advise_huge_pages(M_.innerIndexPtr(), static_cast<size_t>(nnz) * sizeof(int));
  std::copy(outer.begin(), outer.end(), M_.outerIndexPtr());
  resize_with_huge_pages(slots_, static_cast<size_t>(slot_start_.back()));
  diag_.resize(static_cast<size_t>(nf));
  distinct_.resize(static_cast<size_t>(nf));
  int* inner = M_.innerIndexPtr();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nf; ++i) {
    // The row's values zeroed here, by the thread that assembles it (first touch in parallel).
    std::fill(M_.valuePtr() + outer[static_cast<size_t>(i)],
              M_.valuePtr() + outer[static_cast<size_t>(i) + 1], 0.0);
    Cols cols;
    const int n = row_pattern(i, cols);
    std::copy(cols.begin(), cols.begin() + n, inner + outer[static_cast<size_t>(i)]);
    // Branch-free (a scan that stops at the match mispredicts): the position of col in the
    // sorted row is the count of smaller columns, over the row padded to a multiple of 8.
    const int padded = (n + 7) & ~7;
    for (int k = n; k < padded; ++k) cols[static_cast<size_t>(k)] = std::numeric_limits<int>::max();
    auto local = [&](int col) {
      int k = 0;
      for (int q = 0; q < padded; ++q) k += cols[static_cast<size_t>(q)] < col ? 1 : 0;
      return static_cast<std::uint8_t>(k);
    };
    diag_[static_cast<size_t>(i)] = local(i);
    // Second order with every neighbour present: 3 + 6 touching rows; 10 distinct columns
    // means that no two of them share a column other than where every face does.
    distinct_[static_cast<size_t>(i)] =
        second_order_ && slot_start_[static_cast<size_t>(i) + 1] - slot_start_[static_cast<size_t>(i)] == 27 && n == 10;
    std::uint8_t* out = slots_.data() + slot_start_[static_cast<size_t>(i)];
    for_each_touching_row(i, [&](int r, int s, int) {
      *out++ = local(s);
      const unsigned list = row_sides_[static_cast<size_t>(r)];
      for (int q = 0; q < sides_per_row_; ++q) *out++ = local(neighbor_(s, static_cast<int>(list >> (2 * q) & 3u)));
    });
  }
}

void NormalSystem::set_weights(const Block3& N, double sigma) {
  const int nf = static_cast<int>(neighbor_.rows());
  const double inv = weight_inverse(sigma);
  // Each edge once, by its smaller face, written to both sides: the expression of
  // edge_weights(), whose first face is the smaller one. No face reads the weights it writes.
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nf; ++t) stage_weights(t, N, inv, side_weight_);
}

void NormalSystem::set_weights(const Eigen::VectorXd& w) {
  const int nf = static_cast<int>(neighbor_.rows());
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nf; ++t)
    for (int j = 0; j < 3; ++j)
      side_weight_(t, j) = neighbor_(t, j) != t ? w(topo_.face_edges(t, j)) : 0.0;
}

template <int NS>
[[gnu::always_inline]] inline void NormalSystem::assemble_face(
    int i, double penalty, const Eigen::VectorXd& c, const Eigen::VectorXd& c_rhs_scale,
    const Block3& c_rhs_dir, const Block3& Y, Block3& rhs) {
  const int* outer = M_.outerIndexPtr();
  double* v = M_.valuePtr() + outer[i];
  std::fill(v, M_.valuePtr() + outer[i + 1], 0.0);
  v[diag_[static_cast<size_t>(i)]] = c(i);
  double b0 = c_rhs_scale(i) * c_rhs_dir(i, 0), b1 = c_rhs_scale(i) * c_rhs_dir(i, 1),
         b2 = c_rhs_scale(i) * c_rhs_dir(i, 2);
  const std::uint8_t* slot = slots_.data() + slot_start_[static_cast<size_t>(i)];
  for_each_touching_row(i, [&](int r, int s, int role) {
    // e: the row's entries, anchor first (D(r, s) = -sum of the side weights).
    const unsigned list = row_sides_[static_cast<size_t>(r)];
    double e[NS + 1];
    e[0] = 0;
    for (int q = 0; q < NS; ++q) {
      e[1 + q] = side_weight_(s, static_cast<int>(list >> (2 * q) & 3u));
      e[0] += e[1 + q];
    }
    e[0] = -e[0];
    const double di = e[role + 1];  // D(r, i)
    b0 += di * Y(r, 0);
    b1 += di * Y(r, 1);
    b2 += di * Y(r, 2);
    const double a = (penalty * measure_(r)) * di;
    for (int q = 0; q <= NS; ++q) v[slot[q]] += a * e[q];
    slot += 1 + NS;
  });
  rhs(i, 0) = b0;
  rhs(i, 1) = b1;
  rhs(i, 2) = b2;
}

// A face of distinct_: assemble_face<2>'s sums, each entry's in the same order, but in
// registers (every row adds to each of its three columns once) and stored once, without the
// zero fill or the slot scatter; the side layout of each neighbour's rows is a compile-time
// case of its side js facing i. Accumulated: the face's own column and those of its three
// neighbours; each far column (a neighbour's neighbour) takes one term, stored at once.
[[gnu::always_inline]] inline void NormalSystem::assemble_distinct_face(
    int i, double penalty, const Eigen::VectorXd& c, const Eigen::VectorXd& c_rhs_scale,
    const Block3& c_rhs_dir, const Block3& Y, Block3& rhs) {
  double acc_i = c(i), acc_n[3] = {0.0, 0.0, 0.0};
  double b0 = c_rhs_scale(i) * c_rhs_dir(i, 0), b1 = c_rhs_scale(i) * c_rhs_dir(i, 1),
         b2 = c_rhs_scale(i) * c_rhs_dir(i, 2);
  auto add_rhs = [&](int r, double di) {
    b0 += di * Y(r, 0);
    b1 += di * Y(r, 1);
    b2 += di * Y(r, 2);
  };
  // Own row r, sides A < B with weights wa, wb: D(r, i) is the anchor's entry.
  auto own_row = [&](int r, double wa, double wb, auto A, auto B) {
    const double e0 = -((0.0 + wa) + wb);
    add_rhs(r, e0);
    const double a = (penalty * measure_(r)) * e0;
    acc_i += a * e0;
    acc_n[A] += a * wa;
    acc_n[B] += a * wb;
  };
  const double* w = side_weight_.data() + 3 * static_cast<Eigen::Index>(i);
  own_row(3 * i, w[1], w[2], Int<1>{}, Int<2>{});
  own_row(3 * i + 1, w[0], w[2], Int<0>{}, Int<2>{});
  own_row(3 * i + 2, w[0], w[1], Int<0>{}, Int<1>{});
  const std::uint8_t* slot = slots_.data() + slot_start_[static_cast<size_t>(i)];
  double* v = M_.valuePtr() + M_.outerIndexPtr()[i];
  // Row r of neighbour J, sides in increasing order with weights wa, wb; ROLE: which of them
  // faces i (the other reaches the far column, at byte 2 - ROLE of the row's slots).
  auto neighbour_row = [&](int r, double wa, double wb, auto J, auto ROLE, const std::uint8_t* row_slots) {
    const double e0 = -((0.0 + wa) + wb);
    const double di = ROLE == 0 ? wa : wb, far = ROLE == 0 ? wb : wa;
    add_rhs(r, di);
    const double a = (penalty * measure_(r)) * di;
    acc_n[J] += a * e0;
    acc_i += a * di;
    v[row_slots[2 - ROLE]] = 0.0 + a * far;
  };
  // Neighbour J across side J, its side JS facing i: rows 3s + JS+1 (sides JS, JS+2) and
  // 3s + JS+2 (sides JS, JS+1), as for_each_touching_row lists them.
  auto neighbour = [&](auto J, auto JS) {
    constexpr int js = JS, k1 = (js + 1) % 3, k2 = (js + 2) % 3;
    const int s = neighbor_(i, static_cast<int>(J));
    const double* ws = side_weight_.data() + 3 * static_cast<Eigen::Index>(s);
    const std::uint8_t* rows = slot + 9 + 6 * J;
    if constexpr (js < k2) neighbour_row(3 * s + k1, ws[js], ws[k2], J, Int<0>{}, rows);
    else neighbour_row(3 * s + k1, ws[k2], ws[js], J, Int<1>{}, rows);
    if constexpr (js < k1) neighbour_row(3 * s + k2, ws[js], ws[k1], J, Int<0>{}, rows + 3);
    else neighbour_row(3 * s + k2, ws[k1], ws[js], J, Int<1>{}, rows + 3);
  };
  const unsigned across = across_[static_cast<size_t>(i)];
  auto dispatch = [&](auto J) {
    switch (across >> (2 * J) & 3u) {
      case 0: neighbour(J, Int<0>{}); break;
      case 1: neighbour(J, Int<1>{}); break;
      default: neighbour(J, Int<2>{}); break;
    }
  };
  dispatch(Int<0>{});
  dispatch(Int<1>{});
  dispatch(Int<2>{});
  // Own row k's slots: the face, then its sides' neighbours (row 0: sides 1, 2; row 1: 0, 2).
  v[slot[0]] = acc_i;
  v[slot[4]] = acc_n[0];
  v[slot[1]] = acc_n[1];
  v[slot[2]] = acc_n[2];
  rhs(i, 0) = b0;
  rhs(i, 1) = b1;
  rhs(i, 2) = b2;
}

template <int NS>
void NormalSystem::assemble_rows(double penalty, const Eigen::VectorXd& c,
                                 const Eigen::VectorXd& c_rhs_scale, const Block3& c_rhs_dir,
                                 const Block3& Y, Block3& rhs, bool general) {
  const int nf = static_cast<int>(c.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nf; ++i) {
    if (NS == 2 && !general && distinct_[static_cast<size_t>(i)])
      assemble_distinct_face(i, penalty, c, c_rhs_scale, c_rhs_dir, Y, rhs);
    else
      assemble_face<NS>(i, penalty, c, c_rhs_scale, c_rhs_dir, Y, rhs);
  }
}

void NormalSystem::assemble(double penalty, const Eigen::VectorXd& c,
                            const Eigen::VectorXd& c_rhs_scale, const Block3& c_rhs_dir,
                            const Block3& Y, Block3& rhs) {
  assemble_with(penalty, c, c_rhs_scale, c_rhs_dir, Y, rhs, false);
}

void NormalSystem::assemble_general(double penalty, const Eigen::VectorXd& c,
                                    const Eigen::VectorXd& c_rhs_scale, const Block3& c_rhs_dir,
                                    const Block3& Y, Block3& rhs) {
  assemble_with(penalty, c, c_rhs_scale, c_rhs_dir, Y, rhs, true);
}

void NormalSystem::assemble_with(double penalty, const Eigen::VectorXd& c,
                                 const Eigen::VectorXd& c_rhs_scale, const Block3& c_rhs_dir,
                                 const Block3& Y, Block3& rhs, bool general) {
  rhs.resize(c.size(), 3);
  switch (sides_per_row_) {
    case 1: assemble_rows<1>(penalty, c, c_rhs_scale, c_rhs_dir, Y, rhs, general); break;
    case 2: assemble_rows<2>(penalty, c, c_rhs_scale, c_rhs_dir, Y, rhs, general); break;
    default: assemble_rows<3>(penalty, c, c_rhs_scale, c_rhs_dir, Y, rhs, general); break;
  }
}

int NormalSystem::distinct_faces() const {
  return static_cast<int>(std::count(distinct_.begin(), distinct_.end(), std::uint8_t{1}));
}

void NormalSystem::apply(const Block3& u, Block3& out) const {
  const int nf = static_cast<int>(row_start_.size()) - 1;
  out.resize(rows(), 3);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nf; ++t)
    for (int r = row_begin(t); r < row_begin(t + 1); ++r) out.row(r) = apply_row(r, t, u);
}

}  // namespace meshdenoise::detail
