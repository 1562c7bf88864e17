#include "run/run_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/files.h"

namespace hbf {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof(text), "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(text, sizeof(text), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof(text), "%lds", s);
  }
  return text;
}

void StepRate::Add(double elapsed_s, int64_t steps) {
  if (steps < counts_from_) return;
  if (!samples_.empty() && elapsed_s - samples_.back().elapsed_s < 1.0) return;
  samples_.push_back({elapsed_s, steps});
  // Keep one sample at or before the window's start, so that the window
  // is spanned whole.
  while (samples_.size() > 2 &&
         elapsed_s - samples_[1].elapsed_s >= window_s_) {
    samples_.pop_front();
  }
}

double StepRate::Recent() const {
  if (samples_.size() < 2) return NAN;
  const Sample& first = samples_.front();
  const Sample& last = samples_.back();
  const double span = last.elapsed_s - first.elapsed_s;
  if (span < 1.0) return NAN;
  return (last.steps - first.steps) / span;
}

std::string ProgressLine(const RunTally& tally, int64_t budget_steps,
                         double elapsed_s, double recent_rate,
                         int64_t training_from) {
  const double rate = std::isfinite(recent_rate) ? recent_rate
                      : elapsed_s > 0 ? tally.learning_steps / elapsed_s
                                      : 0;
  const bool training = tally.learning_steps >= training_from;
  // Once training started, only its own rate tells (none in its first
  // second).
  const bool known =
      training && (std::isfinite(recent_rate) || training_from == 0);
  const double eta =
      known && rate > 0 ? (budget_steps - tally.learning_steps) / rate : NAN;
  const double done =
      budget_steps > 0
          ? std::min<double>(
                1.0, static_cast<double>(tally.learning_steps) / budget_steps)
          : 1.0;
  char line[256];
  std::snprintf(line, sizeof(line),
                "[sim] steps %lld/%lld (%.0f%%) | episodes %lld | last test "
                "%s | %.1f steps/s | ETA %s",
                static_cast<long long>(tally.learning_steps),
                static_cast<long long>(budget_steps), 100.0 * done,
                static_cast<long long>(tally.episodes),
                tally.test_returns.empty()
                    ? "-"
                    : FormatShort(tally.test_returns.back(), 6).c_str(),
                rate, FormatDuration(eta).c_str());
  std::string text = line;
  if (!training) {
    text += " (training starts at step " + std::to_string(training_from) + ")";
  }
  return text;
}

}  // namespace hbf
