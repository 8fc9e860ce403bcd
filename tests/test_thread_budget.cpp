// The thread guard (src/thread_budget.h): its state machine driven by an injected signal (drop
// to one thread on contention, probes at doubling intervals, the caller's count back on
// destruction and on exceptions), and runs whose guard is forced to switch the thread count
// every iteration, which must give the bits of plain runs.
#include <gtest/gtest.h>

#include <omp.h>
#include <algorithm>
#include <memory>
#include <string>
#include <tuple>
#include <stdexcept>
#include <utility>
#include <vector>

#include "meshdenoise/aso.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/l0.h"
#include "meshdenoise/rhm.h"
#include "meshdenoise/bilateral.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/vertex_update.h"
#include "test_support.h"

#include "../src/cholmod_factor.h"
#include "../src/spd_solver.h"
#include "../src/thread_budget.h"

using namespace meshdenoise;
using detail::ThreadBudget;
using detail::ThreadBudgetSettings;
using detail::ThreadBudgetSignal;

namespace {

using Threads = test::ScopedThreads;

// A clock and a wait sum the test moves by hand.
struct FakeSignal {
  std::int64_t wall = 0, wait = 0;
  bool readable = true;
  ThreadBudgetSignal signal() {
    return {[this] { return wall; },
            [this]() -> std::optional<std::int64_t> {
              if (!readable) return std::nullopt;
              return wait;
            }};
  }
  // One iteration of 1000 ns; contended: 600 ns of waiting (share 0.6), else 10 (0.01).
  void iteration(ThreadBudget& b, bool contended) {
    wall += 1000;
    wait += contended ? 600 : 10;
    b.step();
  }
};

ThreadBudgetSettings settings(std::int64_t window_ns = 0) {
  ThreadBudgetSettings s;
  s.contended_share = 0.25;
  s.window_ns = window_ns;
  s.first_probe = 4;
  s.last_probe = 16;
  s.share_note = false;
  return s;
}

// The thread count after each of `pattern`'s iterations (true: contended).
std::vector<int> counts(FakeSignal& f, ThreadBudget& b, const std::vector<bool>& pattern) {
  std::vector<int> out;
  for (bool c : pattern) {
    f.iteration(b, c);
    out.push_back(omp_get_max_threads());
  }
  return out;
}

}  // namespace

TEST(ThreadBudget, IdleKeepsTheThreads) {
  Threads t(2);
  FakeSignal f;
  ThreadBudget b(f.signal(), settings());
  EXPECT_TRUE(b.active());
  EXPECT_EQ(counts(f, b, std::vector<bool>(50, false)), std::vector<int>(50, 2));
  EXPECT_EQ(b.drops(), 0);
}

TEST(ThreadBudget, DropsAndProbesAtDoublingIntervals) {
  Threads t(2);
  FakeSignal f;
  ThreadBudget b(f.signal(), settings());
  // Contended throughout: drop, 4 iterations on one thread, probe (one iteration on two), drop,
  // 8 on one, probe, 16, probe, 16 (last_probe), probe.
  std::vector<int> expected = {2, 1};
  for (int backoff : {4, 8, 16, 16}) {
    expected.insert(expected.end(), static_cast<size_t>(backoff) - 1, 1);
    expected.push_back(2);  // the probe's iteration runs on two
    expected.push_back(1);  // and finds contention
  }
  std::vector<bool> pattern(expected.size(), true);
  pattern[0] = false;
  EXPECT_EQ(counts(f, b, pattern), expected);
  EXPECT_EQ(b.drops(), 5);
}

TEST(ThreadBudget, ProbeFindsTheCompetitorGoneAndTheBackoffRestarts) {
  Threads t(2);
  FakeSignal f;
  ThreadBudget b(f.signal(), settings());
  // Drop; probe after 4 (on one thread, contention or not is not seen); the probe's iteration
  // is contended: 8 now.
  EXPECT_EQ(counts(f, b, {true, false, false, false, false, true}),
            (std::vector<int>{1, 1, 1, 1, 2, 1}));
  // The competitor ends: the probe after 8 finds the cores free and stays on two.
  EXPECT_EQ(counts(f, b, std::vector<bool>(8, false)), (std::vector<int>{1, 1, 1, 1, 1, 1, 1, 2}));
  EXPECT_EQ(counts(f, b, {false, false, false}), (std::vector<int>{2, 2, 2}));
  // A new contention starts the backoff at 4 again.
  EXPECT_EQ(counts(f, b, {true, true, true, true, true}), (std::vector<int>{1, 1, 1, 1, 2}));
  EXPECT_EQ(b.drops(), 3);
}

TEST(ThreadBudget, ShortStepsAccumulateToAWindow) {
  Threads t(2);
  FakeSignal f;
  ThreadBudget b(f.signal(), settings(2500));
  // Iterations of 1000 ns: the first decision after three, over all three.
  EXPECT_EQ(counts(f, b, {true, true, true}), (std::vector<int>{2, 2, 1}));
  // On one thread: at least 4 steps and 4 windows (10000 ns) before the probe.
  EXPECT_EQ(counts(f, b, std::vector<bool>(10, true)),
            (std::vector<int>{1, 1, 1, 1, 1, 1, 1, 1, 1, 2}));
  // A window mixing contended and idle iterations: 1210 / 3000 > 0.25.
  EXPECT_EQ(counts(f, b, {true, true, false}), (std::vector<int>{2, 2, 1}));
}

TEST(ThreadBudget, WaitBelowTheThresholdIsNotContention) {
  Threads t(2);
  FakeSignal f;
  ThreadBudget b(f.signal(), settings());
  for (int i = 0; i < 20; ++i) {
    f.wall += 1000;
    f.wait += 250;  // share 0.25: not above
    b.step();
    EXPECT_EQ(omp_get_max_threads(), 2);
  }
  f.wall += 1000;
  f.wait += 251;
  b.step();
  EXPECT_EQ(omp_get_max_threads(), 1);
}

TEST(ThreadBudget, RestoresTheCallersCount) {
  Threads t(3);
  FakeSignal f;
  {
    ThreadBudget b(f.signal(), settings());
    EXPECT_EQ(b.caller_threads(), 3);
    f.iteration(b, true);
    EXPECT_EQ(omp_get_max_threads(), 2);  // 0.6 threads waited: one fewer
  }
  EXPECT_EQ(omp_get_max_threads(), 3);
  {  // probing when destroyed: already the caller's
    ThreadBudget b(f.signal(), settings());
    counts(f, b, {true, true, true, true, true});
    EXPECT_EQ(omp_get_max_threads(), 3);
  }
  EXPECT_EQ(omp_get_max_threads(), 3);
}

// A guard drops as many threads as waited on average (rounded up), not all but one: one busy
// process beside an 8-thread run costs it one thread.
TEST(ThreadBudget, DropsAsManyThreadsAsWaited) {
  Threads t(8);
  for (const auto& [wait, expected] : std::vector<std::pair<int, int>>{
           {251, 7}, {1000, 7}, {1001, 6}, {2500, 5}, {7000, 1}, {9000, 1}}) {
    FakeSignal f;
    ThreadBudget b(f.signal(), settings());
    f.wall += 1000;
    f.wait += wait;
    b.step();
    EXPECT_EQ(omp_get_max_threads(), expected) << wait << " ns waited per 1000";
    for (int i = 0; i < 3; ++i) f.iteration(b, true);  // reduced, no probe yet
    EXPECT_EQ(omp_get_max_threads(), expected);
    f.iteration(b, false);  // the probe after 4 steps: the caller's count again
    EXPECT_EQ(omp_get_max_threads(), 8);
  }
  EXPECT_EQ(omp_get_max_threads(), 8);
}

TEST(ThreadBudget, RestoresTheCallersCountOnException) {
  Threads t(2);
  FakeSignal f;
  try {
    ThreadBudget b(f.signal(), settings());
    f.iteration(b, true);
    ASSERT_EQ(omp_get_max_threads(), 1);
    throw std::runtime_error("cancelled");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(omp_get_max_threads(), 2);
}

TEST(ThreadBudget, DoesNothingOnOneThreadInParallelOrWithoutSignal) {
  FakeSignal f;
  {
    Threads t(1);
    ThreadBudget b(f.signal(), settings());
    EXPECT_FALSE(b.active());
    f.iteration(b, true);
    EXPECT_EQ(omp_get_max_threads(), 1);
  }
  {
    Threads t(2);
    f.readable = false;
    ThreadBudget b(f.signal(), settings());
    EXPECT_FALSE(b.active());
    f.iteration(b, true);
    EXPECT_EQ(omp_get_max_threads(), 2);
    f.readable = true;
  }
  {
    Threads t(2);
    bool active = true;
#pragma omp parallel num_threads(2)
    {
#pragma omp single
      {
        ThreadBudget b(f.signal(), settings());
        active = b.active();
      }
    }
    EXPECT_FALSE(active);
  }
}

TEST(ThreadBudget, SignalLostOnOneThreadRestoresAndStops) {
  Threads t(2);
  FakeSignal f;
  ThreadBudget b(f.signal(), settings());
  f.iteration(b, true);
  ASSERT_EQ(omp_get_max_threads(), 1);
  f.readable = false;
  counts(f, b, {true, true, true, true});  // the probe finds no signal
  EXPECT_EQ(omp_get_max_threads(), 2);
  EXPECT_FALSE(b.active());
  f.readable = true;
  f.iteration(b, true);
  EXPECT_EQ(omp_get_max_threads(), 2);
}

TEST(ThreadBudget, AGuardEndingOnOneThreadStartsTheNextOnOne) {
  Threads t(2);
  FakeSignal f;
  ThreadBudgetSettings s = settings();
  s.share_note = true;
  s.note_ns = 5000;
  {
    ThreadBudget b(f.signal(), s);
    EXPECT_EQ(b.drops(), 0);
    f.iteration(b, true);
    ASSERT_EQ(omp_get_max_threads(), 1);
  }
  ASSERT_EQ(omp_get_max_threads(), 2);
  f.wall += 1000;
  {
    ThreadBudget b(f.signal(), s);  // on one thread from the start, probe after 4
    EXPECT_EQ(b.drops(), 1);
    EXPECT_EQ(omp_get_max_threads(), 1);
    EXPECT_EQ(counts(f, b, {false, false, false, false, false, false}),
              (std::vector<int>{1, 1, 1, 2, 2, 2}));
  }  // ends on two: no note
  {
    ThreadBudget b(f.signal(), s);
    EXPECT_EQ(omp_get_max_threads(), 2);
    f.iteration(b, true);
  }
  f.wall += 6000;  // a note older than note_ns is ignored
  {
    ThreadBudget b(f.signal(), s);
    EXPECT_EQ(omp_get_max_threads(), 2);
    EXPECT_EQ(b.drops(), 0);
  }
}

#if defined(__linux__)
// The process's own signal: readable here (the guard is meant for Linux), and a cumulative sum.
TEST(ThreadBudget, ProcessSignalIsCumulative) {
  const std::optional<std::int64_t> a = detail::process_wait_ns();
  if (!a) GTEST_SKIP() << "no /proc/self/task/*/schedstat here: the guard is off";
  EXPECT_GE(*a, 0);
  const std::optional<std::int64_t> b = detail::process_wait_ns();
  ASSERT_TRUE(b.has_value());
  EXPECT_GE(*b, *a);
}
#endif

namespace {

// An override under which every guard the library builds sees contention on every check and
// probes after one step: the thread count alternates between 1 and the caller's each iteration.
detail::ThreadBudgetOverride forced_switching() {
  auto ticks = std::make_shared<std::int64_t>(0);
  ThreadBudgetSignal s{[ticks] { return *ticks += 1000; },
                       [ticks]() -> std::optional<std::int64_t> { return *ticks * 4; }};
  ThreadBudgetSettings st;
  st.window_ns = 0;
  st.first_probe = 1;
  st.last_probe = 1;
  st.share_note = false;
  return {s, st};
}

// f(counts) plainly on two threads (the guard off: the machine may be busy), and with forced
// switching; `counts` collects the thread count seen by the progress callback, to check the
// switching happened.
template <class Fn>
auto plain_and_switching(Fn&& f) {
  Threads t(2);
  std::vector<int> plain_counts, switching_counts;
  auto plain = [&] {
    detail::ScopedThreadBudgetOverride off;
    return f(plain_counts);
  }();
  detail::ScopedThreadBudgetOverride forced(forced_switching());
  auto switching = f(switching_counts);
  EXPECT_EQ(omp_get_max_threads(), 2);  // restored after the run
  EXPECT_TRUE(std::find(plain_counts.begin(), plain_counts.end(), 1) == plain_counts.end());
  EXPECT_TRUE(std::find(switching_counts.begin(), switching_counts.end(), 1) !=
              switching_counts.end());
  EXPECT_TRUE(std::find(switching_counts.begin(), switching_counts.end(), 2) !=
              switching_counts.end());
  return std::make_pair(plain, switching);
}

// Records the thread count at each progress call of `stage` (every stage when empty).
ProgressCallback recording(std::vector<int>& counts, std::string stage = {}) {
  return [&counts, stage](const Progress& p) {
    if (stage.empty() || p.stage == stage) counts.push_back(omp_get_max_threads());
  };
}

}  // namespace

// ASO with its vertex update through denoise(): 20480 faces (the N-step's row-parallel CG) and
// 5120 faces (its columns over the threads).
TEST(ThreadBudget, SwitchingAsoRunsGiveTheSameBits) {
  for (int subdivisions : {5, 4}) {
    const TriMesh m = test::with_noise(icosphere(subdivisions), 11, 0.3);
    EXPECT_EQ(m.F.rows() >= detail::SpdSolver::kRowParallelRows, subdivisions == 5);
    AsoOptions o = AsoOptions::preset("cad");
    o.iterations = 12;
    o.vertex.iterations = 6;
    for (const char* stage : {"normals", "vertices"}) {  // each stage seen switching
      const auto [plain, switching] = plain_and_switching([&](std::vector<int>& c) {
        const DenoiseResult r = denoise(m, o, recording(c, stage));
        return std::make_pair(r.V, r.normals);
      });
      EXPECT_TRUE(plain.first == switching.first) << subdivisions;
      EXPECT_TRUE(plain.second == switching.second) << subdivisions;
      EXPECT_FALSE(plain.first == m.V);
    }
  }
}

TEST(ThreadBudget, SwitchingOtherMethodsGiveTheSameBits) {
  const TriMesh m = test::with_noise(icosphere(4), 7, 0.3);
  const Topology topo = build_topology(m.F, static_cast<int>(m.V.rows()));
  RhmOptions rhm;
  rhm.iterations = 6;
  L0Options l0;
  l0.beta_max = 1;
  BnfLocalOptions local;
  local.iterations = 5;
  // One run per method, so each is seen switching on its own.
  auto same = [&](auto&& f) {
    const auto [plain, switching] = plain_and_switching(f);
    return plain == switching;
  };
  EXPECT_TRUE(same([&](std::vector<int>& c) {
    return rhm_denoise(m.V, m.F, topo, rhm, recording(c)).V;
  }));
  EXPECT_TRUE(same([&](std::vector<int>& c) {
    return l0_denoise(m.V, m.F, topo, l0, recording(c)).V;
  }));
  EXPECT_TRUE(same([&](std::vector<int>& c) {
    return bnf_local_filter_normals(m.V, m.F, topo, local, recording(c)).normals;
  }));
  EXPECT_TRUE(same([&](std::vector<int>& c) {
    return bnf_global_filter_normals(m.V, m.F, topo, BnfGlobalOptions{}, recording(c)).normals;
  }));
}

// The vertex update's solves on subtrees of the elimination tree (two threads, from
// CholmodFactor::kParallelSolveRows rows) alternating with CHOLMOD's own (one thread).
TEST(ThreadBudget, SwitchingSubtreeSolvesGiveTheSameBits) {
  const test::VertexUpdateCase k = test::subtree_solve_case();
  ASSERT_GE(k.mesh.V.rows(), detail::CholmodFactor::kParallelSolveRows);
  VertexUpdateOptions o;
  o.iterations = 4;
  const auto [plain, switching] = plain_and_switching([&](std::vector<int>& c) {
    return update_vertices(k.mesh.V, k.mesh.F, k.topo, k.targets, o, recording(c)).V;
  });
  EXPECT_TRUE(plain == switching);
}
