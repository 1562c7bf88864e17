#include "learner/adam.h"

#include <cmath>

#include "common/check.h"

namespace hbf {

Adam::Adam(int size, double learning_rate)
    : learning_rate_(learning_rate),
      m_(Eigen::VectorXf::Zero(size)),
      v_(Eigen::VectorXf::Zero(size)) {}

void Adam::Step(Eigen::VectorXf* params, const Eigen::VectorXf& grads) {
  HBF_CHECK(params->size() == m_.size() && grads.size() == m_.size());
  ++steps_;
  beta1_power_ *= kBeta1;
  beta2_power_ *= kBeta2;
  const float lr_t = static_cast<float>(
      learning_rate_ * std::sqrt(1.0 - beta2_power_) / (1.0 - beta1_power_));
  const float b1 = static_cast<float>(kBeta1);
  const float b2 = static_cast<float>(kBeta2);
  const float eps = static_cast<float>(kEpsilon);
  // One fused pass over the four vectors (memory bound).
  float* p = params->data();
  float* m = m_.data();
  float* v = v_.data();
  const float* g = grads.data();
  const Eigen::Index n = m_.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    m[i] = b1 * m[i] + (1.0f - b1) * g[i];
    v[i] = b2 * v[i] + (1.0f - b2) * g[i] * g[i];
    p[i] -= lr_t * m[i] / (std::sqrt(v[i]) + eps);
  }
}

void Adam::SetState(int64_t steps, double beta1_power, double beta2_power,
                    const Eigen::VectorXf& m, const Eigen::VectorXf& v) {
  HBF_CHECK(m.size() == m_.size() && v.size() == v_.size() && steps >= 0);
  steps_ = steps;
  beta1_power_ = beta1_power;
  beta2_power_ = beta2_power;
  m_ = m;
  v_ = v;
}

}  // namespace hbf
