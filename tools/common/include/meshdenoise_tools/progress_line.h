// The text of the CLI's progress line: stage, a bar, iteration, residual, elapsed time and an
// estimate of the time left in the stage.
#pragma once

#include <string>

#include "meshdenoise/progress.h"

namespace meshdenoise::tools {

/// "STAGE [#####-----] I/N, residual R, E s, ~L s left" with a bar of bar_width cells filled
/// in proportion to I/N; L = (N - I) x seconds_per_iteration (an upper bound for stages that
/// may stop early on their tolerance), left out before the first iteration, after the last and
/// while seconds_per_iteration is negative (not known yet). elapsed: seconds since the run
/// started.
std::string progress_line(const Progress& progress, double elapsed, double seconds_per_iteration,
                          int bar_width = 20);

}  // namespace meshdenoise::tools
