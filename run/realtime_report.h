#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/files.h"
#include "run/latency_record.h"

namespace hbf {

/// How the final action of a real-time step came about.
enum class ActionSource {
  kFinal,  // the arbiter's final action for this step arrived in time
  kHeld,   // it did not: the previous step's action was held
  kSafe,   // it did not, at an episode's first step: the safe action
};

/// "final", "held", "safe".
const char* ActionSourceName(ActionSource source);

/// One tick as hbf-sim saw it (a row of ticks.csv).
struct TickRecord {
  int64_t step = 0;
  int64_t episode = 0;
  bool test = false;
  int64_t lateness_us = 0;  // published this long after it was due
  int64_t latency_us = -1;  // publishing to the final action; -1: missed
  ActionSource source = ActionSource::kFinal;
  int64_t published_us = 0;     // when, on CLOCK_MONOTONIC (perf's -k mono)
  bool monitor_ran = false;     // the machine's memory monitor got a CPU
                                // since the previous tick (memory_monitor.h)
  int64_t wakeup_lead_us = -1;  // the run was woken after a sample of the
                                // monitor this long before the tick; -1:
                                // not since the previous tick
                                // (monitor_wakeup.h)
};

/// A member's figures as the sim last heard them (arbiter status and
/// learner heartbeats), run totals.
struct MemberTiming {
  int64_t late_proposals = 0;  // proposals that came after their decision
  int64_t updates = 0;         // minibatch updates done
  int64_t owed_updates = 0;    // updates the configured ratio asks for
};

/// What a real-time run measures and where it writes it
/// (docs/real-time.md, "What is measured"): ticks.csv (one row per tick:
/// its lateness, the observation-to-action latency, where the executed
/// action came from, when it was published, whether the machine's memory
/// monitor ran before it), realtime.csv (one row per episode: lateness and
/// latency p50/p99/max, misses, late actions and proposals, achieved
/// updates) and the lines of the run summary. Rows of an episode are
/// written when it ends, whole rows only.
class RealtimeReport {
 public:
  /// Creates (truncates) both files in `folder`, which must exist.
  /// With `append` (a resumed run) ticks.csv and realtime.csv keep their
  /// rows.
  RealtimeReport(const std::string& folder, int num_members,
                 bool append = false);

  /// One tick (docs/real-time.md, "What is measured").
  void OnTick(const TickRecord& tick);
  /// The run's final actions that came after their step's deadline, so
  /// far (the episode's are the difference to the last call).
  void OnLateActions(int64_t total) {
    episode_late_actions_ = total - late_actions_before_;
    late_actions_before_ = total;
  }

  /// The episode ended: writes its rows. `members` are the members' run
  /// totals now; `skipped_ticks` the run's ticks skipped so far.
  void EndEpisode(int64_t episode, bool test,
                  const std::vector<MemberTiming>& members,
                  int64_t skipped_ticks);

  /// Missed deadlines, ticks and latency of the whole run.
  int64_t ticks() const { return ticks_; }
  int64_t missed() const { return missed_; }
  /// The p99 observation-to-action latency of the last kRecentTicks ticks
  /// that met their deadline (the progress line's).
  int64_t RecentLatencyP99() const;
  static constexpr size_t kRecentTicks = 1000;

  /// The summary's lines (each starting with "[sim] ", ending in "\n").
  std::string Summary(const std::vector<MemberTiming>& members,
                      int64_t skipped_ticks, int64_t late_actions) const;

 private:
  int n_;
  std::unique_ptr<CsvWriter> ticks_csv_;
  std::unique_ptr<CsvWriter> episodes_csv_;
  // The episode's ticks as numbers, formatted when it ends: nothing on the
  // tick thread's path allocates strings.
  std::vector<TickRecord> ticks_of_episode_;
  LatencyRecord episode_lateness_, episode_latency_;
  LatencyRecord run_lateness_, run_latency_;
  // The run's latency split by the machine's memory monitor.
  LatencyRecord after_monitor_latency_, other_latency_;
  int64_t after_monitor_ticks_ = 0;
  std::vector<int64_t> recent_latency_;  // a ring of kRecentTicks
  size_t recent_next_ = 0;
  int64_t episode_missed_ = 0;
  int64_t episode_late_actions_ = 0;
  int64_t late_actions_before_ = 0;
  int64_t ticks_ = 0;
  int64_t missed_ = 0;
  std::vector<MemberTiming> episode_start_;  // members at the episode start
};

/// The achieved share of the configured update ratio, `updates / owed`
/// (1 when nothing was owed).
double AchievedUpdateShare(int64_t updates, int64_t owed);

/// The updates a member's configured replay ratio asks for after
/// `transitions` stored: ceil(steps since warm-up × replay_steps /
/// batch_size), warm-up ending at `observation_steps` transitions.
int64_t OwedUpdates(int64_t transitions, int64_t observation_steps,
                    int64_t replay_steps, int64_t batch_size);

}  // namespace hbf
