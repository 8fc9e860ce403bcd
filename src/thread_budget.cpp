#include "thread_budget.h"

#include <omp.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <string_view>
#include <utility>

#if defined(__linux__)
#include <dirent.h>
#include <fcntl.h>
#include <unistd.h>
#endif

namespace meshdenoise::detail {
namespace {

std::optional<ThreadBudgetOverride>& override_slot() {
  static std::optional<ThreadBudgetOverride> slot;
  return slot;
}

// The wall_ns at which the last guard ended reduced, or kNoNote. Only a hint (guards on other
// user threads may race on it, and the two atomics may pair up wrongly), so relaxed order.
constexpr std::int64_t kNoNote = std::numeric_limits<std::int64_t>::min();
std::atomic<std::int64_t> contended_note{kNoNote};
std::atomic<int> note_short{1};  // threads the last contended guard ran without

}  // namespace

std::optional<std::int64_t> process_wait_ns() {
#if defined(__linux__)
  DIR* dir = opendir("/proc/self/task");
  if (!dir) return std::nullopt;
  const int dfd = dirfd(dir);
  std::int64_t sum = 0;
  bool any = false;
  char path[64], buf[128];
  while (const dirent* e = readdir(dir)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    const std::string_view name(e->d_name);
    if (name.size() + sizeof("/schedstat") > sizeof(path)) continue;
    std::copy(name.begin(), name.end(), path);
    std::copy_n("/schedstat", sizeof("/schedstat"), path + name.size());
    const int fd = openat(dfd, path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;  // a task that has just exited, or no schedstat
    const ssize_t n = read(fd, buf, sizeof(buf) - 1);
    close(fd);
    if (n <= 0) continue;
    buf[n] = '\0';
    // "<ns on cpu> <ns waiting on a run queue> <timeslices>"
    char* end = nullptr;
    std::strtoll(buf, &end, 10);
    if (end == buf) continue;
    char* end2 = nullptr;
    const long long wait = std::strtoll(end, &end2, 10);
    if (end2 == end) continue;
    sum += wait;
    any = true;
  }
  closedir(dir);
  if (!any) return std::nullopt;
  return sum;
#else
  return std::nullopt;
#endif
}

ThreadBudgetSignal process_signal() {
  return {[] {
            return static_cast<std::int64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                 std::chrono::steady_clock::now().time_since_epoch())
                                                 .count());
          },
          [] { return process_wait_ns(); }};
}

void set_thread_budget_override(std::optional<ThreadBudgetOverride> o) {
  override_slot() = std::move(o);
}

ThreadBudget::ThreadBudget()
    : ThreadBudget(override_slot() ? override_slot()->signal : process_signal(),
                   override_slot() ? override_slot()->settings : ThreadBudgetSettings{}) {}

ThreadBudget::ThreadBudget(ThreadBudgetSignal signal, ThreadBudgetSettings settings)
    : signal_(std::move(signal)), settings_(settings), caller_(omp_get_max_threads()) {
  if (caller_ < 2 || omp_in_parallel()) return;
  const std::optional<std::int64_t> wait = signal_.wait_ns();
  if (!wait) return;
  active_ = true;
  window_wall_ = signal_.wall_ns();
  window_wait_ = *wait;
  if (settings_.share_note) {
    const std::int64_t note = contended_note.load(std::memory_order_relaxed);
    if (note != kNoNote && window_wall_ >= note && window_wall_ - note <= settings_.note_ns)
      drop(window_wall_, settings_.first_probe,
           std::max(1, caller_ - note_short.load(std::memory_order_relaxed)));
  }
}

ThreadBudget::~ThreadBudget() {
  if (!active_) return;
  if (settings_.share_note) {
    if (state_ == State::Reduced) note_short.store(caller_ - reduced_, std::memory_order_relaxed);
    contended_note.store(state_ == State::Reduced ? signal_.wall_ns() : kNoNote,
                         std::memory_order_relaxed);
  }
  if (state_ == State::Reduced) omp_set_num_threads(caller_);
}

void ThreadBudget::drop(std::int64_t now, int backoff, int threads) {
  backoff_ = backoff;
  countdown_ = backoff;
  state_ = State::Reduced;
  reduced_ = threads;
  window_wall_ = now;
  ++drops_;
  omp_set_num_threads(threads);
}

void ThreadBudget::step() {
  if (!active_) return;
  const std::int64_t now = signal_.wall_ns();
  if (state_ == State::Reduced) {
    // Probe after `backoff_` steps and as many windows of time, whichever is later (short steps
    // would otherwise spend most of their time in probes).
    if (--countdown_ > 0 || now - window_wall_ < backoff_ * settings_.window_ns) return;
    const std::optional<std::int64_t> wait = signal_.wait_ns();
    if (!wait) return stop();
    omp_set_num_threads(caller_);
    state_ = State::Probe;
    window_wall_ = now;
    window_wait_ = *wait;
    return;
  }
  const std::int64_t span = now - window_wall_;
  if (span < settings_.window_ns) return;
  const std::optional<std::int64_t> wait = signal_.wait_ns();
  if (!wait) return stop();
  // A task that exits takes its wait with it: the sum can fall.
  const double share = static_cast<double>(std::max<std::int64_t>(0, *wait - window_wait_)) /
                       static_cast<double>(std::max<std::int64_t>(1, span));
  window_wall_ = now;
  window_wait_ = *wait;
  if (share > settings_.contended_share) {
    // As many threads fewer as waited on average: one busy process beside an 8-thread run
    // costs it one thread, not seven.
    const int short_by = static_cast<int>(std::ceil(share));
    drop(now,
         state_ == State::Probe ? std::min(2 * backoff_, settings_.last_probe)
                                : settings_.first_probe,
         std::max(1, caller_ - short_by));
  } else {
    state_ = State::Full;
  }
}

void ThreadBudget::stop() {
  if (state_ == State::Reduced) omp_set_num_threads(caller_);
  active_ = false;
}

}  // namespace meshdenoise::detail
