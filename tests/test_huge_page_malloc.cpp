// The tools' restart with glibc.malloc.hugetlb=1: the environment arithmetic exactly, and the
// restart itself through tests/huge_page_probe.cpp.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include <gnu/libc-version.h>

#include "meshdenoise_tools/huge_page_malloc.h"

using namespace meshdenoise::tools;

TEST(HugePageMalloc, TunablesGainTheEntryOnce) {
  EXPECT_EQ(tunables_with_huge_pages(nullptr), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(tunables_with_huge_pages(""), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.check=3"),
            "glibc.malloc.check=3:glibc.malloc.hugetlb=1");
  // The caller's own choice wins, whatever it is.
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.hugetlb=0"), std::nullopt);
  EXPECT_EQ(tunables_with_huge_pages("a.b=1:glibc.malloc.hugetlb=2"), std::nullopt);
}

TEST(HugePageMalloc, TheCallersTunablesComeBack) {
  EXPECT_EQ(tunables_before_restart(*tunables_with_huge_pages(nullptr)), std::nullopt);
  EXPECT_EQ(tunables_before_restart(*tunables_with_huge_pages("glibc.malloc.check=3")),
            "glibc.malloc.check=3");
  EXPECT_EQ(tunables_before_restart("glibc.malloc.check=3"), "glibc.malloc.check=3");
}

namespace {

std::string probe(const std::string& env) {
  const std::string cmd = "env -u GLIBC_TUNABLES -u MESHDENOISE_HUGE_PAGES -u LD_PRELOAD " + env + " " +
                          MESHDENOISE_PROBE_PATH;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "popen failed";
  std::array<char, 512> buf{};
  std::string out;
  while (fgets(buf.data(), static_cast<int>(buf.size()), p)) out += buf.data();
  pclose(p);
  return out;
}

// Where the restart applies at all (the probe's own conditions, read independently).
bool restart_applies() {
  int major = 0, minor = 0;
  std::sscanf(gnu_get_libc_version(), "%d.%d", &major, &minor);
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  std::getline(in, mode);
  return (major > 2 || (major == 2 && minor >= 35)) && mode.find("[madvise]") != std::string::npos;
}

}  // namespace

TEST(HugePageMalloc, RestartsOnceWithTheTunableAndHidesIt) {
  if (!restart_applies()) GTEST_SKIP() << "THP not in madvise mode, or glibc before 2.35";
  EXPECT_EQ(probe(""),
            "active=1 tunables=(unset) flag=(unset) started_with=glibc.malloc.hugetlb=1\n");
  // With more than one entry glibc's parser cuts the original string (the one /proc/self/environ
  // shows) at the first value, so only the restored value is compared here.
  const std::string two = probe("GLIBC_TUNABLES=glibc.malloc.arena_max=4");
  EXPECT_EQ(two.rfind("active=1 tunables=glibc.malloc.arena_max=4 flag=(unset) started_with=", 0),
            0u) << two;
}

TEST(HugePageMalloc, NoRestartWhenTurnedOffOrAlreadySet) {
  EXPECT_EQ(probe("MESHDENOISE_HUGE_PAGES=0"),
            "active=0 tunables=(unset) flag=0 started_with=(unset)\n");
  // A preloaded library keeps the process as started (valgrind, heaptrack, an allocator).
  EXPECT_EQ(probe("LD_PRELOAD=libm.so.6"),
            "active=0 tunables=(unset) flag=(unset) started_with=(unset)\n");
  EXPECT_EQ(probe("GLIBC_TUNABLES=glibc.malloc.hugetlb=0"),
            "active=0 tunables=glibc.malloc.hugetlb=0 flag=(unset) "
            "started_with=glibc.malloc.hugetlb=0\n");
}
