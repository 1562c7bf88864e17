#include "learner/adam.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hbf {
namespace {

// TF1 AdamOptimizer by hand, in double.
TEST(AdamTest, MatchesTf1Formula) {
  const double lr = 0.01;
  Adam adam(2, lr);
  Eigen::VectorXf p(2);
  p << 1.0f, -2.0f;
  double q[2] = {1.0, -2.0}, m[2] = {0, 0}, v[2] = {0, 0};
  const double g_seq[3][2] = {{0.5, -1.0}, {0.25, 2.0}, {-0.1, 1e-3}};
  for (int t = 1; t <= 3; ++t) {
    Eigen::VectorXf g(2);
    g << float(g_seq[t - 1][0]), float(g_seq[t - 1][1]);
    adam.Step(&p, g);
    const double lr_t =
        lr * std::sqrt(1 - std::pow(0.999, t)) / (1 - std::pow(0.9, t));
    for (int i = 0; i < 2; ++i) {
      const double gi = g_seq[t - 1][i];
      m[i] = 0.9 * m[i] + 0.1 * gi;
      v[i] = 0.999 * v[i] + 0.001 * gi * gi;
      q[i] -= lr_t * m[i] / (std::sqrt(v[i]) + 1e-8);
    }
    EXPECT_NEAR(p[0], q[0], 1e-6);
    EXPECT_NEAR(p[1], q[1], 1e-6);
  }
  EXPECT_EQ(adam.steps(), 3);
  // The first step moves every parameter by about lr, whatever the scale.
  Adam fresh(1, lr);
  Eigen::VectorXf r = Eigen::VectorXf::Zero(1);
  fresh.Step(&r, Eigen::VectorXf::Constant(1, 1e4f));
  EXPECT_NEAR(r[0], -lr, 1e-6);
}

}  // namespace
}  // namespace hbf
