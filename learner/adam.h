#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace hbf {

/// Adam with TensorFlow 1 semantics (tf.train.AdamOptimizer): with step t
/// counted from 1, lr_t = lr * sqrt(1 - beta2^t) / (1 - beta1^t),
/// m <- beta1 m + (1 - beta1) g, v <- beta2 v + (1 - beta2) g^2, and
/// theta <- theta - lr_t m / (sqrt(v) + epsilon) (epsilon outside the bias
/// correction, as TF applies it).
class Adam {
 public:
  static constexpr double kBeta1 = 0.9;
  static constexpr double kBeta2 = 0.999;
  static constexpr double kEpsilon = 1e-8;

  Adam(int size, double learning_rate);

  /// One descent step on `params` along the gradient `grads`.
  void Step(Eigen::VectorXf* params, const Eigen::VectorXf& grads);

  double learning_rate() const { return learning_rate_; }
  int64_t steps() const { return steps_; }
  const Eigen::VectorXf& m() const { return m_; }
  const Eigen::VectorXf& v() const { return v_; }

  double beta1_power() const { return beta1_power_; }
  double beta2_power() const { return beta2_power_; }

  /// Restores the state saved in a checkpoint (the powers are kept rather
  /// than recomputed so that a restored run is bit-identical). Sizes must
  /// match.
  void SetState(int64_t steps, double beta1_power, double beta2_power,
                const Eigen::VectorXf& m, const Eigen::VectorXf& v);

 private:
  double learning_rate_;
  int64_t steps_ = 0;
  double beta1_power_ = 1.0;  // beta1^steps, kept in double
  double beta2_power_ = 1.0;
  Eigen::VectorXf m_;
  Eigen::VectorXf v_;
};

}  // namespace hbf
