#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "arbiter/strategy.h"
#include "run/proposal_slots.h"

namespace hbf {

/// The arbiter's rules for gathering the proposals of a step
/// (docs/protocol.md, "Proposals and liveness"):
///
/// * Admission: a proposal of an unknown member, for a step already
///   decided, or for a step more than kLookaheadSteps past the last step
///   seen is ignored; so is a second proposal of a member for one step. A
///   proposal of the wrong width takes the member's place as invalid.
/// * Liveness: a member is alive while its heartbeat (or any message) is
///   younger than the heartbeat timeout; it is waited for while alive and
///   not silent for `silent_steps` decided steps in a row. Speaking again
///   (a proposal, a ready) makes it waited for again.
/// * Who is waited for at a step is settled after the messages queued
///   behind the step are drained (Settle), so that heartbeats still in the
///   queue of a descheduled arbiter do not make members look dead.
/// * A step is decided when every waited-for member answered, or lost its
///   heartbeat, or the deadline passed.
/// * Steps: a new step that needs an action becomes pending; a repeat of
///   the last decided step asks for its action again; an older step, or a
///   second copy of a step, is ignored; repeats of an episode end are not
///   counted.
///
/// A pure state machine: clock passed in (monotonic microseconds), no bus,
/// no strategy (the adapter runs the strategy on Close()'s inputs).
class ProposalGathering {
 public:
  /// Proposals are kept for steps up to this far past the last step seen,
  /// so that a proposal overtaking its step message is not lost.
  static constexpr int64_t kLookaheadSteps = 2;

  struct Rules {
    int64_t deadline_us = 30'000'000;          // arbiter.deadline_ms
    int64_t heartbeat_timeout_us = 1'000'000;  // arbiter.heartbeat_timeout_ms
    int silent_steps = 3;                      // arbiter.silent_steps
  };

  enum class ProposalVerdict {
    kAdmitted,       // usable or invalid (wrong width): it takes its place
    kUnknownMember,  // member id outside 0..N-1
    kStale,          // for a step already decided (late or replayed)
    kFarFuture,      // more than kLookaheadSteps past the last step seen
    kDuplicate,      // the member already answered this step
  };

  enum class StepVerdict {
    kPending,        // a new step that needs an action: now gathered
    kEpisodeEnd,     // a new step that needs no action
    kDecideFirst,    // a new step while one is undecided: decide it, then
                     // offer this step again (never happens in lockstep)
    kRepeatDecided,  // the sim repeats the step just decided: publish its
                     // action again
    kIgnored,        // an older step or a copy of one: counted
    kEndRepeat,      // another copy of an episode end: sent so by design
  };

  /// The inputs of one decision.
  struct Closed {
    int64_t step = -1;
    bool test = false;
    int64_t pending_since_us = 0;
    const ActionMatrix* proposals = nullptr;              // N × k
    const std::vector<ProposalStatus>* status = nullptr;  // N
  };

  ProposalGathering(int num_members, int action_dim, Rules rules);

  ProposalVerdict OnProposal(int member, int64_t step, bool test,
                             const std::vector<float>& action, int64_t now_us);
  /// A heartbeat: alive, but not "speaking again".
  void OnHeartbeat(int member, int64_t now_us);
  /// A ready message: alive and speaking again.
  void OnReady(int member, int64_t now_us);
  StepVerdict OnStep(int64_t step, bool needs_action, bool test,
                     int64_t now_us);

  /// Settles who is waited for at the pending step; call after draining
  /// the messages queued behind it.
  void Settle(int64_t now_us);
  bool ReadyToDecide(int64_t now_us) const;

  /// Closes the pending step: its proposals, with every member that did not
  /// answer as missing (and one more step silent). Call only when pending.
  Closed Close();

  /// When the pending step's deadline passes (monotonic µs).
  int64_t DeadlineUs() const { return pending_since_us_ + rules_.deadline_us; }

  bool pending() const { return pending_; }
  bool settled() const { return settled_; }
  int64_t pending_step() const { return pending_step_; }
  int64_t last_decided_step() const { return last_decided_step_; }
  int64_t last_seen_step() const { return last_seen_step_; }

  /// The arbiter itself did not run for `gap_us`: the members' silence and
  /// the step's wait during that time do not count (their heartbeats may
  /// still be unread in the socket).
  void Paused(int64_t gap_us);

  bool Alive(int member, int64_t now_us) const;
  /// Waited for if a step came now: alive and not silent for steps.
  bool Waited(int member, int64_t now_us) const;
  int consecutive_missed(int member) const {
    return consecutive_missed_[static_cast<size_t>(member)];
  }
  int num_members() const { return n_; }

 private:
  int n_;
  int k_;
  Rules rules_;
  std::vector<int64_t> last_heard_us_;
  std::vector<int> consecutive_missed_;
  bool pending_ = false;
  int64_t pending_step_ = -1;
  bool pending_test_ = false;
  int64_t pending_since_us_ = 0;
  std::vector<bool> waited_;
  bool settled_ = false;
  int64_t last_seen_step_ = -1;
  int64_t last_decided_step_ = -1;
  std::map<int64_t, ProposalSlots> slots_;
  ActionMatrix matrix_;
  std::vector<ProposalStatus> status_;
};

}  // namespace hbf
