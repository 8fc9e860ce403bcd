#include "meshdenoise_tools/huge_page_malloc.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string_view>

#if defined(__linux__) && defined(__GLIBC__)
#include <gnu/libc-version.h>
#include <unistd.h>
#define MESHDENOISE_GLIBC_LINUX 1
#endif

namespace meshdenoise::tools {

namespace {

constexpr std::string_view kEntry = "glibc.malloc.hugetlb=1";
constexpr const char* kRestarted = "restarted";
bool g_active = false;

#ifdef MESHDENOISE_GLIBC_LINUX
// glibc 2.35 introduced the tunable; older versions ignore it (the restart would be wasted).
bool glibc_has_hugetlb_tunable() {
  int major = 0, minor = 0;
  if (std::sscanf(gnu_get_libc_version(), "%d.%d", &major, &minor) != 2) return false;
  return major > 2 || (major == 2 && minor >= 35);
}

// "always" needs no hint, "never" ignores it: only "madvise" gains from the restart.
bool thp_mode_is_madvise() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  return std::getline(in, line) && line.find("[madvise]") != std::string::npos;
}
#endif

}  // namespace

std::optional<std::string> tunables_with_huge_pages(const char* current) {
  if (!current || !*current) return std::string(kEntry);
  const std::string_view s(current);
  if (s.find("glibc.malloc.hugetlb=") != std::string_view::npos) return std::nullopt;
  return std::string(s) + ":" + std::string(kEntry);
}

std::optional<std::string> tunables_before_restart(const std::string& restarted) {
  if (restarted == kEntry) return std::nullopt;
  const std::string suffix = ":" + std::string(kEntry);
  if (restarted.size() > suffix.size() &&
      restarted.compare(restarted.size() - suffix.size(), suffix.size(), suffix) == 0)
    return restarted.substr(0, restarted.size() - suffix.size());
  return restarted;  // not ours: leave it as it is
}

void restart_with_huge_page_malloc(char** argv) {
#ifdef MESHDENOISE_GLIBC_LINUX
  const char* flag = std::getenv(kHugePagesVariable);
  if (flag && std::strcmp(flag, kRestarted) == 0) {
    // The restarted process: glibc has read the tunable; hand children the caller's value.
    g_active = true;
    const char* t = std::getenv("GLIBC_TUNABLES");
    const std::optional<std::string> before =
        t ? tunables_before_restart(t) : std::optional<std::string>();
    if (before) setenv("GLIBC_TUNABLES", before->c_str(), 1);
    else unsetenv("GLIBC_TUNABLES");
    unsetenv(kHugePagesVariable);
    return;
  }
  if (flag && std::strcmp(flag, "0") == 0) return;
  if (!argv || !argv[0] || !glibc_has_hugetlb_tunable() || !thp_mode_is_madvise()) return;
  // A preloaded library (valgrind's, heaptrack's, another allocator) wants this process as it
  // was started; under valgrind /proc/self/exe is valgrind's own tool, not this program.
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload && *preload) return;
  char self[4096];
  const ssize_t length = readlink("/proc/self/exe", self, sizeof self - 1);
  if (length <= 0) return;
  self[length] = '\0';
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::optional<std::string> tunables = tunables_with_huge_pages(current);
  if (!tunables) return;
  const std::string saved = current ? current : "";
  setenv("GLIBC_TUNABLES", tunables->c_str(), 1);
  setenv(kHugePagesVariable, kRestarted, 1);
  execv(self, argv);
  // execv failed (no /proc, for example): carry on as started.
  if (current) setenv("GLIBC_TUNABLES", saved.c_str(), 1);
  else unsetenv("GLIBC_TUNABLES");
  unsetenv(kHugePagesVariable);
#else
  (void)argv;
#endif
}

bool huge_page_malloc_active() { return g_active; }

const char* heap_pages() {
  return g_active ? "huge pages (glibc.malloc.hugetlb=1)" : "4 KiB pages";
}

}  // namespace meshdenoise::tools
