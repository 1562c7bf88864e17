#pragma once

#include <cstdint>

namespace hbf {

/// When hbf-sim wakes a real-time run's processes after a sample of the
/// machine's memory monitor (docs/real-time.md, "The machine's memory
/// monitor").
///
/// On a machine with shadow page tables, each process pays once, at its
/// first run after a sample of DAMON (bare processes: about 24 ns for every
/// page-table entry they have; for hbf's own processes fewer entries did
/// not make it cheaper, so the cost is not the entries alone). Left alone
/// they pay it inside the next tick's chain. Woken once the sample is over
/// (one extra run announcement, which every process of the run receives),
/// they pay it between two ticks.
///
/// The rules, checked every poll_us() between ticks:
///  * the monitor had a CPU since the last check: its sample may still be
///    going on, so wait for a check at which it had none;
///  * then wake, unless the next tick is less than `margin_us` away: the
///    wake-up would only crowd the tick's own chain, which pays anyway
///    (counted as too late).
///
/// Pure: the monitor's runs and the clock are passed in (microseconds).
class MonitorWakeup {
 public:
  /// `poll_us` > 0, `margin_us` >= 0.
  MonitorWakeup(int64_t poll_us, int64_t margin_us);

  /// Whether to wake the run's processes now. `monitor_ran`: the monitor
  /// had a CPU since the previous check; `next_tick_us`: when the next tick
  /// is due.
  bool Check(bool monitor_ran, int64_t now_us, int64_t next_tick_us);

  /// How long the caller may wait between two checks.
  int64_t poll_us() const { return poll_us_; }
  /// Samples after which the processes were woken, and those after which
  /// the next tick was too near.
  int64_t wakeups() const { return wakeups_; }
  int64_t too_late() const { return too_late_; }

 private:
  int64_t poll_us_;
  int64_t margin_us_;
  bool sampling_ = false;  // the monitor ran at the last check
  int64_t wakeups_ = 0;
  int64_t too_late_ = 0;
};

}  // namespace hbf
