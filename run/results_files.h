#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/files.h"
#include "run/episode_loop.h"

namespace hbf {

/// The learning progress of a run, counted the same way by hbf-sim and
/// hbf-train-single.
struct RunTally {
  int64_t learning_steps = 0;
  int64_t learning_episodes = 0;
  int64_t episodes = 0;
  std::vector<double> test_returns;

  /// Counts a finished episode.
  void Add(bool test, const EpisodeOutcome& outcome);
  /// The paper's end performance: the mean of the last `n` test returns
  /// (fewer when fewer ran); NaN when none ran.
  double EndPerformance(int n = 10) const;
};

/// A run folder's results.csv (one row per test episode) and episodes.csv
/// (one row per episode), the files the experiment tools read
/// (docs/running.md). Rows are written as episodes end, whole rows only.
class ResultsFiles {
 public:
  /// Creates (truncates) both files in `folder`, which must exist; with
  /// `append` (a resumed run) keeps their rows.
  explicit ResultsFiles(const std::string& folder, bool append = false);

  /// The rows of an episode that just ended; `tally` already counts it.
  /// `wall_s` is the run's wall time so far.
  void Write(int64_t episode, bool test, const EpisodeOutcome& outcome,
             const RunTally& tally, double wall_s);

 private:
  std::unique_ptr<CsvWriter> results_;
  std::unique_ptr<CsvWriter> episodes_;
};

}  // namespace hbf
