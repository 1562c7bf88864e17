#pragma once

#include <cmath>
#include <cstdint>
#include <deque>
#include <string>

#include "run/results_files.h"

namespace hbf {

/// "42s", "3m05s", "1h02m"; "?" for a negative or non-finite duration.
std::string FormatDuration(double seconds);

/// The rate of learning steps as the progress line gives it: over the
/// last `window_s` seconds since training started (the learning steps
/// before `counts_from` do not count), not over the whole run,
/// so that the first line already says how fast this machine trains (the
/// steps before ddpg.observation_steps train nothing and go many times
/// faster) and a rate that changes shows at once (docs/running.md, "The
/// progress line"). Pure: the time is passed in.
class StepRate {
 public:
  explicit StepRate(int64_t counts_from = 0, double window_s = 60)
      : counts_from_(counts_from), window_s_(window_s) {}

  /// Learning steps `steps` done at `elapsed_s` since the run started; a
  /// sample is kept at most once a second, and none before `counts_from`.
  void Add(double elapsed_s, int64_t steps);

  /// Steps per second over the window; NaN until the samples span 1 s.
  double Recent() const;

 private:
  struct Sample {
    double elapsed_s;
    int64_t steps;
  };
  int64_t counts_from_;
  double window_s_;
  std::deque<Sample> samples_;
};

/// hbf-sim's progress line (docs/running.md): learning steps done of the
/// budget, episodes, the last test return, steps/s and the ETA, from the
/// tally and the rate of StepRate (`recent_rate`, NaN: the mean since the
/// start of the run); `training_from` > the steps done: training has not
/// started yet, the ETA is not known (nor, with `training_from` > 0,
/// before StepRate has a rate of the training steps).
std::string ProgressLine(const RunTally& tally, int64_t budget_steps,
                         double elapsed_s, double recent_rate = NAN,
                         int64_t training_from = 0);

}  // namespace hbf
