// Helpers shared by the benchmark programs.
#pragma once

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshdenoise/io.h"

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

/// The non-empty fields of s between separators.
inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// DATA/clean/NAME.{obj,off,ply}, read; throws std::runtime_error naming it when none exists.
inline TriMesh read_clean(const std::string& data, const std::string& name) {
  for (const char* ext : {".obj", ".off", ".ply"}) {
    const std::filesystem::path p = std::filesystem::path(data) / "clean" / (name + ext);
    if (std::filesystem::exists(p)) return read_mesh(p.string());
  }
  throw std::runtime_error("no mesh " + name + " in " + data + "/clean");
}

}  // namespace meshdenoise::bench_support
