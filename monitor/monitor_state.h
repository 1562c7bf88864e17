#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hbf/arbiter_status_t.hpp"
#include "hbf/episode_result_t.hpp"
#include "hbf/final_action_t.hpp"
#include "hbf/learner_status_t.hpp"
#include "hbf/proposal_t.hpp"
#include "hbf/ready_t.hpp"
#include "hbf/run_announce_t.hpp"
#include "hbf/run_end_t.hpp"

namespace hbf {

/// One member as hbf-top shows it.
struct MemberRow {
  int member = 0;
  bool heard = false;   // a heartbeat of this run arrived
  bool alive = false;   // its last heartbeat is recent (kAliveTimeoutUs)
  int8_t state = -1;    // learner_status_t::state, -1 before a heartbeat
  bool waited = false;  // the arbiter waits for it (arbiter_status_t.live)
  std::optional<double> latency_us;    // proposal compute time, smoothed, µs
  std::optional<double> score;         // moving average after the last step
  std::optional<double> active_share;  // share of the learning steps seen
                                       // in which it was in the active set
  bool active_now = false;             // in the active set of the last step
  std::optional<double> updates_per_step;  // updates / transitions stored
  int64_t replay_size = 0;                 // transitions in replay memory
  int64_t missing = 0;    // decided steps seen without its proposal
  int64_t invalid = 0;    // decided steps seen with an invalid proposal
  int64_t nonfinite = 0;  // learner_status_t.nonfinite
  int64_t late = 0;       // proposals after their step was decided
                          // (arbiter_status_t.late, run total)
  bool diverged = false;  // non-finite values and its training stopped
  // Learner processes seen holding this member (ready_t host and pid):
  // each one after the first is a restart (run_local.sh, run_members.sh)
  // or a learner started again by hand.
  int processes = 0;
};

/// What hbf-top shows of the run it follows.
struct MonitorView {
  /// Where the run is: no announcement yet, announced (members joining),
  /// running, or ended (run_end_t arrived).
  enum class Phase { kWaiting, kStarting, kRunning, kEnded };
  Phase phase = Phase::kWaiting;
  int64_t run_id = 0;
  std::string env, strategy;
  int num_members = 0;
  int64_t budget_steps = 0;           // run.steps, learning steps
  int64_t learning_steps = 0;         // learning steps done
  int64_t last_step = -1;             // last decided step (run-wide), -1 = none
  std::optional<double> steps_per_s;  // learning steps per second, recent
  std::optional<double> eta_s;        // seconds to the budget at that rate
  int episodes = 0;                   // episodes finished
  std::optional<double> last_test_return;
  std::string end_text;  // "completed", "stopped: ...", "failed: ..."
  // The sim stops the run at the end of the episode in progress, after a
  // whole-run set (run_announce_t phase STOPPING).
  bool stopping = false;
  bool arbiter_heard = false;
  bool arbiter_alive = false;
  int64_t arbiter_decided = 0, arbiter_missing = 0, arbiter_invalid = 0,
          arbiter_safe = 0;
  int64_t ignored = 0;  // messages of other runs, or bad ones
  std::string problem;  // the last message that could not be used, or ""
  std::optional<double> silent_s;  // seconds since the last message
  /// Every member, best moving-average score first (members without a
  /// score last, then by id).
  std::vector<MemberRow> members;
};

/// What hbf-top knows of a run, fed with decoded messages and the time
/// (monotonic microseconds); no bus, so tests drive it with scripted
/// messages. It follows the first run announced (or only `run_id` when
/// that is not 0), and the next run announced after that one ended.
class MonitorState {
 public:
  /// A heartbeat older than this makes a member or the arbiter not alive
  /// (the arbiter's own default, arbiter.heartbeat_timeout_ms).
  static constexpr int64_t kAliveTimeoutUs = 1000000;
  /// The window of the steps-per-second rate, µs.
  static constexpr int64_t kRateWindowUs = 10000000;

  /// Follows run `run_id` only, or any run when it is 0.
  explicit MonitorState(int64_t run_id = 0) : wanted_run_(run_id) {}

  /// Handles one message received at `now_us` (monotonic µs).
  void OnAnnounce(const run_announce_t& msg, int64_t now_us);
  void OnAction(const final_action_t& msg, int64_t now_us);
  void OnProposal(const proposal_t& msg, int64_t now_us);
  void OnReady(const ready_t& msg, int64_t now_us);
  void OnLearnerStatus(const learner_status_t& msg, int64_t now_us);
  void OnArbiterStatus(const arbiter_status_t& msg, int64_t now_us);
  void OnEpisode(const episode_result_t& msg, int64_t now_us);
  void OnRunEnd(const run_end_t& msg, int64_t now_us);

  /// The view at `now_us`.
  MonitorView View(int64_t now_us) const;

  /// True once the followed run has ended.
  bool ended() const { return view_.phase == MonitorView::Phase::kEnded; }

 private:
  struct Member {
    MemberRow row;
    int64_t last_heard_us = 0;
    int64_t active_learning = 0;
    int64_t last_updates = -1, last_transitions = -1;
    std::set<std::pair<std::string, int32_t>> processes;  // (host, pid)
  };
  // True when `run_id` is the followed run (counts it as ignored if not).
  bool Ours(int64_t run_id, int64_t now_us);
  void Join(const run_announce_t& msg);
  void NoteLearningSteps(int64_t reported, int64_t now_us);
  Member* MemberOf(int member, int64_t run_id);

  int64_t wanted_run_;
  MonitorView view_;
  std::vector<Member> members_;
  int64_t last_message_us_ = -1;
  int64_t arbiter_heard_us_ = 0;
  int64_t learning_decided_ = 0;  // learning steps decided, seen
  int64_t learning_offset_ = 0;   // learning steps before the monitor came
  std::deque<std::pair<int64_t, int64_t>> rate_samples_;  // (µs, steps)
};

}  // namespace hbf
