#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include <Eigen/Core>

#include "common/pi_mutex.h"
#include "learner/ddpg_agent.h"
#include "learner/policy_snapshot.h"

namespace hbf {

/// One shared transition (s, a, r, s', absorbing) as a learner receives it;
/// `action` is the executed action in action units.
struct Transition {
  Eigen::VectorXd obs;
  Eigen::VectorXd action;
  double reward = 0;
  Eigen::VectorXd next_obs;
  bool absorbing = false;
};

/// A real-time learner's training (docs/real-time.md, "Learners"): a thread
/// of its own that stores the transitions handed to it and runs the
/// minibatch updates they are owed, one at a time, at most at the
/// configured replay ratio and as fast as the CPU allows, publishing the
/// actor's weights to a PolicySnapshot after every update. When it falls
/// more than `max_owed_updates` behind, the oldest owed updates are dropped
/// (counted): training on the newest transitions matters more than paying
/// an ever-growing debt.
///
/// Its locks inherit priority (PiMutex): the real-time acting thread never
/// waits behind a SCHED_IDLE trainer that the scheduler does not run.
///
/// The agent belongs to the thread while it runs: other threads reach it
/// only through WithAgent() (e.g. a checkpoint), read its figures from
/// report(), and use its exploration noise (which training never touches).
class BackgroundTrainer {
 public:
  /// What the trainer did, as of its last update.
  struct Report {
    LearnerStats stats;           // the agent's, window since the last reset
    int64_t replay_size = 0;      // transitions held
    int64_t owed_updates = 0;     // updates owed, not yet done
    int64_t dropped_updates = 0;  // updates dropped beyond the backlog limit
  };

  /// `background_priority`: the thread asks for SCHED_IDLE (nice 19 where
  /// refused). Starts the thread.
  BackgroundTrainer(DdpgAgent* agent, PolicySnapshot* snapshot,
                    int64_t max_owed_updates, bool background_priority);
  ~BackgroundTrainer();
  BackgroundTrainer(const BackgroundTrainer&) = delete;
  BackgroundTrainer& operator=(const BackgroundTrainer&) = delete;

  /// Hands a transition over (never waits for an update).
  void Add(Transition transition);

  /// Runs `fn` on the agent between two updates, the thread held meanwhile.
  void WithAgent(const std::function<void(DdpgAgent&)>& fn);

  /// The report as of now (copies a few numbers, never allocates).
  Report report() const;

  /// What the scheduler granted the training thread (set before the
  /// constructor returns).
  const std::string& priority() const { return priority_; }

  /// Starts a new stats window (e.g. at an episode end) before the next
  /// update.
  void ResetWindow();

  /// Blocks until every transition handed over is stored and no update is
  /// owed, or `timeout_us` passed; returns whether it caught up (tests).
  bool WaitIdle(int64_t timeout_us);

  /// Stops the thread after the update in progress (idempotent).
  void Stop();

 private:
  void Loop(bool background_priority);
  void PublishReport(int64_t dropped_updates);

  DdpgAgent* agent_;
  PolicySnapshot* snapshot_;
  int64_t max_owed_updates_;

  mutable PiMutex queue_mutex_;
  std::condition_variable_any wake_;
  std::condition_variable_any idle_;
  std::deque<Transition> queue_;
  bool stop_ = false;
  bool reset_window_ = false;
  bool idle_now_ = true;

  PiMutex agent_mutex_;  // held by the thread for each store or update

  mutable PiMutex report_mutex_;
  std::condition_variable_any started_;
  Report report_;
  std::string priority_;

  std::thread thread_;
};

}  // namespace hbf
