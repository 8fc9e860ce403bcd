// A guard for the library's OpenMP threads against contended cores (private header).
//
// Why: the parallel loops meet at barriers, so when another process holds one of the cores,
// every pass waits for the preempted thread (measured: docs/results/performance.md, the row of
// a169ce9, 8809b4c, 288ec6c). Every result is bitwise independent of the thread count (sums over
// fixed blocks), so the count may change between iterations without changing a result.
//
// Signal: the kernel's run-queue wait of our tasks (field 2 of /proc/self/task/<tid>/schedstat,
// ns), summed over the process's tasks, per ns of wall time between two checks: the mean number
// of our threads that were runnable but waited for a core. ThreadBudget::step(), called at a
// serial point once per outer iteration, drops by that many threads (rounded up, at least to
// one) when it exceeds contended_share over a window of at least window_ns, and probes the full
// count again after 4, 8, 16 ... steps (doubling while contention is still found), so a
// competitor that has finished is noticed. The caller's omp_get_max_threads() is restored on
// destruction. A guard that ends reduced leaves a note for the next one (ASO's, then the vertex
// update's), which starts reduced as much and probes after 4 steps. The note is process-wide, a
// hint only: calls on other user threads read it too. Where the signal cannot be read (no
// /proc/self/task, no schedstat) the guard does nothing. The threshold was measured on 2 cores.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

namespace meshdenoise::detail {

/// What the guard measures, injectable for tests: a monotonic clock and the cumulative run-queue
/// wait of the process's tasks, both in ns; wait_ns returns nullopt when it cannot be read.
struct ThreadBudgetSignal {
  std::function<std::int64_t()> wall_ns;
  std::function<std::optional<std::int64_t>()> wait_ns;
};

/// The process's signal: std::chrono::steady_clock, and the sum of field 2 of
/// /proc/self/task/*/schedstat.
ThreadBudgetSignal process_signal();
/// One read of that sum (nullopt where unreadable).
std::optional<std::int64_t> process_wait_ns();

struct ThreadBudgetSettings {
  /// Waiting threads per wall ns above which the cores count as contended. Measured with
  /// bench/contention_signal beside 2-thread ASO runs on bunny-0.2 (69K faces, cad; 2 cores;
  /// windows of >= 20 ms): idle, median 0.002, largest 0.03-0.11 per run; one busy loop beside
  /// it, median 0.53, smallest 0.14-0.17; two, median 1.0, smallest 0.5. 0.25 is twice the
  /// largest idle window and half the median with one competitor; a contended window below it
  /// only delays the drop by a window.
  double contended_share = 0.25;
  /// Shortest window a decision is taken on (a few scheduler slices): shorter steps accumulate.
  std::int64_t window_ns = 20'000'000;
  int first_probe = 4;  ///< steps reduced before the first probe of the full count
  int last_probe = 64;  ///< the doubling stops here
  /// Read and leave the note for the next guard (of the last contended end, in wall_ns); off
  /// for guards on a clock of their own (tests).
  bool share_note = true;
  /// A note older than this is ignored.
  std::int64_t note_ns = 1'000'000'000;
};

class ThreadBudget {
 public:
  /// The process's signal and the default settings (or the test override, if one is set).
  ThreadBudget();
  ThreadBudget(ThreadBudgetSignal signal, ThreadBudgetSettings settings);
  ~ThreadBudget();
  ThreadBudget(const ThreadBudget&) = delete;
  ThreadBudget& operator=(const ThreadBudget&) = delete;

  /// At a serial point, once per outer iteration: may change omp_set_num_threads. Construct the
  /// guard before the loop's setup, where a note lets it start reduced at once, unless the
  /// setup depends on the thread count (L0's system matrix).
  void step();

  /// The count the caller had (and gets back).
  int caller_threads() const { return caller_; }
  /// False when the guard does nothing (one thread, inside a parallel region, no signal).
  bool active() const { return active_; }
  /// Drops to fewer threads so far (for tests and profiles).
  int drops() const { return drops_; }

 private:
  enum class State { Full, Reduced, Probe };
  void stop();  // the signal became unreadable: back to the caller's count, inactive
  void drop(std::int64_t now, int backoff, int threads);

  ThreadBudgetSignal signal_;
  ThreadBudgetSettings settings_;
  int caller_ = 1;
  bool active_ = false;
  State state_ = State::Full;
  std::int64_t window_wall_ = 0, window_wait_ = 0;  // at the start of the current window
  int reduced_ = 1;    // the thread count while reduced
  int backoff_ = 0;    // steps reduced before the next probe
  int countdown_ = 0;  // steps left reduced
  int drops_ = 0;
};

/// Tests only: every ThreadBudget() built while set uses this signal and these settings
/// (reset with nullopt). Not thread-safe; set it around the call under test.
struct ThreadBudgetOverride {
  ThreadBudgetSignal signal;
  ThreadBudgetSettings settings;
};
void set_thread_budget_override(std::optional<ThreadBudgetOverride> o);

/// Tests only: sets the override for its lifetime; the default one turns the guard off (no
/// signal), for tests whose runs must use exactly the thread count they set.
class ScopedThreadBudgetOverride {
 public:
  explicit ScopedThreadBudgetOverride(
      ThreadBudgetOverride o = {{[] { return std::int64_t{0}; },
                                 [] { return std::optional<std::int64_t>(); }},
                                {}}) {
    set_thread_budget_override(std::move(o));
  }
  ~ScopedThreadBudgetOverride() { set_thread_budget_override(std::nullopt); }
  ScopedThreadBudgetOverride(const ScopedThreadBudgetOverride&) = delete;
  ScopedThreadBudgetOverride& operator=(const ScopedThreadBudgetOverride&) = delete;
};

}  // namespace meshdenoise::detail
