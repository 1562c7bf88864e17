#pragma once

#include <climits>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "common/random.h"
#include "learner/ddpg.h"
#include "learner/ddpg_config.h"
#include "learner/exploration_noise.h"
#include "learner/replay_memory.h"

namespace hbf {

class CheckpointWriter;
class CheckpointReader;

/// What a learner reports about its training.
struct LearnerStats {
  int64_t transitions = 0;        // transitions stored (whole life)
  int64_t updates = 0;            // minibatch updates (whole life)
  int64_t nonfinite = 0;          // updates refused for a non-finite loss or Q
  bool diverged = false;          // training stopped after a non-finite value
  int64_t nonfinite_actions = 0;  // actor outputs replaced by the centre

  // Since the last ResetWindow() (e.g. per episode):
  int64_t window_updates = 0;
  double window_critic_loss_sum = 0;  // sum of per-update critic losses
  double window_q_sum = 0;            // sum of per-update mean Q(s, mu(s))
  double window_update_s = 0;         // wall seconds spent in Train()
  double window_update_cpu_s = 0;     // thread CPU seconds spent in Train()

  double MeanCriticLoss() const {
    return window_updates > 0 ? window_critic_loss_sum / window_updates : 0;
  }
  double MeanQ() const {
    return window_updates > 0 ? window_q_sum / window_updates : 0;
  }
  /// Mean wall time of one update in the window, microseconds.
  double MeanUpdateUs() const {
    return window_updates > 0 ? 1e6 * window_update_s / window_updates : 0;
  }
  /// Mean CPU time of one update in the window (this thread's, so time
  /// other processes ran while it was preempted is not in it), microseconds.
  double MeanUpdateCpuUs() const {
    return window_updates > 0 ? 1e6 * window_update_cpu_s / window_updates : 0;
  }
  void ResetWindow() {
    window_updates = 0;
    window_update_cpu_s = 0;
    window_critic_loss_sum = 0;
    window_q_sum = 0;
    window_update_s = 0;
  }
};

/// One DDPG learner: networks, targets, replay memory, exploration noise,
/// and the original's replay schedule. The calling order per environment
/// step is the original's: Act() for the new observation first, then
/// Observe() the previous transition, then Train().
///
/// Randomness: the weights and the noise come from `member_seed`; the
/// minibatch draws come from `replay_seed`, shared by the whole run, so
/// that learners with equal replay settings fed the same transitions draw
/// the same minibatches.
class DdpgAgent {
 public:
  /// Throws std::invalid_argument for an invalid config or bounds.
  DdpgAgent(const DdpgConfig& config, int obs_dim,
            const Eigen::VectorXd& action_min,
            const Eigen::VectorXd& action_max, uint64_t member_seed,
            uint64_t replay_seed);

  /// The proposal for `obs` (encoded observation), in action units and
  /// within the bounds: the actor's output rescaled to the bounds, plus
  /// exploration noise when `explore`, clipped. Never NaN: a non-finite
  /// actor output is replaced by the centre of the bounds (and counted).
  Eigen::VectorXd Act(const Eigen::Ref<const Eigen::VectorXd>& obs,
                      bool explore);

  /// Stores the transition (s, a, r, s', absorbing); `action` is the
  /// executed action in action units (clipped and normalised to [-1, 1]
  /// here). Does nothing while learning is off.
  void Observe(const Eigen::Ref<const Eigen::VectorXd>& obs,
               const Eigen::Ref<const Eigen::VectorXd>& action, double reward,
               const Eigen::Ref<const Eigen::VectorXd>& next_obs,
               bool absorbing);

  /// Puts a transition back into the replay memory exactly as Observe()
  /// stored it, without counting it or owing updates for it: a resumed
  /// member rebuilding its memory from the run's transition record, after
  /// its checkpoint restored the counters (docs/resume.md). Does nothing
  /// while learning is off.
  void Remember(const Eigen::Ref<const Eigen::VectorXd>& obs,
                const Eigen::Ref<const Eigen::VectorXd>& action, double reward,
                const Eigen::Ref<const Eigen::VectorXd>& next_obs,
                bool absorbing);

  /// Runs the minibatch updates owed after the last Observe(): none before
  /// observation_steps transitions are stored; after that, updates while
  /// samples_replayed < steps_since_warmup * replay_steps, each adding
  /// batch_size. Returns the number done. Does nothing while learning is
  /// off or after divergence. At most `max_updates` are done (a background
  /// trainer does one at a time); the rest stay owed.
  int Train(int max_updates = INT_MAX);

  /// Minibatch updates owed now (what Train() would do).
  int64_t owed_updates() const;

  /// Drops the updates owed so far but the last `keep` (a learner catching
  /// up on a backlog of transitions trains on the newest only; a background
  /// trainer that cannot keep up drops what is beyond its backlog limit);
  /// returns how many were dropped.
  int64_t DropOwedUpdates(int64_t keep = 0);

  /// Episode start: resets the OU noise state.
  void EpisodeStart() { noise_.Reset(); }

  void set_learning(bool learning) { learning_ = learning; }
  bool learning() const { return learning_; }
  bool diverged() const { return stats_.diverged; }

  const LearnerStats& stats() const { return stats_; }
  void ResetWindowStats() { stats_.ResetWindow(); }

  const DdpgConfig& config() const { return ddpg_.config(); }
  int obs_dim() const { return ddpg_.obs_dim(); }
  int action_dim() const { return ddpg_.action_dim(); }
  const Eigen::VectorXd& action_min() const { return action_min_; }
  const Eigen::VectorXd& action_max() const { return action_max_; }
  /// Environment steps counted since the replay memory reached
  /// observation_steps, and samples replayed since then.
  int64_t steps_since_warmup() const { return steps_since_warmup_; }
  int64_t samples_replayed() const { return samples_replayed_; }

  Ddpg& ddpg() { return ddpg_; }
  const Ddpg& ddpg() const { return ddpg_; }
  ReplayMemory& memory() { return memory_; }
  const ReplayMemory& memory() const { return memory_; }
  Rng& replay_rng() { return replay_rng_; }
  ExplorationNoise& noise() { return noise_; }

  /// Checkpoint payload (see checkpoint.h for the framing).
  void WriteState(CheckpointWriter* out, bool include_replay) const;
  /// Reads what WriteState wrote; the caller has checked the framing and
  /// that the file was written for the same config and shapes.
  void ReadState(CheckpointReader* in);

 private:
  Ddpg ddpg_;
  ReplayMemory memory_;
  ExplorationNoise noise_;
  Rng replay_rng_;
  Eigen::VectorXd action_min_;
  Eigen::VectorXd action_max_;
  Eigen::VectorXf obs_f_;
  Eigen::VectorXf next_obs_f_;
  Eigen::VectorXf action_f_;
  bool learning_ = true;
  int64_t steps_since_warmup_ = 0;
  int64_t samples_replayed_ = 0;
  LearnerStats stats_;
};

}  // namespace hbf
