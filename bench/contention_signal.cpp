// What the thread guard's signal (src/thread_budget.h) reads beside a denoise() run, and what one
// read of it costs; the numbers behind ThreadBudgetSettings::contended_share.
//   contention_signal MESH [--preset cad|smooth] [--window-ms W] [--guard]
// Runs ASO (the preset, default cad) with its vertex update on the current OpenMP threads, with
// the guard off unless --guard; after every iteration it reads the summed run-queue wait of the
// process's tasks, and prints, per window of at least W ms (default 20): the share (waiting
// threads per wall ns). Then the thread count seen after each iteration (the guard steps after
// the progress callback), then the shares' minimum, median and maximum, the run's seconds, and
// the cost of one process_wait_ns() in microseconds (mean of 2000 reads) and of one step() of a
// guard in nanoseconds. Start competitors
// (e.g. `sh -c 'while :; do :; done'`) beside it to see the contended values.
#include <omp.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "meshdenoise/denoise.h"
#include "meshdenoise/io.h"
#include "meshdenoise/methods.h"
#include "../src/thread_budget.h"

using namespace meshdenoise;

namespace {

std::int64_t now_ns() { return detail::process_signal().wall_ns(); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: contention_signal MESH [--preset P] [--window-ms W] [--guard]\n");
    return 2;
  }
  std::string preset = "cad";
  double window_ms = 20;
  bool guard = false;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--preset") && i + 1 < argc) preset = argv[++i];
    else if (!std::strcmp(argv[i], "--window-ms") && i + 1 < argc) window_ms = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--guard")) guard = true;
    else {
      std::fprintf(stderr, "contention_signal: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  if (!detail::process_wait_ns()) {
    std::fprintf(stderr, "contention_signal: /proc/self/task/*/schedstat is not readable\n");
    return 1;
  }
  const TriMesh mesh = read_mesh(argv[1]);
  if (!guard) {
    detail::ThreadBudgetSettings off;
    off.contended_share = std::numeric_limits<double>::infinity();
    detail::set_thread_budget_override(detail::ThreadBudgetOverride{detail::process_signal(), off});
  }
  const std::int64_t window = static_cast<std::int64_t>(window_ms * 1e6);
  std::vector<double> shares;
  std::string counts;  // the thread count after each iteration, per stage
  std::string_view stage;
  std::int64_t wall0 = now_ns(), wait0 = *detail::process_wait_ns();
  const ProgressCallback record = [&](const Progress& p) {
    if (p.stage != stage) counts += (counts.empty() ? "" : " ") + std::string(p.stage) + ":";
    stage = p.stage;
    counts += std::to_string(omp_get_max_threads());
    const std::int64_t wall = now_ns();
    if (wall - wall0 < window) return;
    const std::int64_t wait = *detail::process_wait_ns();
    shares.push_back(static_cast<double>(wait - wait0) / static_cast<double>(wall - wall0));
    wall0 = wall;
    wait0 = wait;
  };
  const auto start = std::chrono::steady_clock::now();
  denoise(mesh, method_defaults("aso", preset), record);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  detail::set_thread_budget_override(std::nullopt);

  std::printf("threads %d, %zu windows of >= %.0f ms, shares:", omp_get_max_threads(), shares.size(),
              window_ms);
  for (double s : shares) std::printf(" %.3f", s);
  std::printf("\n");
  if (!shares.empty()) {
    std::vector<double> sorted = shares;
    std::sort(sorted.begin(), sorted.end());
    std::printf("min %.3f median %.3f max %.3f\n", sorted.front(), sorted[sorted.size() / 2],
                sorted.back());
  }
  std::printf("thread count after each iteration (before the guard's step) %s\n", counts.c_str());
  std::printf("seconds %.3f\n", seconds);
  constexpr int kReads = 2000;
  const std::int64_t t0 = now_ns();
  std::int64_t sink = 0;
  for (int i = 0; i < kReads; ++i) sink += *detail::process_wait_ns();
  std::printf("one read: %.2f us (%lld)\n", static_cast<double>(now_ns() - t0) / kReads / 1e3,
              static_cast<long long>(sink % 10));
  // step() of an active guard on two threads: a clock read, and a read of the signal once a
  // window has passed (the guard may drop, if the cores are busy; it restores the count).
  if (omp_get_max_threads() > 1) {
    constexpr int kSteps = 1000000;
    detail::ThreadBudget budget(detail::process_signal(), detail::ThreadBudgetSettings{});
    const std::int64_t s0 = now_ns();
    for (int i = 0; i < kSteps; ++i) budget.step();
    std::printf("one step(): %.1f ns (mean of %d, %d drops)\n",
                static_cast<double>(now_ns() - s0) / kSteps, kSteps, budget.drops());
  }
  return 0;
}
