#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "learner/exploration_noise.h"
#include "learner/network.h"
#include "learner/policy_snapshot.h"

namespace hbf {

/// A real-time learner's acting path: the actor's layout with its own
/// workspace, run on the newest weights of a PolicySnapshot, so a proposal
/// never waits for a minibatch update (docs/real-time.md, "Learners").
/// Allocates nothing per call. Used by one thread.
class ActingPolicy {
 public:
  /// `actor` gives the layout (its weights are not used);
  /// `action_min/max` are the action bounds.
  ActingPolicy(const Network& actor, Eigen::VectorXd action_min,
               Eigen::VectorXd action_max, PolicySnapshot* snapshot);

  /// The proposal for `obs` as DdpgAgent::Act() makes it, with the newest
  /// published weights; `noise` is applied when not null. Returns false
  /// when the actor's output was not finite (replaced by the centre of the
  /// bounds and counted).
  bool Act(const Eigen::Ref<const Eigen::VectorXd>& obs,
           ExplorationNoise* noise, Eigen::VectorXd* action);

  int64_t nonfinite_actions() const { return nonfinite_actions_; }
  PolicySnapshot& snapshot() { return *snapshot_; }

 private:
  Network actor_;
  Network::Workspace workspace_;
  Eigen::VectorXd action_min_, action_max_;
  PolicySnapshot* snapshot_;
  Eigen::VectorXf output_;
  int64_t nonfinite_actions_ = 0;
};

}  // namespace hbf
