#pragma once

#include <cstdint>

namespace hbf {

/// The stop signals a process received (common/signals.h), as plain data.
struct StopSignals {
  bool requested = false;  // a stop signal arrived
  bool repeated = false;   // another one at least a second after the first
  int64_t first_us = 0;    // monotonic time of the first
};

/// This process's stop signals now (common/signals.h).
StopSignals ReadStopSignals();

/// hbf-sim's rule for a stop signal (docs/resume.md, "Stopping a run"):
/// while a run with whole-run sets is running, the first Ctrl-C / SIGTERM
/// lets the episode in progress end and the group write a set at its
/// boundary, so that nothing learned since the last set is lost; a second
/// one stops at once. Before the run runs, or without sets, a stop is
/// immediate. Pure.
class SimStopRule {
 public:
  /// `can_stop_at_boundary`: the run is running and writes sets. True when
  /// the sim must stop now (leave the episode where it is).
  bool StopNow(const StopSignals& signals, bool can_stop_at_boundary);

  /// True once a stop was deferred to the episode's end: the sim announces
  /// it (run_announce_t phase STOPPING) and takes a set there.
  bool at_boundary() const { return at_boundary_; }

  /// True once, right after the stop was deferred: say so and announce.
  bool TakeNewlyDeferred() {
    const bool newly = newly_deferred_;
    newly_deferred_ = false;
    return newly;
  }

 private:
  bool decided_ = false;
  bool at_boundary_ = false;
  bool newly_deferred_ = false;
};

/// The rule of the other processes of a run (learners, the arbiter, the
/// logger) for the same Ctrl-C, which reaches every process of the
/// terminal's group: they go on while the sim announces that it stops at
/// the episode's end, and end with the run. A process stopped alone (the
/// sim does not say it is stopping within `grace_us` of the signal) stops
/// at once, as does any process on a second signal. Pure.
class FollowSimStopRule {
 public:
  explicit FollowSimStopRule(int64_t grace_us = 1'000'000)
      : grace_us_(grace_us) {}

  /// `sim_stopping`: the sim's announcements say it stops at the episode's
  /// end. `polled_us`: when this process last took its messages (a busy
  /// process must not give up on an announcement it has not read yet).
  bool StopNow(const StopSignals& signals, bool sim_stopping,
               int64_t polled_us) const;

 private:
  int64_t grace_us_;
};

}  // namespace hbf
