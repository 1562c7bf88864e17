#include "run/results_files.h"

#include <algorithm>
#include <cmath>

namespace hbf {

void RunTally::Add(bool test, const EpisodeOutcome& outcome) {
  if (test) {
    test_returns.push_back(outcome.episode_return);
  } else {
    learning_episodes++;
  }
  episodes++;
}

double RunTally::EndPerformance(int n) const {
  const size_t count = std::min(test_returns.size(), static_cast<size_t>(n));
  if (count == 0) return NAN;
  double sum = 0;
  for (size_t i = test_returns.size() - count; i < test_returns.size(); ++i) {
    sum += test_returns[i];
  }
  return sum / static_cast<double>(count);
}

ResultsFiles::ResultsFiles(const std::string& folder, bool append)
    : results_(std::make_unique<CsvWriter>(
          folder + "/results.csv",
          std::vector<std::string>{"learning_episodes", "learning_steps",
                                   "test_return", "wall_s"},
          append ? CsvWriter::Mode::kAppend : CsvWriter::Mode::kTruncate)),
      episodes_(std::make_unique<CsvWriter>(
          folder + "/episodes.csv",
          std::vector<std::string>{"episode", "test", "steps", "return",
                                   "absorbed", "learning_episodes",
                                   "learning_steps", "wall_s"},
          append ? CsvWriter::Mode::kAppend : CsvWriter::Mode::kTruncate)) {}

void ResultsFiles::Write(int64_t episode, bool test,
                         const EpisodeOutcome& outcome, const RunTally& tally,
                         double wall_s) {
  episodes_->WriteRow(
      {std::to_string(episode), test ? "1" : "0", std::to_string(outcome.steps),
       FormatExact(outcome.episode_return), outcome.absorbed ? "1" : "0",
       std::to_string(tally.learning_episodes),
       std::to_string(tally.learning_steps), FormatShort(wall_s, 6)});
  if (test) {
    results_->WriteRow({std::to_string(tally.learning_episodes),
                        std::to_string(tally.learning_steps),
                        FormatExact(outcome.episode_return),
                        FormatShort(wall_s, 6)});
  }
}

}  // namespace hbf
