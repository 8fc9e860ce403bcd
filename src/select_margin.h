// The method level's choice with a margin from RHM's cliff (docs/methods/auto.md, "The method
// level"): RHM's result collapses a little above the best sigma-s (the Tukey weight starts to
// reach across features: block at noise 0.4, sigma-s 1 -> 1.25, 6.71e-3 -> 43.4e-3 rad^2), so a
// contender is judged by the worse of its own score and its upper neighbour's (sigma-s x 1.25,
// the same radius). A point next to the cliff then loses to one a step below it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace meshdenoise::detail {

/// max(score[i], score[neighbour[i]]), or score[i] where neighbour[i] < 0. Sizes equal.
inline std::vector<double> margin_scores(const std::vector<double>& score,
                                         const std::vector<int>& neighbour) {
  std::vector<double> out(score.size());
  for (size_t i = 0; i < score.size(); ++i)
    out[i] = neighbour[i] < 0 ? score[i]
                              : std::max(score[i], score[static_cast<size_t>(neighbour[i])]);
  return out;
}

/// The index of the smallest margin score among the entries with probe[i] 0 (probes are only
/// neighbours, never chosen); the first on ties. At least one entry must not be a probe.
inline size_t pick_with_margin(const std::vector<double>& score, const std::vector<int>& neighbour,
                               const std::vector<char>& probe) {
  const std::vector<double> m = margin_scores(score, neighbour);
  size_t best = score.size();
  for (size_t i = 0; i < score.size(); ++i)
    if (!probe[i] && (best == score.size() || m[i] < m[best])) best = i;
  return best;
}

}  // namespace meshdenoise::detail
