#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/boundary_stop.h"
#include "common/lcm_bus.h"
#include "hbf/ready_t.hpp"
#include "hbf/run_announce_t.hpp"
#include "run/outcome.h"

namespace hbf {

/// Follows hbf-sim's run announcements (HBF_RUN) for a learner or the
/// arbiter: picks the run to join (a given id, or the first announced),
/// and remembers when the sim was last heard, to tell a lost sim.
class RunWatcher {
 public:
  /// Subscribes on `bus`. `run_id` 0 joins the first run announced.
  RunWatcher(LcmBus* bus, int64_t run_id);

  /// Waits for the run's announcement, at most `timeout_s` (0 = forever)
  /// or until a stop signal. Returns false on a stop signal; throws
  /// std::runtime_error on timeout, and when the run given by id ended
  /// before it was announced (its sim failed before it started) or is
  /// ending. `who` prefixes the message printed. A run announced as ending
  /// is never joined: without an id the watcher waits for the next run.
  bool WaitForRun(double timeout_s, const std::string& who);

  /// Whether the joined run's sim has announced that the run is ending
  /// (phase ENDING, sent with HBF_RUN_END): the end of the run for a
  /// process that subscribed to HBF_RUN_END too late to hear it.
  bool run_ending() const { return run_ending_; }

  /// Whether the sim has announced that it stops the run at the end of the
  /// episode in progress, after a whole-run set (phase STOPPING, on a stop
  /// signal; docs/resume.md): a Ctrl-C this process got too is followed.
  bool sim_stopping() const { return sim_stopping_; }

  /// A stop signal's verdict for a learner or the arbiter
  /// (FollowSimStopRule): true when this process must stop now, false
  /// while none came or while it follows the sim's stop to the run's end
  /// (said once, prefixed by `who`). Polled() after each wait for messages.
  bool StopNow(const std::string& who);
  /// When this process's latest wait for messages began.
  void Polled(int64_t started_us) { polled_us_ = started_us; }
  /// The outcome of a process whose loop ended as `outcome`: a run that
  /// ended after this process followed the sim's stop is a stop, "with the
  /// run".
  static Outcome AfterTheRun(Outcome outcome);

  /// The first announcement of the joined run (call after WaitForRun).
  const run_announce_t& announce() const { return *announce_; }

  /// Monotonic time (us) the sim was last heard; other sim messages call
  /// Heard() too.
  int64_t last_heard_us() const { return last_heard_us_; }
  void Heard();
  /// This process did not run for `gap_us`: the sim's silence during that
  /// time does not count.
  void Paused(int64_t gap_us) { last_heard_us_ += gap_us; }

 private:
  LcmBus* bus_;
  int64_t wanted_run_id_;
  std::optional<run_announce_t> announce_;
  std::string ended_before_start_;   // the run's end reason, if so
  bool ending_before_join_ = false;  // the run given by id: ending when found
  bool run_ending_ = false;
  bool sim_stopping_ = false;
  FollowSimStopRule stop_rule_;
  int64_t polled_us_ = 0;
  bool said_following_ = false;
  int64_t last_heard_us_ = 0;
};

/// This host's name, for diagnostics.
std::string HostName();

/// The ready message of a learner (role 1, its member id) or of the arbiter
/// (role 2, member -1) for run `run_id`.
ready_t MakeReady(int64_t run_id, int8_t role, int32_t member);

}  // namespace hbf
