#pragma once

#include <cstdint>
#include <string>

namespace hbf {

/// The ticks a real-time run skipped (run/tick_schedule.h: the sim came to
/// them more than a period late; for a plant process, the states its
/// sequence skipped), as an incident of the run (docs/real-time.md,
/// "Skipped ticks"). Pure.
struct SkippedTicks {
  int64_t skipped = 0;     // ticks skipped over the run
  int64_t stalled_us = 0;  // how long hbf-sim did not run at all (stalls)
  bool plant_process = false;

  /// The words for the status and the summary, "" when none was skipped:
  /// "66 ticks were skipped (the sim did not run for 2.0 s)".
  std::string Describe() const;

  /// Whether they make the run one not done as asked (exit 4):
  /// run.max_skipped_ticks = `allowed` (-1: never).
  bool Fail(int64_t allowed) const { return allowed >= 0 && skipped > allowed; }
};

}  // namespace hbf
