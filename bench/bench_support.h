// Helpers shared by the benchmark programs.
#pragma once

#include <cstring>
#include <fstream>
#include <string>

namespace meshdenoise::bench_support {

/// A field of /proc/self/status in KiB ("VmHWM:" peak resident set, "VmRSS:" current), or -1.
inline long status_kib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(in, line))
    if (line.compare(0, n, key) == 0) return std::stol(line.substr(n));
  return -1;
}

}  // namespace meshdenoise::bench_support
