#include "meshdenoise_tools/progress_line.h"

#include <algorithm>
#include <cstdio>

namespace meshdenoise::tools {

std::string progress_line(const Progress& p, double elapsed, double seconds_per_iteration,
                          int bar_width) {
  char text[128];
  if (p.max_iterations <= 0) {  // no bound known (stage "auto"): the step, no bar
    std::snprintf(text, sizeof text, " step %d, %.1f s", p.iteration, elapsed);
    return std::string(p.stage) + text;
  }
  const int n = std::max(p.max_iterations, 1);
  const int i = std::clamp(p.iteration, 0, n);
  const int filled = static_cast<int>(static_cast<long long>(bar_width) * i / n);
  std::string line(p.stage);
  line += " [";
  line.append(static_cast<size_t>(filled), '#');
  line.append(static_cast<size_t>(std::max(bar_width - filled, 0)), '-');
  std::snprintf(text, sizeof text, "] %d/%d, residual %.3g, %.1f s", p.iteration,
                p.max_iterations, p.residual, elapsed);
  line += text;
  if (i > 0 && i < n && seconds_per_iteration >= 0) {
    std::snprintf(text, sizeof text, ", ~%.0f s left", seconds_per_iteration * (n - i));
    line += text;
  }
  return line;
}

}  // namespace meshdenoise::tools
