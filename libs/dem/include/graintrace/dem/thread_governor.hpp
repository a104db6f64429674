// Which thread count the next step runs on: all the threads the stage was given, or one,
// whichever steps faster on this machine now, found by timing both while the run goes on.
//
// Why: the results do not depend on the thread count (tests/dem/test_determinism.cpp), so the
// count is free to change between steps. On an idle machine all threads win; beside another
// busy process, one thread sharing its core slows every barrier of the step and one thread
// alone wins (bench/results/2026-12-17-thread-ranges.md, 2026-12-17-thread-governor.md). No
// fixed choice is right for both, and a user's load changes during a long stage.
//
// How: a trial times `trial_steps` steps on all threads, then as many on one (after
// `settle_steps` untimed steps each, which pay for the switch), and the faster runs on for
// `run_steps`. All threads must beat one by `margin` (a tie goes to one thread, which leaves
// the other core to whoever else is working). The run doubles, up to `max_run_steps`, while
// trials keep choosing the same count, and drops back to `run_steps` when they change their
// mind; so an idle machine pays at most trial_steps of the slower count every max_run_steps.
// Steps that rebuild the neighbour list (serial, the same on any count) are not timed.
#pragma once
#include <algorithm>
#include <cstdint>

namespace graintrace::dem {

struct ThreadGovernorSettings {
  std::int64_t settle_steps = 10;      ///< untimed steps after each switch
  std::int64_t trial_steps = 200;      ///< timed steps per count per trial
  std::int64_t run_steps = 2000;       ///< first run after a trial
  std::int64_t max_run_steps = 64000;  ///< longest run between trials
  double margin = 0.03;                ///< all threads must be this much faster (fraction) to be chosen
};

class ThreadGovernor {
 public:
  explicit ThreadGovernor(int max_threads, ThreadGovernorSettings settings = {})
      : max_(std::max(1, max_threads)), s_(settings), run_length_(settings.run_steps) {
    start_trial();
  }

  /// The thread count for the next step.
  [[nodiscard]] int threads() const { return threads_; }
  /// Record the step just run on threads(): its wall time, and whether it is comparable (false
  /// for a step that rebuilt the neighbour list). Then threads() holds the next step's count.
  void record(double seconds, bool comparable) {
    ++steps_[threads_ == 1 ? 0 : 1];
    switch (phase_) {
      case Phase::trial_all:
      case Phase::trial_one: {
        ++in_phase_;
        if (in_phase_ > s_.settle_steps && comparable) {
          sum_ += seconds;
          ++timed_;
        }
        if (timed_ < s_.trial_steps) return;
        mean_[phase_ == Phase::trial_all ? 1 : 0] = sum_ / static_cast<double>(timed_);
        if (phase_ == Phase::trial_all) {
          enter(Phase::trial_one, 1);
        } else {
          decide();
        }
        return;
      }
      case Phase::run:
        if (++in_phase_ >= run_length_) start_trial();
        return;
    }
  }

  /// Steps run so far on one thread and on all threads.
  [[nodiscard]] std::int64_t steps_on_one() const { return steps_[0]; }
  [[nodiscard]] std::int64_t steps_on_all() const { return steps_[1]; }
  /// Mean seconds per step of the last complete trial on one and on all threads (0: none yet).
  [[nodiscard]] double last_one() const { return mean_[0]; }
  [[nodiscard]] double last_all() const { return mean_[1]; }
  [[nodiscard]] int trials() const { return trials_; }

 private:
  enum class Phase { trial_all, trial_one, run };

  void enter(Phase phase, int threads) {
    phase_ = phase;
    threads_ = threads;
    in_phase_ = 0;
    timed_ = 0;
    sum_ = 0.0;
  }
  void start_trial() {
    if (max_ == 1) {
      enter(Phase::run, 1);
      run_length_ = s_.max_run_steps;
      return;
    }
    enter(Phase::trial_all, max_);
  }
  void decide() {
    ++trials_;
    const int choice = mean_[1] < (1.0 - s_.margin) * mean_[0] ? max_ : 1;
    run_length_ = choice == last_choice_ ? std::min(2 * run_length_, s_.max_run_steps) : s_.run_steps;
    last_choice_ = choice;
    enter(Phase::run, choice);
  }

  int max_;
  ThreadGovernorSettings s_;
  Phase phase_ = Phase::run;
  int threads_ = 1;
  std::int64_t in_phase_ = 0;
  std::int64_t timed_ = 0;
  double sum_ = 0.0;
  double mean_[2] = {0.0, 0.0};
  std::int64_t run_length_;
  int last_choice_ = 0;
  int trials_ = 0;
  std::int64_t steps_[2] = {0, 0};
};

}  // namespace graintrace::dem
