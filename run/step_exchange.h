#pragma once

#include <cstdint>
#include <deque>

#include <Eigen/Core>

#include "hbf/final_action_t.hpp"
#include "hbf/step_t.hpp"
#include "run/silence_watch.h"

namespace hbf {

/// hbf-sim's side of one step, in lockstep (docs/protocol.md, "Steps"): a
/// step goes out; when it needs an action, the arbiter's final action for
/// exactly that step is awaited, the step is sent again every resend period
/// while it is not answered, and the arbiter is lost when it is silent for
/// longer than the peer timeout. Final actions for another step, or a
/// second copy of the awaited one, are stale and counted.
///
/// A pure state machine: messages in, what to send out, and a clock passed
/// in (monotonic microseconds). No bus.
class StepExchange {
 public:
  struct Timing {
    int64_t resend_us = 1'000'000;        // run.resend_ms
    int64_t peer_timeout_us = 5'000'000;  // run.peer_timeout_s
  };

  /// What the sim should do while it waits.
  enum class Wait {
    kKeepWaiting,
    kArrived,      // action() holds the awaited final action
    kResend,       // publish last_step() again (its utime refreshed)
    kArbiterLost,  // the run fails: the arbiter was silent too long
  };

  /// How an arrived final action was applied.
  enum class Applied {
    kGood,  // finite, of the right width, clamped into the bounds
    kBad,   // not usable: the safe action (zero, clamped) was applied
  };

  StepExchange(Eigen::VectorXd action_min, Eigen::VectorXd action_max,
               Timing timing);

  /// The step `msg` was published at `now_us`. When it needs an action, it
  /// is now the awaited step; otherwise nothing is awaited.
  void Sent(const step_t& msg, int64_t now_us);

  /// Any message of the arbiter (status, ready, action) proves it alive.
  void HeardArbiter(int64_t now_us) { arbiter_.Heard(now_us); }

  /// The sim itself did not run for `gap_us`: the arbiter's silence during
  /// that time does not count.
  void Paused(int64_t gap_us) { arbiter_.Paused(gap_us); }

  /// A final action arrived. Returns true when it is the awaited one.
  bool OnAction(const final_action_t& msg, int64_t now_us);

  /// What to do at `now_us` while a step is awaited.
  Wait Poll(int64_t now_us);

  /// Real time: the awaited step's deadline passed without its action. It
  /// is no longer awaited; its action, if it still comes, is counted late
  /// and never applied (to it or to a later step).
  void Expire();

  /// The awaited step's action, once arrived, checked and clamped into the
  /// bounds (`action` is resized). Counts bad actions.
  Applied Apply(Eigen::VectorXd* action);

  bool awaiting() const { return awaited_step_ >= 0 && !arrived_; }
  bool arrived() const { return arrived_; }
  const final_action_t& action() const { return action_; }
  const step_t& last_step() const { return last_step_; }
  double arbiter_silent_s(int64_t now_us) const {
    return arbiter_.SilentSeconds(now_us);
  }

  int64_t stale_actions() const { return stale_actions_; }
  int64_t resent_steps() const { return resent_steps_; }
  int64_t bad_actions() const { return bad_actions_; }
  /// Real time: steps expired, and final actions that came after their
  /// step expired.
  int64_t expired_steps() const { return expired_steps_; }
  int64_t late_actions() const { return late_actions_; }

 private:
  Eigen::VectorXd action_min_, action_max_;
  Timing timing_;
  SilenceWatch arbiter_;
  int64_t awaited_step_ = -1;
  bool arrived_ = false;
  final_action_t action_{};
  step_t last_step_{};
  int64_t last_sent_us_ = 0;
  int64_t stale_actions_ = 0;
  int64_t resent_steps_ = 0;
  int64_t bad_actions_ = 0;
  // Steps expired lately (real time), to tell a late action from a stale
  // one; the oldest are forgotten.
  std::deque<int64_t> expired_;
  int64_t expired_steps_ = 0;
  int64_t late_actions_ = 0;
};

}  // namespace hbf
