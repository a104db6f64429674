// The thread governor's choices (thread_governor.hpp), fed synthetic step times: it must pick
// the fastest count, prefer fewer threads within its margin, lengthen its runs while its choice
// holds, notice a change of load within one run, and leave rebuild steps untimed.
#include <graintrace/dem/thread_governor.hpp>

#include <gtest/gtest.h>

#include <functional>
#include <vector>

namespace {
using graintrace::dem::ThreadGovernor;
using graintrace::dem::ThreadGovernorSettings;

ThreadGovernorSettings small() {
  ThreadGovernorSettings s;
  s.settle_steps = 2;
  s.trial_steps = 10;
  s.run_steps = 40;
  s.max_run_steps = 160;
  s.margin = 0.03;
  return s;
}

// Step `count` times; each step's time is cost(threads) and it is comparable unless
// rebuild(step) says otherwise. Returns the steps run on one thread.
std::int64_t drive(ThreadGovernor& g, int count, const std::function<double(int)>& cost,
                   const std::function<bool(int)>& rebuild = [](int) { return false; }) {
  const std::int64_t before = g.steps_on_one();
  for (int k = 0; k < count; ++k) g.record(rebuild(k) ? 50e-3 : cost(g.threads()), !rebuild(k));
  return g.steps_on_one() - before;
}
}  // namespace

TEST(ThreadGovernor, IdleMachineRunsOnAllThreadsBetweenShortTrials) {
  ThreadGovernor g(2, small());
  EXPECT_EQ(g.threads(), 2);  // a trial starts on all threads
  const std::int64_t on_one = drive(g, 2000, [](int t) { return t == 2 ? 0.7e-3 : 1.0e-3; });
  // Trials of 12 + 12 steps, runs of 40, 80, then 160: trials end at steps 24, 88, 192, then
  // every 184 steps, the twelfth at 1848. Each puts 12 steps on one thread, the runs none.
  EXPECT_EQ(g.trials(), 12);
  EXPECT_EQ(on_one, 12 * 12);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_DOUBLE_EQ(g.last_mean(0), 0.7e-3);
  EXPECT_DOUBLE_EQ(g.last_mean(1), 1.0e-3);
}

TEST(ThreadGovernor, BusyMachineRunsOnOneThread) {
  ThreadGovernor g(2, small());
  const std::int64_t on_one = drive(g, 2000, [](int t) { return t == 2 ? 2.0e-3 : 1.0e-3; });
  EXPECT_GT(static_cast<double>(on_one) / 2000.0, 0.85);
}

TEST(ThreadGovernor, WithinTheMarginOneThreadIsChosen) {
  ThreadGovernor g(2, small());
  (void)drive(g, 24, [](int t) { return t == 2 ? 0.98e-3 : 1.0e-3; });  // one trial: 12 + 12 steps
  EXPECT_EQ(g.trials(), 1);
  EXPECT_EQ(g.threads(), 1);
  ThreadGovernor h(2, small());
  (void)drive(h, 24, [](int t) { return t == 2 ? 0.96e-3 : 1.0e-3; });
  EXPECT_EQ(h.threads(), 2);
}

TEST(ThreadGovernor, RunsLengthenWhileTheChoiceHoldsAndShortenWhenItChanges) {
  ThreadGovernor g(2, small());
  bool busy = false;
  auto cost = [&](int t) { return t == 2 ? (busy ? 2.0e-3 : 0.7e-3) : 1.0e-3; };
  // Trials of 24 steps; runs 40, 80, 160, 160: the fourth trial ends at 4 x 24 + 40 + 80 + 160.
  (void)drive(g, 4 * 24 + 40 + 80 + 160, cost);
  EXPECT_EQ(g.trials(), 4);
  EXPECT_EQ(g.threads(), 2);
  // Load arrives: within one longest run and a trial, one thread is chosen.
  busy = true;
  (void)drive(g, 160 + 24, cost);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_DOUBLE_EQ(g.last_mean(0), 2.0e-3);
}

TEST(ThreadGovernor, RebuildStepsAreNotTimed) {
  ThreadGovernor g(2, small());
  // Every third step "rebuilds" and costs 50 ms on either count; untimed, it must not sway the choice.
  (void)drive(g, 200, [](int t) { return t == 2 ? 0.7e-3 : 1.0e-3; }, [](int k) { return k % 3 == 0; });
  EXPECT_GE(g.trials(), 1);
  EXPECT_DOUBLE_EQ(g.last_mean(0), 0.7e-3);
}

TEST(ThreadGovernor, OneThreadGivenNeverTrials) {
  ThreadGovernor g(1, small());
  (void)drive(g, 1000, [](int) { return 1.0e-3; });
  EXPECT_EQ(g.trials(), 0);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_EQ(g.steps_on_one(), 1000);
}

TEST(ThreadGovernor, ManyThreadsTryTheHalvesAndTakeTheFastest) {
  ThreadGovernor g(8, small());
  EXPECT_EQ(g.candidates(), (std::vector<int>{8, 4, 2, 1}));
  // Beside other work: 8 threads collide, 4 are fastest, 2 are nearly as fast (within 3 %), 1 is slow.
  auto cost = [](int t) { return t == 8 ? 3.0e-3 : t == 4 ? 1.0e-3 : t == 2 ? 1.02e-3 : 4.0e-3; };
  (void)drive(g, 4 * 12, cost);  // one trial: 12 steps on each count
  EXPECT_EQ(g.trials(), 1);
  EXPECT_EQ(g.threads(), 2);  // within the margin of 4: the fewer threads
  ThreadGovernor h(7, small());
  EXPECT_EQ(h.candidates(), (std::vector<int>{7, 4, 2, 1}));
  (void)drive(h, 4 * 12, [](int t) { return 1.0e-3 * (1.0 + 1.0 / t); });  // more threads, faster
  EXPECT_EQ(h.threads(), 7);
}
