// For test_huge_page_malloc: restarts as the tools do, then prints what the process sees:
// "active=0|1 tunables=<GLIBC_TUNABLES or (unset)> flag=<MESHDENOISE_HUGE_PAGES or (unset)>
// started_with=<the GLIBC_TUNABLES this process was exec'd with, from /proc/self/environ>".
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "meshdenoise_tools/huge_page_malloc.h"

int main(int, char** argv) {
  meshdenoise::tools::restart_with_huge_page_malloc(argv);
  std::ifstream in("/proc/self/environ", std::ios::binary);
  const std::string environ((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string started = "(unset)";
  for (size_t at = 0; at < environ.size();) {
    const size_t end = environ.find('\0', at);
    const std::string entry = environ.substr(at, end - at);
    if (entry.rfind("GLIBC_TUNABLES=", 0) == 0) started = entry.substr(15);
    if (end == std::string::npos) break;
    at = end + 1;
  }
  const char* t = std::getenv("GLIBC_TUNABLES");
  const char* f = std::getenv(meshdenoise::tools::kHugePagesVariable);
  std::printf("active=%d tunables=%s flag=%s started_with=%s\n",
              meshdenoise::tools::huge_page_malloc_active() ? 1 : 0, t ? t : "(unset)",
              f ? f : "(unset)", started.c_str());
  return 0;
}
