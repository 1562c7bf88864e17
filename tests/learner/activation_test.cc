#include "learner/activation.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(ActivationTest, NamesRoundTrip) {
  for (const auto& name : ActivationNames()) {
    EXPECT_EQ(ActivationName(ParseActivation(name)), name);
  }
  EXPECT_THROW(ParseActivation("swish"), std::invalid_argument);
}

TEST(ActivationTest, Values) {
  Eigen::MatrixXf z(3, 2);
  z << -1, 2, 0.5f, -3, 0, 1;
  Eigen::MatrixXf y = z;
  ApplyActivation(Activation::kRelu, y);
  EXPECT_FLOAT_EQ(y(0, 0), 0);
  EXPECT_FLOAT_EQ(y(1, 0), 0.5f);
  EXPECT_FLOAT_EQ(y(0, 1), 2);
  y = z;
  ApplyActivation(Activation::kElu, y);
  EXPECT_NEAR(y(0, 0), std::exp(-1.0) - 1, 1e-6);
  EXPECT_FLOAT_EQ(y(0, 1), 2);
  y = z;
  ApplyActivation(Activation::kSigmoid, y);
  EXPECT_NEAR(y(1, 0), 1 / (1 + std::exp(-0.5)), 1e-6);
  y = z;
  ApplyActivation(Activation::kTanh, y);
  EXPECT_NEAR(y(1, 1), std::tanh(-3.0), 1e-6);
  y = z;
  ApplyActivation(Activation::kSoftmax, y);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(y.col(j).sum(), 1.0, 1e-6);
    double denom = 0;
    for (int i = 0; i < 3; ++i) denom += std::exp(z(i, j));
    EXPECT_NEAR(y(0, j), std::exp(z(0, j)) / denom, 1e-6);
  }
  // Softmax does not overflow on large inputs.
  Eigen::MatrixXf big = Eigen::MatrixXf::Constant(4, 1, 1000.0f);
  ApplyActivation(Activation::kSoftmax, big);
  EXPECT_NEAR(big(0, 0), 0.25, 1e-6);
  y = z;
  ApplyActivation(Activation::kLinear, y);
  EXPECT_EQ(y, z);
}

}  // namespace
}  // namespace hbf
