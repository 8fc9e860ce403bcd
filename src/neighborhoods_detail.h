// The length unit of the bilateral filters and RHM (mean_centroid_distance) from centroids the
// caller already has, so RHM does not recompute them every iteration.
#pragma once

#include <vector>

#include "meshdenoise/topology.h"

namespace meshdenoise::detail {

/// Sum over faces f and their sides k (in that order) of |c(f) - c(g)| for the face g adjacent
/// across side k when g > f, divided by the number of such pairs; 0 if there is none. c(f) is a
/// 3-vector expression (Eigen). The distances are computed in parallel into `terms` (3 #F) and
/// summed in that fixed order, so the result is that of the serial loop on any thread count.
template <class Centroid>
double mean_adjacent_distance(Centroid&& c, int nf, const Topology& topo,
                              std::vector<double>& terms) {
  terms.resize(3 * static_cast<size_t>(nf));
#pragma omp parallel for schedule(static)
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int g = topo.face_neighbors(f, k);
      terms[3 * static_cast<size_t>(f) + k] = g > f ? (c(f) - c(g)).norm() : -1.0;
    }
  double sum = 0;
  long long count = 0;
  for (const double t : terms) {  // -1: no pair (a NaN distance is summed, as in the serial loop)
    const bool pair = t != -1.0;
    sum += pair ? t : 0.0;  // + 0.0 leaves the (non-negative) sum's bits unchanged
    count += pair ? 1 : 0;
  }
  return count > 0 && sum > 0 ? sum / static_cast<double>(count) : 0.0;
}

}  // namespace meshdenoise::detail
