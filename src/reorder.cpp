#include "reorder.h"

#include <algorithm>
#include <array>
#include <cstdint>

#include <omp.h>

namespace meshdenoise::detail {
namespace {

// Passes run in parallel from this many items; below it a parallel region costs more than the
// pass (the auto trial's patches, and every call while the cores are contended). The results
// do not depend on it.
constexpr long kParallelItems = 20000;

// Spreads the low 21 bits of x to every third bit.
std::uint64_t spread3(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

// Stable LSD radix sort of (key, index) pairs by the 63-bit key, 16 bits a pass. Each thread
// counts and scatters a contiguous chunk, the chunks' slots of a digit in chunk order: the
// order of a serial stable sort, on any number of threads.
void radix_sort(std::vector<std::uint64_t>& key, std::vector<int>& index) {
  const size_t n = key.size();
  constexpr size_t kDigits = size_t{1} << 16;
  const int chunks = static_cast<int>(std::clamp<size_t>(n / (size_t{1} << 18), 1,
                                                         static_cast<size_t>(omp_get_max_threads())));
  auto chunk_begin = [&](int c) { return n * static_cast<size_t>(c) / static_cast<size_t>(chunks); };
  std::vector<std::uint64_t> key2(n);
  std::vector<int> index2(n);
  std::vector<size_t> count(kDigits * static_cast<size_t>(chunks));
  for (int shift = 0; shift < 64; shift += 16) {
#pragma omp parallel for schedule(static, 1) if (chunks > 1)
    for (int c = 0; c < chunks; ++c) {
      size_t* cc = count.data() + kDigits * static_cast<size_t>(c);
      std::fill(cc, cc + kDigits, 0);
      for (size_t i = chunk_begin(c); i < chunk_begin(c + 1); ++i) ++cc[key[i] >> shift & 0xffff];
    }
    bool trivial = false;
    size_t sum = 0;
    for (size_t d = 0; d < kDigits; ++d) {
      size_t total = 0;
      for (int c = 0; c < chunks; ++c) {
        size_t& slot = count[kDigits * static_cast<size_t>(c) + d];
        const size_t k = slot;
        slot = sum + total;
        total += k;
      }
      trivial = trivial || total == n;
      sum += total;
    }
    if (trivial) continue;  // every key has this digit
#pragma omp parallel for schedule(static, 1) if (chunks > 1)
    for (int c = 0; c < chunks; ++c) {
      size_t* cc = count.data() + kDigits * static_cast<size_t>(c);
      for (size_t i = chunk_begin(c); i < chunk_begin(c + 1); ++i) {
        const size_t d = cc[key[i] >> shift & 0xffff]++;
        key2[d] = key[i];
        index2[d] = index[i];
      }
    }
    key.swap(key2);
    index.swap(index2);
  }
}

// Coordinate c of face f's centroid; the one expression both locality_order and
// in_locality_order use, so that they agree to the bit.
double centroid(const VerticesRef& V, const FacesRef& F, Eigen::Index f, int c) {
  return (V(F(f, 0), c) + V(F(f, 1), c) + V(F(f, 2), c)) / 3.0;
}

// The Morton key of a centroid in the cube of side extent at lo, 21 bits per axis.
struct MortonFrame {
  Eigen::RowVector3d lo = Eigen::RowVector3d::Zero();
  double scale = 1;

  MortonFrame(const VerticesRef& V, const FacesRef& F) {
    const Eigen::Index nf = F.rows();
    if (nf == 0) return;
    double mn[3], mx[3];
    for (int c = 0; c < 3; ++c) mn[c] = mx[c] = centroid(V, F, 0, c);
#pragma omp parallel for schedule(static) reduction(min : mn[:3]) reduction(max : mx[:3]) if (nf >= kParallelItems)
    for (Eigen::Index f = 0; f < nf; ++f)
      for (int c = 0; c < 3; ++c) {
        const double x = centroid(V, F, f, c);
        mn[c] = std::min(mn[c], x);
        mx[c] = std::max(mx[c], x);
      }
    double extent = 0;
    for (int c = 0; c < 3; ++c) {
      lo(c) = mn[c];
      extent = std::max(extent, mx[c] - mn[c]);
    }
    scale = ((1 << 21) - 1) / std::max(extent, 1e-300);  // one cube: the curve keeps its aspect
  }

  std::uint64_t key(const VerticesRef& V, const FacesRef& F, Eigen::Index f) const {
    std::uint64_t k = 0;
    for (int c = 0; c < 3; ++c) {
      const double u = (centroid(V, F, f, c) - lo(c)) * scale;
      const auto q = static_cast<std::uint64_t>(std::clamp(u, 0.0, double((1 << 21) - 1)));
      k |= spread3(q) << c;
    }
    return k;
  }
};

}  // namespace

bool in_locality_order(const VerticesRef& V, const FacesRef& F) {
  // Vertices by first use: each corner is a vertex seen before or the next new one.
  int next = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      if (v > next) return false;
      if (v == next) ++next;
    }
  // Faces by key (ties in any order: a stable sort keeps them).
  const MortonFrame frame(V, F);
  constexpr Eigen::Index kChunk = 1 << 14;  // faces per task; each key computed once
  const Eigen::Index chunks = (F.rows() + kChunk - 1) / kChunk;
  bool sorted = true;
#pragma omp parallel for schedule(static) reduction(&& : sorted) if (chunks > 1)
  for (Eigen::Index t = 0; t < chunks; ++t) {
    const Eigen::Index begin = std::max<Eigen::Index>(t * kChunk, 1);
    const Eigen::Index end = std::min(F.rows(), (t + 1) * kChunk);
    if (begin >= end) continue;
    std::uint64_t previous = frame.key(V, F, begin - 1);
    for (Eigen::Index f = begin; f < end && sorted; ++f) {
      const std::uint64_t k = frame.key(V, F, f);
      sorted = previous <= k;
      previous = k;
    }
  }
  return sorted;
}

MeshOrder locality_order(const VerticesRef& V, const FacesRef& F) {
  const Eigen::Index nf = F.rows(), nv = V.rows();
  MeshOrder order;
  const MortonFrame frame(V, F);
  std::vector<std::uint64_t> key(static_cast<size_t>(nf));
  order.face_order.resize(static_cast<size_t>(nf));
  bool sorted = true;
#pragma omp parallel for schedule(static) if (nf >= kParallelItems)
  for (Eigen::Index f = 0; f < nf; ++f) {
    key[static_cast<size_t>(f)] = frame.key(V, F, f);
    order.face_order[static_cast<size_t>(f)] = static_cast<int>(f);
  }
#pragma omp parallel for schedule(static) reduction(&& : sorted) if (key.size() >= static_cast<size_t>(kParallelItems))
  for (size_t f = 1; f < key.size(); ++f) sorted = sorted && key[f - 1] <= key[f];
  if (!sorted) radix_sort(key, order.face_order);  // stable: a sorted input stays as it is

  order.vertex_rank.assign(static_cast<size_t>(nv), -1);
  order.vertex_order.reserve(static_cast<size_t>(nv));
  for (int f : order.face_order)
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      if (order.vertex_rank[static_cast<size_t>(v)] >= 0) continue;
      order.vertex_rank[static_cast<size_t>(v)] = static_cast<int>(order.vertex_order.size());
      order.vertex_order.push_back(v);
    }
  for (int v = 0; v < static_cast<int>(nv); ++v)
    if (order.vertex_rank[static_cast<size_t>(v)] < 0) {
      order.vertex_rank[static_cast<size_t>(v)] = static_cast<int>(order.vertex_order.size());
      order.vertex_order.push_back(v);
    }
  return order;
}

// The reorderings and their inverses are permutations: each output row is written once, so
// they run in parallel.
Vertices reorder_vertices(const VerticesRef& V, const MeshOrder& order) {
  Vertices out(V.rows(), 3);
#pragma omp parallel for schedule(static) if (V.rows() >= kParallelItems)
  for (Eigen::Index i = 0; i < V.rows(); ++i) out.row(i) = V.row(order.vertex_order[static_cast<size_t>(i)]);
  return out;
}

Faces reorder_faces(const FacesRef& F, const MeshOrder& order) {
  Faces out(F.rows(), 3);
#pragma omp parallel for schedule(static) if (F.rows() >= kParallelItems)
  for (Eigen::Index i = 0; i < F.rows(); ++i)
    for (int k = 0; k < 3; ++k)
      out(i, k) = order.vertex_rank[static_cast<size_t>(F(order.face_order[static_cast<size_t>(i)], k))];
  return out;
}

Vertices vertices_to_input_order(const Vertices& V, const MeshOrder& order) {
  Vertices out(V.rows(), 3);
#pragma omp parallel for schedule(static) if (V.rows() >= kParallelItems)
  for (Eigen::Index i = 0; i < V.rows(); ++i) out.row(order.vertex_order[static_cast<size_t>(i)]) = V.row(i);
  return out;
}

Vectors faces_to_input_order(const Vectors& N, const MeshOrder& order) {
  Vectors out(N.rows(), 3);
#pragma omp parallel for schedule(static) if (N.rows() >= kParallelItems)
  for (Eigen::Index i = 0; i < N.rows(); ++i) out.row(order.face_order[static_cast<size_t>(i)]) = N.row(i);
  return out;
}

Vectors faces_from_input_order(const Vectors& N, const MeshOrder& order) {
  Vectors out(N.rows(), 3);
#pragma omp parallel for schedule(static) if (N.rows() >= kParallelItems)
  for (Eigen::Index i = 0; i < N.rows(); ++i) out.row(i) = N.row(order.face_order[static_cast<size_t>(i)]);
  return out;
}

}  // namespace meshdenoise::detail
