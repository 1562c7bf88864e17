#include "sim/pendulum.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sim/angles.h"

namespace hbf {
namespace {

Eigen::VectorXd U(double u) { return Eigen::VectorXd::Constant(1, u); }

TEST(PendulumTest, Spec) {
  const Pendulum env;
  const EnvSpec& spec = env.Spec();
  EXPECT_EQ(spec.name, "pendulum");
  EXPECT_EQ(spec.state_dim, 2);
  EXPECT_EQ(spec.observation_dim, 2);
  EXPECT_EQ(spec.encoded_dim, 3);
  EXPECT_EQ(spec.action_dim, 1);
  EXPECT_EQ(spec.action_min[0], -3);
  EXPECT_EQ(spec.action_max[0], 3);
  EXPECT_EQ(spec.max_episode_steps, 100);
  EXPECT_DOUBLE_EQ(spec.control_step_s, 0.03);
}

// Hanging down is an equilibrium (sin pi is 1e-16): every step costs
// -5 pi^2, and the timeout comes after exactly 100 steps.
TEST(PendulumTest, HangingFromTheTestStartReturnsMinus500PiSquared) {
  Pendulum env;
  env.Seed(7);
  env.Reset(/*test_episode=*/true);
  EXPECT_EQ(env.State()[0], M_PI);
  EXPECT_EQ(env.State()[1], 0.0);
  double total = 0;
  StepResult r;
  int steps = 0;
  do {
    r = env.Step(U(0));
    total += r.reward;
    ++steps;
    EXPECT_FALSE(r.absorbing);
    EXPECT_EQ(r.timeout, steps == 100) << steps;
  } while (!r.timeout && steps < 1000);
  EXPECT_EQ(steps, 100);
  EXPECT_EQ(env.EpisodeStep(), 100);
  const double expected = 100 * (-5 * M_PI * M_PI);
  EXPECT_NEAR(total, expected, 1e-9 * std::fabs(expected));
  EXPECT_NEAR(env.Time(), 3.0, 1e-12);
  EXPECT_THROW(env.Step(U(0)), std::logic_error);
}

TEST(PendulumTest, LearningStartsAreUniformOverTheCircle) {
  Pendulum env;
  env.Seed(3);
  double sum = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    env.Reset(false);
    const double theta = env.State()[0];
    EXPECT_GE(theta, M_PI);
    EXPECT_LT(theta, 3 * M_PI);
    EXPECT_EQ(env.State()[1], 0.0);
    sum += theta;
  }
  // Mean of U[pi, 3 pi) is 2 pi; its standard error is 2 pi/sqrt(12 n).
  EXPECT_NEAR(sum / n, 2 * M_PI, 5 * 2 * M_PI / std::sqrt(12.0 * n));
}

TEST(PendulumTest, EqualSeedsGiveEqualStarts) {
  Pendulum a, b;
  a.Seed(11);
  b.Seed(11);
  a.Reset(false);
  b.Reset(false);
  EXPECT_EQ(a.State(), b.State());
  b.Seed(12);
  b.Reset(false);
  EXPECT_NE(a.State(), b.State());
}

TEST(PendulumTest, ClipsTheVoltageAndChargesTheAppliedOne) {
  Pendulum a, b;
  a.ResetToState(Eigen::Vector2d(M_PI, 0));
  b.ResetToState(Eigen::Vector2d(M_PI, 0));
  const StepResult ra = a.Step(U(10));
  const StepResult rb = b.Step(U(3));
  EXPECT_EQ(a.State(), b.State());
  EXPECT_EQ(ra.reward, rb.reward);
}

TEST(PendulumTest, RewardReadsTheNextStateAndTheAction) {
  Pendulum env;
  env.ResetToState(Eigen::Vector2d(2.0, -1.5));
  const StepResult r = env.Step(U(1.5));
  const Eigen::VectorXd next = env.State();
  const double a = WrappedAngleFromUpright(next[0]);
  const double expected = -5 * a * a - 0.1 * next[1] * next[1] - 1.5 * 1.5;
  EXPECT_NEAR(r.reward, expected, 1e-12 * std::fabs(expected));
}

TEST(PendulumTest, PositiveVoltageAcceleratesPositively) {
  // At theta = pi gravity has no torque; thetaddot = K u / (R J) > 0.
  Pendulum env;
  env.ResetToState(Eigen::Vector2d(M_PI, 0));
  env.Step(U(3));
  EXPECT_GT(env.State()[1], 0);
  EXPECT_GT(env.State()[0], M_PI);
  const double acc = Pendulum::kTorqueConstant / Pendulum::kResistance * 3 /
                     Pendulum::kInertia;
  EXPECT_NEAR(Pendulum::Derivative({M_PI, 0, 0}, 3)[1], acc, 1e-9);
}

TEST(PendulumTest, ObservationWrapsTheAngle) {
  Pendulum env;
  env.ResetToState(Eigen::Vector2d(0.0, 1.0));  // upright
  EXPECT_NEAR(env.Observation()[0], M_PI, 1e-15);
  EXPECT_EQ(env.Observation()[1], 1.0);
  env.ResetToState(Eigen::Vector2d(2 * M_PI + 0.5, 0));
  EXPECT_NEAR(env.Observation()[0], M_PI + 0.5, 1e-12);
  env.ResetToState(Eigen::Vector2d(-M_PI / 2, 0));
  EXPECT_NEAR(env.Observation()[0], M_PI / 2, 1e-15);
}

TEST(PendulumTest, EncodingIsSinCosOfTheAngleAndNormalisedVelocity) {
  Pendulum env;
  for (double theta : {0.0, 1.0, 2.5, -2.0, 9.0}) {
    env.ResetToState(Eigen::Vector2d(theta, 6.0));
    const Eigen::VectorXd e = env.EncodedObservation();
    ASSERT_EQ(e.size(), 3);
    // sin a = -sin theta, cos a = -cos theta.
    EXPECT_NEAR(e[0], -std::sin(theta), 1e-12);
    EXPECT_NEAR(e[1], -std::cos(theta), 1e-12);
    EXPECT_NEAR(e[2], (6.0 + 12 * M_PI) / (24 * M_PI), 1e-15);
    EXPECT_GE(e[2], 0);
    EXPECT_LE(e[2], 1);
  }
}

TEST(PendulumTest, RejectsBadActionsAndStates) {
  Pendulum env;
  EXPECT_THROW(env.Step(U(0)), std::logic_error);  // before Reset
  env.Reset(true);
  EXPECT_THROW(env.Step(U(std::nan(""))), std::invalid_argument);
  EXPECT_THROW(env.Step(U(INFINITY)), std::invalid_argument);
  EXPECT_THROW(env.Step(Eigen::Vector2d(0, 0)), std::invalid_argument);
  EXPECT_THROW(env.ResetToState(Eigen::Vector3d::Zero()),
               std::invalid_argument);
}

}  // namespace
}  // namespace hbf
