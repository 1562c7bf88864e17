#include "learner/exploration_noise.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(ExplorationNoiseTest, GaussianIsIidWithSigma) {
  ExplorationNoise noise(NoiseKind::kGaussian, 1, 0.7, 0.15, 3);
  const int n = 20000;
  double sum = 0, sum2 = 0, lag = 0, prev = 0;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(1);
    noise.Apply(a);
    sum += a[0];
    sum2 += a[0] * a[0];
    lag += a[0] * prev;
    prev = a[0];
  }
  EXPECT_NEAR(sum / n, 0, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.7, 0.02);
  EXPECT_NEAR(lag / n, 0, 0.02);  // no memory
}

TEST(ExplorationNoiseTest, OrnsteinUhlenbeckRecursionAndReset) {
  ExplorationNoise ou(NoiseKind::kOu, 2, 0.5, 0.15, 9);
  Rng mirror(9);
  Eigen::VectorXd n = Eigen::VectorXd::Zero(2);
  for (int t = 0; t < 50; ++t) {
    Eigen::VectorXd a = Eigen::VectorXd::Constant(2, 1.0);
    ou.Apply(a);
    for (int i = 0; i < 2; ++i) {
      n[i] = 0.85 * n[i] + 0.5 * mirror.Normal();
      EXPECT_NEAR(a[i], 1.0 + n[i], 1e-12);
    }
  }
  ou.Reset();
  EXPECT_TRUE(ou.state().isZero());
  Eigen::VectorXd a = Eigen::VectorXd::Zero(2);
  ou.Apply(a);
  EXPECT_NEAR(a[0], 0.5 * mirror.Normal(), 1e-12);
}

}  // namespace
}  // namespace hbf
