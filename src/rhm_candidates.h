// RHM's settings of the auto preset: the method level's contenders (select_options.cpp) and,
// for `--method rhm` under auto, the rule below the method level's noise floor
// (choose_options.cpp). Written here once.
#pragma once

#include <algorithm>

#include "meshdenoise/rhm.h"

namespace meshdenoise::detail {

// sigma-s, the width of the Tukey weight on normal differences, either grows with the estimated
// noise level (normal differences across edges grow with it) or sits at 1.0. A little above the
// best sigma-s RHM collapses: the weight starts to reach across features, which then erode over
// the 100 iterations (block at noise 0.4, radius 2: 6.7e-3 rad^2 at 1.0, 7.9e-3 at 1.1, 20e-3 at
// 1.2, 81e-3 at 1.3; no flipped faces). The three (rhm, rhm-strong, rhm-wide) cover RHM's grid
// optimum on 24 corpus inputs within 1.02x on average (1.22x at worst). With
// SelectOptions::rhm_margin m, the fixed ones are also tried at 1 / m (`mid`: a point a step
// below the cliff), and each contender is also run at m x its sigma-s (its upper neighbour, a
// probe never chosen, shared when it is another contender) and judged by the worse of the two
// (detail::pick_with_margin).
struct RhmCandidate {
  const char* label;
  double sigma_s_per_level, sigma_s_lo, sigma_s_hi, radius;
  bool mid;  // at sigma_s_hi / margin, only with a margin

  /// RHM's defaults with this candidate's sigma-s and radius for the estimated noise level.
  RhmOptions options(double noise_level, double margin) const {
    RhmOptions x;
    x.sigma_s = std::clamp(sigma_s_per_level * noise_level, sigma_s_lo, sigma_s_hi);
    if (mid) x.sigma_s /= margin;
    x.radius = radius;
    return x;
  }
};

inline constexpr RhmCandidate kRhmCandidates[] = {
    {"rhm", 1.75, 0.35, 1.0, 2.0, false},
    {"rhm-mid", 0, 1.0, 1.0, 2.0, true},
    {"rhm-strong", 0, 1.0, 1.0, 2.0, false},
    {"rhm-wide-mid", 0, 1.0, 1.0, 3.0, true},
    {"rhm-wide", 0, 1.0, 1.0, 3.0, false},
};

/// The setting that follows the noise level: `--method rhm`'s rule where no trial runs.
inline constexpr const RhmCandidate& kRhmByLevel = kRhmCandidates[0];

}  // namespace meshdenoise::detail
