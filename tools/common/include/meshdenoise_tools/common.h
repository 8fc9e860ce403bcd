// What the meshdenoise CLI and the tools libraries (benchmark harness, renderer) share: the
// error for unusable user input, the version string, timing and number formatting.
#pragma once

#include <chrono>
#include <string>

#include "meshdenoise/errors.h"

namespace meshdenoise::tools {

/// Input a tool cannot use: an option value, a manifest line, a camera spec. what() names the
/// option, or the file and line. The CLI exits with code 2 for it, like for a parse error.
class UsageError : public Error {
 public:
  using Error::Error;
};

/// The CMake project version ("0.1.0").
std::string version();

/// Seconds elapsed since start.
double seconds_since(std::chrono::steady_clock::time_point start);

/// Compact number for human output and help text ("%.*g").
std::string fmt(double value, int digits = 4);

}  // namespace meshdenoise::tools
