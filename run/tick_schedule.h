#pragma once

#include <cstdint>

namespace hbf {

/// hbf-sim's clock in real-time mode (docs/real-time.md, "The plant's
/// clock"): tick k is due at origin + k × period on the monotonic clock, an
/// absolute schedule that does not drift with the time each step takes;
/// the final action of a tick must arrive by its due time + deadline.
///
/// A sim that comes to a tick more than a whole period after it was due
/// (it was stopped, or the machine starved it) does not burst through the
/// ticks it missed: those are skipped, counted, and the schedule goes on
/// at the next due time on the same grid.
///
/// Pure: the clock is passed in (microseconds).
class TickSchedule {
 public:
  /// `period_us` > 0; 0 < `deadline_us` < `period_us`.
  TickSchedule(int64_t period_us, int64_t deadline_us);

  /// Starts the schedule: the first tick is due at `origin_us`.
  void Start(int64_t origin_us);

  /// Starts the schedule anew at `origin_us` after a pause the run chose
  /// (a whole-run checkpoint between two episodes, docs/resume.md): the
  /// ticks not fired meanwhile are not skipped ones; the counts go on.
  void Restart(int64_t origin_us);

  /// The due time of the next tick, as seen at `now_us` (skipping the ticks
  /// missed by more than a period).
  int64_t NextDue(int64_t now_us);

  /// The next tick fired at `now_us` (its due time is NextDue()'s); returns
  /// its lateness, microseconds (0 when on time or early).
  int64_t Fire(int64_t now_us);

  /// The deadline of the tick fired last.
  int64_t deadline_us() const { return last_due_us_ + deadline_us_; }
  int64_t last_due_us() const { return last_due_us_; }
  int64_t period_us() const { return period_us_; }
  /// Ticks fired, and ticks skipped because the sim was too late for them.
  int64_t fired() const { return fired_; }
  int64_t skipped() const { return skipped_; }

 private:
  int64_t period_us_;
  int64_t deadline_us_;
  int64_t origin_us_ = 0;
  int64_t next_index_ = 0;  // grid index of the next tick
  int64_t last_due_us_ = 0;
  int64_t fired_ = 0;
  int64_t skipped_ = 0;
};

}  // namespace hbf
