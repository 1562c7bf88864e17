#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "common/random.h"

namespace hbf {

/// A minibatch, one sample per column, in the networks' float32.
struct Minibatch {
  Minibatch(int obs_dim, int action_dim, int batch);
  Eigen::MatrixXf obs;              // obs_dim x batch, encoded observations
  Eigen::MatrixXf action;           // action_dim x batch, normalised to [-1, 1]
  Eigen::RowVectorXf reward;        // unscaled rewards
  Eigen::MatrixXf next_obs;         // obs_dim x batch
  Eigen::RowVectorXf continuation;  // 0 for absorbing transitions, else 1
  int size() const { return static_cast<int>(obs.cols()); }
};

/// The replay memory: a FIFO ring buffer of transitions (the oldest is
/// overwritten when full), sampled uniformly with replacement. Storage for
/// the whole capacity is reserved at construction (pages are touched only
/// when written).
class ReplayMemory {
 public:
  ReplayMemory(int capacity, int obs_dim, int action_dim);

  int capacity() const { return capacity_; }
  int size() const { return size_; }
  int obs_dim() const { return static_cast<int>(obs_.rows()); }
  int action_dim() const { return static_cast<int>(action_.rows()); }
  /// Slot the next transition goes to.
  int head() const { return head_; }

  /// Stores one transition. `action` is normalised to [-1, 1].
  void Add(const Eigen::Ref<const Eigen::VectorXf>& obs,
           const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
           const Eigen::Ref<const Eigen::VectorXf>& next_obs, bool absorbing);

  /// Fills every column of `batch` with a transition drawn uniformly with
  /// replacement: one rng->UniformInt(size()) per column, in column order.
  /// Requires size() > 0.
  void Sample(Rng* rng, Minibatch* batch) const;

  /// The stored columns, oldest layout as in memory (for checkpoints).
  const Eigen::MatrixXf& obs() const { return obs_; }
  const Eigen::MatrixXf& action() const { return action_; }
  const Eigen::VectorXf& reward() const { return reward_; }
  const Eigen::MatrixXf& next_obs() const { return next_obs_; }
  const Eigen::VectorXf& continuation() const { return continuation_; }
  Eigen::MatrixXf& mutable_obs() { return obs_; }
  Eigen::MatrixXf& mutable_action() { return action_; }
  Eigen::VectorXf& mutable_reward() { return reward_; }
  Eigen::MatrixXf& mutable_next_obs() { return next_obs_; }
  Eigen::VectorXf& mutable_continuation() { return continuation_; }
  /// Sets the fill state after the columns were restored.
  void SetFill(int size, int head);
  /// Forgets every transition.
  void Clear() { SetFill(0, 0); }

 private:
  int capacity_;
  int size_ = 0;
  int head_ = 0;
  Eigen::MatrixXf obs_;
  Eigen::MatrixXf action_;
  Eigen::VectorXf reward_;
  Eigen::MatrixXf next_obs_;
  Eigen::VectorXf continuation_;
};

}  // namespace hbf
