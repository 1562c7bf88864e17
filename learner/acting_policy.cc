#include "learner/acting_policy.h"

#include <utility>

#include "common/check.h"
#include "learner/action_scaling.h"

namespace hbf {

ActingPolicy::ActingPolicy(const Network& actor, Eigen::VectorXd action_min,
                           Eigen::VectorXd action_max, PolicySnapshot* snapshot)
    : actor_(actor),
      workspace_(actor.MakeWorkspace(1)),
      action_min_(std::move(action_min)),
      action_max_(std::move(action_max)),
      snapshot_(snapshot),
      output_(actor.outputs()) {
  HBF_CHECK(snapshot_ != nullptr);
  HBF_CHECK(action_min_.size() == actor.outputs());
}

bool ActingPolicy::Act(const Eigen::Ref<const Eigen::VectorXd>& obs,
                       ExplorationNoise* noise, Eigen::VectorXd* action) {
  HBF_CHECK(obs.size() == actor_.inputs());
  const Eigen::VectorXf& params = snapshot_->Latest();
  HBF_CHECK(params.size() == actor_.parameter_count());
  actor_.Input(&workspace_).col(0) = obs.cast<float>();
  actor_.Forward(params, &workspace_);
  output_ = actor_.Output(workspace_).col(0);
  const bool finite =
      ScaleToAction(output_, action_min_, action_max_, noise, action);
  if (!finite) nonfinite_actions_++;
  return finite;
}

}  // namespace hbf
