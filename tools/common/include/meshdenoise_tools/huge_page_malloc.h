// Transparent huge pages for the whole heap of a tool's process (the CLI, the benchmarks).
//
// On Debian's default THP mode ("madvise") every fresh 4 KiB page of the heap costs a page fault
// on first touch, and in a VM a fault takes 7-13 us. The library hints its largest arrays itself
// (src/huge_pages.h), but most of a 70K-face run's arrays are 1-3 MiB, too small to hold an
// aligned 2 MiB page: bunny-0.2 touches ~15K fresh pages (~0.1 s of a 0.7-0.9 s run). glibc
// (2.35 on) backs its heap with huge pages when started with the tunable glibc.malloc.hugetlb=1,
// and tunables are only read at start-up, so the tool restarts itself once with it. The results
// are the same bits; only the faults go (docs/results/performance.md, "Huge pages for the heap").
#pragma once

#include <optional>
#include <string>

namespace meshdenoise::tools {

/// The environment variable that turns the restart off ("0") and marks a restarted process.
inline constexpr const char* kHugePagesVariable = "MESHDENOISE_HUGE_PAGES";

/// GLIBC_TUNABLES for the restart, from the caller's value (null: unset): the caller's tunables
/// with glibc.malloc.hugetlb=1 appended; nullopt when they already set glibc.malloc.hugetlb.
std::optional<std::string> tunables_with_huge_pages(const char* current);

/// The caller's GLIBC_TUNABLES back from the restart's value: `restarted` without the appended
/// entry; nullopt when the caller had none.
std::optional<std::string> tunables_before_restart(const std::string& restarted);

/// Call first thing in main(). Restarts the program (execv of the file /proc/self/exe names,
/// with argv) with glibc.malloc.hugetlb=1 where that helps: Linux, glibc 2.35 or later, THP in
/// "madvise" mode, the tunable not already set, MESHDENOISE_HUGE_PAGES not "0", no LD_PRELOAD
/// (valgrind, heaptrack or another allocator keep the process as started). In the restarted process it
/// restores the caller's GLIBC_TUNABLES (child processes see the caller's environment) and
/// returns. Returns without restarting wherever any of that does not hold or execv fails.
void restart_with_huge_page_malloc(char** argv);

/// Whether this process runs with glibc.malloc.hugetlb=1 from restart_with_huge_page_malloc
/// (for the benchmarks' header lines).
bool huge_page_malloc_active();
/// "huge pages (glibc.malloc.hugetlb=1)" or "4 KiB pages", by huge_page_malloc_active().
const char* heap_pages();

}  // namespace meshdenoise::tools
