#include "learner/ddpg_agent.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "common/check.h"
#include "common/clock.h"
#include "learner/action_scaling.h"
#include "learner/checkpoint.h"

namespace hbf {
namespace {

const DdpgConfig& Checked(const DdpgConfig& config, int obs_dim,
                          const Eigen::VectorXd& action_min,
                          const Eigen::VectorXd& action_max) {
  ValidateOrThrow(config);
  if (obs_dim <= 0) {
    throw std::invalid_argument("observation width must be positive, got " +
                                std::to_string(obs_dim));
  }
  if (action_min.size() == 0 || action_min.size() != action_max.size()) {
    throw std::invalid_argument(
        "action bounds must be non-empty and of equal width");
  }
  for (Eigen::Index i = 0; i < action_min.size(); ++i) {
    if (!std::isfinite(action_min[i]) || !std::isfinite(action_max[i]) ||
        !(action_min[i] < action_max[i])) {
      throw std::invalid_argument("action bound " + std::to_string(i) +
                                  " must be finite with min < max");
    }
  }
  return config;
}

// Stream ids derived from the member seed.
constexpr uint64_t kInitStream = 1;
constexpr uint64_t kNoiseStream = 2;

}  // namespace

DdpgAgent::DdpgAgent(const DdpgConfig& config, int obs_dim,
                     const Eigen::VectorXd& action_min,
                     const Eigen::VectorXd& action_max, uint64_t member_seed,
                     uint64_t replay_seed)
    : ddpg_(Checked(config, obs_dim, action_min, action_max), obs_dim,
            static_cast<int>(action_min.size()),
            Rng::Derived(member_seed, kInitStream).NextU64()),
      memory_(config.memory_size, obs_dim, static_cast<int>(action_min.size())),
      noise_(config.noise, static_cast<int>(action_min.size()),
             config.noise_sigma, config.noise_theta,
             Rng::Derived(member_seed, kNoiseStream).NextU64()),
      replay_rng_(replay_seed),
      action_min_(action_min),
      action_max_(action_max),
      obs_f_(obs_dim),
      next_obs_f_(obs_dim),
      action_f_(action_min.size()) {}

Eigen::VectorXd DdpgAgent::Act(const Eigen::Ref<const Eigen::VectorXd>& obs,
                               bool explore) {
  HBF_CHECK(obs.size() == obs_dim());
  obs_f_ = obs.cast<float>();
  Eigen::VectorXd action;
  if (!ScaleToAction(ddpg_.Policy(obs_f_), action_min_, action_max_,
                     explore ? &noise_ : nullptr, &action)) {
    ++stats_.nonfinite_actions;
  }
  return action;
}

void DdpgAgent::Observe(const Eigen::Ref<const Eigen::VectorXd>& obs,
                        const Eigen::Ref<const Eigen::VectorXd>& action,
                        double reward,
                        const Eigen::Ref<const Eigen::VectorXd>& next_obs,
                        bool absorbing) {
  if (!learning_) return;
  Remember(obs, action, reward, next_obs, absorbing);
  ++stats_.transitions;
  if (memory_.size() >= config().observation_steps) ++steps_since_warmup_;
}

void DdpgAgent::Remember(const Eigen::Ref<const Eigen::VectorXd>& obs,
                         const Eigen::Ref<const Eigen::VectorXd>& action,
                         double reward,
                         const Eigen::Ref<const Eigen::VectorXd>& next_obs,
                         bool absorbing) {
  if (!learning_) return;
  HBF_CHECK(obs.size() == obs_dim() && next_obs.size() == obs_dim() &&
            action.size() == action_dim());
  obs_f_ = obs.cast<float>();
  next_obs_f_ = next_obs.cast<float>();
  for (int i = 0; i < action_dim(); ++i) {
    const double lo = action_min_[i];
    const double hi = action_max_[i];
    const double clipped = std::min(std::max(action[i], lo), hi);
    action_f_[i] = static_cast<float>(-1.0 + 2.0 * (clipped - lo) / (hi - lo));
  }
  memory_.Add(obs_f_, action_f_, static_cast<float>(reward), next_obs_f_,
              absorbing);
}

int DdpgAgent::Train(int max_updates) {
  if (!learning_ || stats_.diverged || max_updates <= 0) return 0;
  const int64_t owed = steps_since_warmup_ * config().replay_steps;
  if (samples_replayed_ >= owed) return 0;
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = ThreadCpuSeconds();
  int done = 0;
  while (samples_replayed_ < owed && done < max_updates) {
    memory_.Sample(&replay_rng_, &ddpg_.batch());
    const Ddpg::UpdateResult result = ddpg_.Update();
    samples_replayed_ += config().batch_size;
    if (!result.finite) {
      ++stats_.nonfinite;
      stats_.diverged = true;
      break;
    }
    ++done;
    ++stats_.updates;
    ++stats_.window_updates;
    stats_.window_critic_loss_sum += result.critic_loss;
    stats_.window_q_sum += result.mean_q;
  }
  stats_.window_update_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  stats_.window_update_cpu_s += ThreadCpuSeconds() - cpu_start;
  return done;
}

int64_t DdpgAgent::owed_updates() const {
  if (!learning_ || stats_.diverged) return 0;
  const int64_t owed = steps_since_warmup_ * config().replay_steps;
  if (samples_replayed_ >= owed) return 0;
  return (owed - samples_replayed_ + config().batch_size - 1) /
         config().batch_size;
}

int64_t DdpgAgent::DropOwedUpdates(int64_t keep) {
  const int64_t owed = steps_since_warmup_ * config().replay_steps;
  if (samples_replayed_ >= owed) return 0;
  const int64_t batches = (owed - samples_replayed_ + config().batch_size - 1) /
                          config().batch_size;
  const int64_t dropped = batches - std::max<int64_t>(0, keep);
  if (dropped <= 0) return 0;
  samples_replayed_ += dropped * config().batch_size;
  return dropped;
}

void DdpgAgent::WriteState(CheckpointWriter* out, bool include_replay) const {
  const Ddpg& d = ddpg_;
  out->Vector(d.actor().params());
  out->Vector(d.critic().params());
  out->Vector(d.actor_target());
  out->Vector(d.critic_target());
  for (const Adam* adam : {&d.actor_adam(), &d.critic_adam()}) {
    out->I64(adam->steps());
    out->F64(adam->beta1_power());
    out->F64(adam->beta2_power());
    out->Vector(adam->m());
    out->Vector(adam->v());
  }
  out->I64(d.updates());
  out->I64(d.target_counter());
  out->I64(steps_since_warmup_);
  out->I64(samples_replayed_);
  out->I64(stats_.transitions);
  out->I64(stats_.updates);
  out->I64(stats_.nonfinite);
  out->U8(stats_.diverged ? 1 : 0);
  out->I64(stats_.nonfinite_actions);
  out->RngState(noise_.rng());
  out->VectorD(noise_.state());
  out->RngState(replay_rng_);
  out->U8(include_replay ? 1 : 0);
  if (include_replay) {
    const ReplayMemory& m = memory_;
    out->I64(m.capacity());
    out->I64(m.size());
    out->I64(m.head());
    // Only the filled columns: [0, size) is the stored set in both cases.
    const size_t n = static_cast<size_t>(m.size());
    out->Floats(m.obs().data(), n * m.obs_dim());
    out->Floats(m.action().data(), n * m.action_dim());
    out->Floats(m.reward().data(), n);
    out->Floats(m.next_obs().data(), n * m.obs_dim());
    out->Floats(m.continuation().data(), n);
  }
}

void DdpgAgent::ReadState(CheckpointReader* in) {
  Ddpg& d = ddpg_;
  in->Vector(&d.actor().params(), "actor parameters");
  in->Vector(&d.critic().params(), "critic parameters");
  in->Vector(&d.actor_target(), "actor target");
  in->Vector(&d.critic_target(), "critic target");
  for (Adam* adam : {&d.actor_adam(), &d.critic_adam()}) {
    const int64_t steps = in->I64();
    const double b1 = in->F64();
    const double b2 = in->F64();
    Eigen::VectorXf m(adam->m().size());
    Eigen::VectorXf v(adam->v().size());
    in->Vector(&m, "Adam m");
    in->Vector(&v, "Adam v");
    if (steps < 0) in->Fail("negative Adam step count");
    adam->SetState(steps, b1, b2, m, v);
  }
  const int64_t updates = in->I64();
  const int64_t target_counter = in->I64();
  if (updates < 0 || target_counter < 0 ||
      target_counter >= config().target_interval) {
    in->Fail("bad update counters");
  }
  d.SetCounters(updates, static_cast<int>(target_counter));
  steps_since_warmup_ = in->I64();
  samples_replayed_ = in->I64();
  stats_ = LearnerStats();
  stats_.transitions = in->I64();
  stats_.updates = in->I64();
  stats_.nonfinite = in->I64();
  stats_.diverged = in->U8() != 0;
  stats_.nonfinite_actions = in->I64();
  in->RngState(&noise_.rng());
  in->VectorD(&noise_.mutable_state(), "noise state");
  in->RngState(&replay_rng_);
  const bool has_replay = in->U8() != 0;
  if (has_replay) {
    ReplayMemory& m = memory_;
    const int64_t capacity = in->I64();
    const int64_t size = in->I64();
    const int64_t head = in->I64();
    if (capacity != m.capacity() || size < 0 || size > capacity || head < 0 ||
        head >= capacity || (size < capacity && head != size)) {
      in->Fail("bad replay memory fill state");
    }
    const size_t n = static_cast<size_t>(size);
    in->Floats(m.mutable_obs().data(), n * m.obs_dim(), "replay observations");
    in->Floats(m.mutable_action().data(), n * m.action_dim(), "replay actions");
    in->Floats(m.mutable_reward().data(), n, "replay rewards");
    in->Floats(m.mutable_next_obs().data(), n * m.obs_dim(),
               "replay next observations");
    in->Floats(m.mutable_continuation().data(), n, "replay continuation");
    m.SetFill(static_cast<int>(size), static_cast<int>(head));
  } else {
    memory_.Clear();
  }
  if (!in->AtEnd()) in->Fail("unexpected bytes after the payload");
}

}  // namespace hbf
