#include "run/episode_loop.h"

#include <utility>

namespace hbf {

namespace {

Eigen::VectorXd Wire(const Eigen::VectorXd& x, bool float32_wire) {
  return float32_wire ? Eigen::VectorXd(x.cast<float>().cast<double>()) : x;
}

}  // namespace

EpisodeOutcome RunEpisode(Environment* env, bool test, bool float32_wire,
                          EpisodeDriver* driver) {
  env->Reset(test);
  EpisodeOutcome outcome;
  Eigen::VectorXd action(env->Spec().action_dim);
  Eigen::VectorXd obs = Wire(env->EncodedObservation(), float32_wire);
  EpisodeStep first;
  first.test = test;
  first.observation = &obs;
  if (!driver->OnStep(first, &action)) return outcome;
  while (true) {
    Eigen::VectorXd applied = Wire(action, float32_wire);
    const StepResult result = env->Step(applied);
    if (result.applied_action.size() == applied.size()) {
      applied = Wire(result.applied_action, float32_wire);
    }
    outcome.steps++;
    outcome.episode_return += result.reward;
    const bool end = result.absorbing || result.timeout;
    const Eigen::VectorXd next_obs =
        Wire(env->EncodedObservation(), float32_wire);
    EpisodeStep step;
    step.episode_step = outcome.steps;
    step.test = test;
    step.observation = &next_obs;
    step.has_transition = true;
    step.prev_observation = &obs;
    step.prev_action = &applied;
    step.reward = result.reward;
    step.absorbing = result.absorbing;
    step.timeout = result.timeout;
    step.needs_action = !end;
    if (!driver->OnStep(step, &action)) return outcome;
    if (end) {
      outcome.absorbed = result.absorbing;
      break;
    }
    obs = next_obs;
  }
  outcome.finished = true;
  return outcome;
}

}  // namespace hbf
