#include "plant/environment_plant.h"

#include <utility>

namespace hbf {

EnvironmentPlant::EnvironmentPlant(std::unique_ptr<Environment> env,
                                   std::string name)
    : env_(std::move(env)), name_(std::move(name)) {
  if (name_.empty()) name_ = env_->Spec().name;
}

PlantDescription EnvironmentPlant::Describe() const {
  const EnvSpec& spec = env_->Spec();
  PlantDescription d;
  d.name = name_;
  d.control_step_s = spec.control_step_s;
  d.max_episode_steps = spec.max_episode_steps;
  d.action_min = spec.action_min;
  d.action_max = spec.action_max;
  d.state_dim = spec.state_dim;
  d.already_encoded = true;
  d.observation_dim = spec.encoded_dim;
  return d;
}

void EnvironmentPlant::Seed(int64_t seed) {
  env_->Seed(static_cast<uint64_t>(seed));
}

PlantOutput EnvironmentPlant::Output(const StepResult& result) const {
  PlantOutput out;
  out.observation = env_->EncodedObservation();
  out.state = env_->State();
  out.reward = result.reward;
  out.absorbing = result.absorbing;
  out.timeout = result.timeout;
  return out;
}

PlantOutput EnvironmentPlant::Reset(bool test) {
  env_->Reset(test);
  return Output(StepResult{});
}

PlantOutput EnvironmentPlant::Step(const Eigen::VectorXd& action) {
  return Output(env_->Step(action));
}

}  // namespace hbf
