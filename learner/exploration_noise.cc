#include "learner/exploration_noise.h"

#include "common/check.h"

namespace hbf {

ExplorationNoise::ExplorationNoise(NoiseKind kind, int dim, double sigma,
                                   double theta, uint64_t seed)
    : kind_(kind),
      sigma_(sigma),
      theta_(theta),
      rng_(seed),
      state_(Eigen::VectorXd::Zero(dim)) {}

void ExplorationNoise::Apply(Eigen::Ref<Eigen::VectorXd> action) {
  HBF_CHECK(action.size() == state_.size());
  for (Eigen::Index i = 0; i < action.size(); ++i) {
    const double draw = sigma_ * rng_.Normal();
    if (kind_ == NoiseKind::kGaussian) {
      action[i] += draw;
    } else {
      state_[i] = (1.0 - theta_) * state_[i] + draw;
      action[i] += state_[i];
    }
  }
}

}  // namespace hbf
