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
  // One fused pass over the four vectors (memory bound). adam.cc is built
  // with -fno-math-errno so that this sqrt vectorises.
  float* p = params->data();
  float* m = m_.data();
  float* v = v_.data();
  const float* g = grads.data();
  const Eigen::Index n = m_.size();
#pragma GCC ivdep
  for (Eigen::Index i = 0; i < n; ++i) {
    const float mi = b1 * m[i] + (1.0f - b1) * g[i];
    const float vi = b2 * v[i] + (1.0f - b2) * g[i] * g[i];
    m[i] = mi;
    v[i] = vi;
    p[i] -= lr_t * mi / (std::sqrt(vi) + eps);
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
