// Built instead of sheets.cpp when the renderer is off (MESHDENOISE_BUILD_RENDER=OFF): the
// harness runs and reports without comparison sheets.
#include "meshdenoise/errors.h"
#include "meshdenoise_bench/bench.h"

namespace meshdenoise::tools::bench {

bool sheets_available() { return false; }

std::vector<std::pair<int, std::string>> write_sheets(const Results&, const std::string&, int) {
  throw Error("comparison sheets need the renderer (meshdenoise was built with "
              "MESHDENOISE_BUILD_RENDER=OFF)");
}

}  // namespace meshdenoise::tools::bench
