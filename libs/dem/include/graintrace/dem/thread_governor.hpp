// Which thread count the next step runs on: all the threads the stage was given, half of
// them, a quarter, ... or one, whichever steps fastest on this machine now, found by timing
// them while the run goes on.
//
// Why: the results do not depend on the thread count (tests/dem/test_determinism.cpp), so the
// count is free to change between steps. On an idle machine all threads win; beside another
// busy process, a thread sharing its core slows every barrier of the step, and fewer threads
// win: one on this project's 2-core machine (bench/results/2026-12-17-thread-ranges.md,
// 2026-12-17-jager-apex-and-thread-governor.md). No fixed choice is right for both, and a
// user's load changes during a long stage.
//
// How: a trial times `trial_steps` steps on each candidate count, all threads first, then each
// half of the one before down to one (after `settle_steps` untimed steps each, which pay for
// the switch), and the fastest runs on for `run_steps`. A smaller count within `margin` of the
// fastest is preferred (it leaves cores to whoever else is working). The run doubles, up to
// `max_run_steps`, while trials keep choosing the same count, and drops back to `run_steps`
// when they change their mind; so an idle machine pays at most one trial of the slower counts
// every max_run_steps. Steps that rebuild the neighbour list (serial, the same on any count)
// are not timed.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace graintrace::dem {

struct ThreadGovernorSettings {
  std::int64_t settle_steps = 10;      ///< untimed steps after each switch
  std::int64_t trial_steps = 200;      ///< timed steps per count per trial
  std::int64_t run_steps = 2000;       ///< first run after a trial
  std::int64_t max_run_steps = 64000;  ///< longest run between trials
  double margin = 0.03;                ///< a larger count must be this much faster (fraction) to be chosen
};

class ThreadGovernor {
 public:
  explicit ThreadGovernor(int max_threads, ThreadGovernorSettings settings = {})
      : s_(settings), run_length_(settings.run_steps) {
    for (int count = std::max(1, max_threads);; count = (count + 1) / 2) {
      candidates_.push_back(count);
      if (count == 1) break;
    }
    mean_.assign(candidates_.size(), 0.0);
    start_trial();
  }

  /// The thread count for the next step.
  [[nodiscard]] int threads() const { return threads_; }
  /// Record the step just run on threads(): its wall time, and whether it is comparable (false
  /// for a step that rebuilt the neighbour list). Then threads() holds the next step's count.
  void record(double seconds, bool comparable) {
    ++steps_[threads_ == 1 ? 0 : 1];
    ++in_phase_;
    if (!trial_) {
      if (in_phase_ >= run_length_) start_trial();
      return;
    }
    if (in_phase_ > s_.settle_steps && comparable) {
      sum_ += seconds;
      ++timed_;
    }
    if (timed_ < s_.trial_steps) return;
    mean_[candidate_] = sum_ / static_cast<double>(timed_);
    if (candidate_ + 1 < candidates_.size()) {
      enter(true, candidate_ + 1);
    } else {
      decide();
    }
  }

  /// The counts a trial times: all threads, then halves down to one.
  [[nodiscard]] const std::vector<int>& candidates() const { return candidates_; }
  /// Steps run so far on one thread and on more than one.
  [[nodiscard]] std::int64_t steps_on_one() const { return steps_[0]; }
  [[nodiscard]] std::int64_t steps_on_several() const { return steps_[1]; }
  /// Mean seconds per step of candidate k (candidates()[k] threads) in the last trial (0: none yet).
  [[nodiscard]] double last_mean(std::size_t k) const { return mean_[k]; }
  [[nodiscard]] int trials() const { return trials_; }

 private:
  void enter(bool trial, std::size_t candidate) {
    trial_ = trial;
    candidate_ = candidate;
    threads_ = candidates_[candidate];
    in_phase_ = 0;
    timed_ = 0;
    sum_ = 0.0;
  }
  void start_trial() {
    if (candidates_.size() == 1) {
      enter(false, 0);
      run_length_ = s_.max_run_steps;
      return;
    }
    enter(true, 0);
  }
  void decide() {
    ++trials_;
    std::size_t best = 0;
    for (std::size_t k = 1; k < candidates_.size(); ++k) {
      if (mean_[k] < mean_[best]) best = k;
    }
    // The smallest count within the margin of the fastest (candidates run from most to fewest).
    std::size_t choice = best;
    for (std::size_t k = candidates_.size(); k-- > best + 1;) {
      if (mean_[k] * (1.0 - s_.margin) <= mean_[best]) {
        choice = k;
        break;
      }
    }
    run_length_ = choice == last_choice_ ? std::min(2 * run_length_, s_.max_run_steps) : s_.run_steps;
    last_choice_ = choice;
    enter(false, choice);
  }

  ThreadGovernorSettings s_;
  std::vector<int> candidates_;
  std::vector<double> mean_;
  bool trial_ = false;
  std::size_t candidate_ = 0;
  int threads_ = 1;
  std::int64_t in_phase_ = 0;
  std::int64_t timed_ = 0;
  double sum_ = 0.0;
  std::int64_t run_length_;
  std::size_t last_choice_ = static_cast<std::size_t>(-1);
  int trials_ = 0;
  std::int64_t steps_[2] = {0, 0};
};

}  // namespace graintrace::dem
