#include "learner/replay_memory.h"

#include "common/check.h"

namespace hbf {

Minibatch::Minibatch(int obs_dim, int action_dim, int batch)
    : obs(Eigen::MatrixXf::Zero(obs_dim, batch)),
      action(Eigen::MatrixXf::Zero(action_dim, batch)),
      reward(Eigen::RowVectorXf::Zero(batch)),
      next_obs(Eigen::MatrixXf::Zero(obs_dim, batch)),
      continuation(Eigen::RowVectorXf::Zero(batch)) {}

ReplayMemory::ReplayMemory(int capacity, int obs_dim, int action_dim)
    : capacity_(capacity),
      obs_(obs_dim, capacity),
      action_(action_dim, capacity),
      reward_(capacity),
      next_obs_(obs_dim, capacity),
      continuation_(capacity) {
  HBF_CHECK(capacity > 0 && obs_dim > 0 && action_dim > 0);
}

void ReplayMemory::Add(const Eigen::Ref<const Eigen::VectorXf>& obs,
                       const Eigen::Ref<const Eigen::VectorXf>& action,
                       float reward,
                       const Eigen::Ref<const Eigen::VectorXf>& next_obs,
                       bool absorbing) {
  HBF_CHECK(obs.size() == obs_.rows() && next_obs.size() == obs_.rows() &&
            action.size() == action_.rows());
  obs_.col(head_) = obs;
  action_.col(head_) = action;
  reward_[head_] = reward;
  next_obs_.col(head_) = next_obs;
  continuation_[head_] = absorbing ? 0.0f : 1.0f;
  head_ = (head_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

void ReplayMemory::Sample(Rng* rng, Minibatch* batch) const {
  HBF_CHECK(size_ > 0);
  HBF_CHECK(batch->obs.rows() == obs_.rows() &&
            batch->action.rows() == action_.rows());
  for (int j = 0; j < batch->size(); ++j) {
    const auto i = static_cast<Eigen::Index>(
        rng->UniformInt(static_cast<uint64_t>(size_)));
    batch->obs.col(j) = obs_.col(i);
    batch->action.col(j) = action_.col(i);
    batch->reward[j] = reward_[i];
    batch->next_obs.col(j) = next_obs_.col(i);
    batch->continuation[j] = continuation_[i];
  }
}

void ReplayMemory::SetFill(int size, int head) {
  HBF_CHECK(size >= 0 && size <= capacity_ && head >= 0 && head < capacity_);
  HBF_CHECK(size == capacity_ || head == size);
  size_ = size;
  head_ = head;
}

}  // namespace hbf
