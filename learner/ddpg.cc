#include "learner/ddpg.h"

#include <cmath>

#include "common/check.h"

namespace hbf {
namespace {

Network MakeActor(const DdpgConfig& c, int obs_dim, int action_dim) {
  return Network(obs_dim, {c.layer1, c.layer2, action_dim},
                 {c.activation, c.activation, Activation::kTanh});
}

Network MakeCritic(const DdpgConfig& c, int obs_dim, int action_dim) {
  return Network(obs_dim, {c.layer1, c.layer2, 1},
                 {c.activation, c.activation, Activation::kLinear},
                 /*side_layer=*/1, /*side_inputs=*/action_dim);
}

}  // namespace

Ddpg::Ddpg(const DdpgConfig& config, int obs_dim, int action_dim,
           uint64_t init_seed)
    : config_(config),
      obs_dim_(obs_dim),
      action_dim_(action_dim),
      actor_(MakeActor(config, obs_dim, action_dim)),
      critic_(MakeCritic(config, obs_dim, action_dim)),
      actor_adam_(actor_.parameter_count(), config.actor_lr),
      critic_adam_(critic_.parameter_count(), config.critic_lr),
      batch_(obs_dim, action_dim, config.batch_size),
      actor_ws_(actor_.MakeWorkspace(config.batch_size)),
      critic_ws_(critic_.MakeWorkspace(config.batch_size)),
      policy_ws_(actor_.MakeWorkspace(1)),
      y_(Eigen::RowVectorXf::Zero(config.batch_size)),
      policy_out_(Eigen::VectorXf::Zero(action_dim)) {
  HBF_CHECK(obs_dim > 0 && action_dim > 0);
  Rng rng(init_seed);
  actor_.InitGlorot(&rng);
  critic_.InitGlorot(&rng);
  actor_target_ = actor_.params();
  critic_target_ = critic_.params();
  if (config.grl_target_init) {
    // The original builds the target graph with its own random weights and
    // then synchronises once with rate tau.
    Network actor_draw = MakeActor(config, obs_dim, action_dim);
    Network critic_draw = MakeCritic(config, obs_dim, action_dim);
    actor_draw.InitGlorot(&rng);
    critic_draw.InitGlorot(&rng);
    actor_target_ = actor_draw.params();
    critic_target_ = critic_draw.params();
    SoftUpdateTargets();
  }
}

void Ddpg::ComputeTargets() {
  actor_.Input(&actor_ws_) = batch_.next_obs;
  actor_.Forward(actor_target_, &actor_ws_);
  critic_.Input(&critic_ws_) = batch_.next_obs;
  critic_.SideInput(&critic_ws_) = actor_.Output(actor_ws_);
  critic_.Forward(critic_target_, &critic_ws_);
  const float scale = static_cast<float>(config_.reward_scale);
  const float gamma = static_cast<float>(config_.gamma);
  y_ = scale * batch_.reward +
       gamma * batch_.continuation.cwiseProduct(critic_.Output(critic_ws_));
}

double Ddpg::CriticLoss(bool gradients) {
  critic_.Input(&critic_ws_) = batch_.obs;
  critic_.SideInput(&critic_ws_) = batch_.action;
  critic_.Forward(&critic_ws_);
  const int n = batch_.size();
  Eigen::MatrixXf& dq = critic_.OutputGrad(&critic_ws_);
  dq = critic_.Output(critic_ws_) - y_;
  const double loss = static_cast<double>(dq.squaredNorm()) / n;
  if (gradients) {
    dq *= 2.0f / static_cast<float>(n);
    critic_.BackwardParameters(&critic_ws_);
  }
  return loss;
}

double Ddpg::ActorLoss(bool gradients, double* mean_q) {
  actor_.Input(&actor_ws_) = batch_.obs;
  actor_.Forward(&actor_ws_);
  critic_.Input(&critic_ws_) = batch_.obs;
  critic_.SideInput(&critic_ws_) = actor_.Output(actor_ws_);
  critic_.Forward(&critic_ws_);
  const double sum_q = static_cast<double>(critic_.Output(critic_ws_).sum());
  if (mean_q != nullptr) *mean_q = sum_q / batch_.size();
  if (gradients) {
    // d(-sum Q)/dQ = -1 per sample: summed over the batch, as the original.
    critic_.OutputGrad(&critic_ws_).setConstant(-1.0f);
    critic_.BackwardSideInput(&critic_ws_);
    actor_.OutputGrad(&actor_ws_) = critic_.SideInputGrad(&critic_ws_);
    actor_.BackwardParameters(&actor_ws_);
  }
  return -sum_q;
}

void Ddpg::SoftUpdateTargets() {
  const float tau = static_cast<float>(config_.tau);
  actor_target_ += tau * (actor_.params() - actor_target_);
  critic_target_ += tau * (critic_.params() - critic_target_);
}

Ddpg::UpdateResult Ddpg::Update() {
  UpdateResult result;
  ComputeTargets();
  result.critic_loss = CriticLoss(/*gradients=*/true);
  if (!std::isfinite(result.critic_loss)) {
    result.finite = false;
    return result;
  }
  critic_adam_.Step(&critic_.params(), critic_.grads());
  const double objective = ActorLoss(/*gradients=*/true, &result.mean_q);
  if (!std::isfinite(objective)) {
    result.finite = false;
    return result;
  }
  actor_adam_.Step(&actor_.params(), actor_.grads());
  ++updates_;
  if (++target_counter_ >= config_.target_interval) {
    SoftUpdateTargets();
    target_counter_ = 0;
  }
  return result;
}

const Eigen::VectorXf& Ddpg::Policy(
    const Eigen::Ref<const Eigen::VectorXf>& obs) {
  HBF_CHECK(obs.size() == obs_dim_);
  actor_.Input(&policy_ws_).col(0) = obs;
  actor_.Forward(&policy_ws_);
  policy_out_ = actor_.Output(policy_ws_).col(0);
  return policy_out_;
}

void Ddpg::SetCounters(int64_t updates, int target_counter) {
  HBF_CHECK(updates >= 0 && target_counter >= 0);
  updates_ = updates;
  target_counter_ = target_counter;
}

}  // namespace hbf
