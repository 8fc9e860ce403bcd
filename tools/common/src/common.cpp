#include "meshdenoise_tools/common.h"

#include <cstdio>

namespace meshdenoise::tools {

std::string version() {
#ifdef MESHDENOISE_VERSION_STRING
  return MESHDENOISE_VERSION_STRING;
#else
  return "0.1.0";
#endif
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string fmt(double value, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

}  // namespace meshdenoise::tools
