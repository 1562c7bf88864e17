#include "sim/observation_encoding.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(ObservationEncodingTest, NormalisesAndReplacesFlaggedDimensions) {
  const ObservationEncoding enc(Eigen::Vector3d(-1, 0, -10),
                                Eigen::Vector3d(1, 2 * M_PI, 10),
                                {false, true, false});
  EXPECT_EQ(enc.InputDim(), 3);
  EXPECT_EQ(enc.EncodedDim(), 4);
  const Eigen::VectorXd out = enc.Encode(Eigen::Vector3d(0.5, M_PI / 2, -5));
  ASSERT_EQ(out.size(), 4);
  EXPECT_DOUBLE_EQ(out[0], 0.75);
  // n = 1/4 -> (sin(pi/2), cos(pi/2)).
  EXPECT_NEAR(out[1], 1.0, 1e-15);
  EXPECT_NEAR(out[2], 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(out[3], 0.25);
}

TEST(ObservationEncodingTest, DoesNotClip) {
  const ObservationEncoding enc(Eigen::VectorXd::Constant(1, 0),
                                Eigen::VectorXd::Constant(1, 1), {});
  EXPECT_DOUBLE_EQ(enc.Encode(Eigen::VectorXd::Constant(1, 3.0))[0], 3.0);
  EXPECT_EQ(enc.EncodedDim(), 1);
}

TEST(ObservationEncodingTest, RejectsInconsistentArguments) {
  EXPECT_THROW(
      ObservationEncoding(Eigen::Vector2d(0, 0), Eigen::VectorXd::Ones(1), {}),
      std::invalid_argument);
  EXPECT_THROW(
      ObservationEncoding(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), {true}),
      std::invalid_argument);
  EXPECT_THROW(
      ObservationEncoding(Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 1), {}),
      std::invalid_argument);
  const ObservationEncoding enc(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1),
                                {});
  EXPECT_THROW(enc.Encode(Eigen::Vector3d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace hbf
