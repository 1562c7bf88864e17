#include "sim/cart_pole.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sim/angles.h"

namespace hbf {
namespace {

Eigen::VectorXd F(double f) { return Eigen::VectorXd::Constant(1, f); }

Eigen::VectorXd State4(double x, double theta, double xdot, double thetadot) {
  Eigen::VectorXd s(4);
  s << x, theta, xdot, thetadot;
  return s;
}

double RunEpisode(CartPole& env, double force, int* steps) {
  double total = 0;
  *steps = 0;
  StepResult r;
  do {
    r = env.Step(F(force));
    total += r.reward;
    ++*steps;
    EXPECT_FALSE(r.absorbing);
    EXPECT_EQ(r.timeout, *steps == 200) << *steps;
  } while (!r.timeout && *steps < 1000);
  return total;
}

TEST(CartPoleTest, Spec) {
  const CartPole env;
  EXPECT_EQ(env.Spec().name, "cart_pole");
  EXPECT_EQ(env.Spec().state_dim, 4);
  EXPECT_EQ(env.Spec().encoded_dim, 5);
  EXPECT_EQ(env.Spec().max_episode_steps, 200);
  EXPECT_EQ(env.Spec().action_max[0], 15);
  EXPECT_DOUBLE_EQ(env.Spec().control_step_s, 0.05);
}

// Exactly hanging is an equilibrium with either centripetal term; every step
// costs -pi^2 and the episode times out after 200 steps.
TEST(CartPoleTest, HangingEquilibriumReturnsMinus200PiSquared) {
  for (bool compat : {false, true}) {
    CartPole env(compat);
    env.ResetToState(State4(0, M_PI, 0, 0));
    int steps = 0;
    const double total = RunEpisode(env, 0, &steps);
    EXPECT_EQ(steps, 200);
    const double expected = -200 * M_PI * M_PI;
    EXPECT_NEAR(total, expected, 1e-9 * std::fabs(expected)) << compat;
  }
}

// From the test start (theta = pi +- 0.05) the pole swings with amplitude
// <= 0.05 rad: each angle cost a'^2 is within [(pi - 0.05)^2, pi^2], the
// velocity cost 0.1 thetadot^2 stays below 0.1 (0.05 w)^2 ~ 0.004 (w ~ 4
// rad/s), and the cart barely moves (m_p l / M ~ 0.05). So the return lies in
// [-200 (pi^2 + 0.01), -200 (pi - 0.05)^2] = [-1976, -1912].
TEST(CartPoleTest, LeftHangingFromTheTestStartReturnsAboutMinus1974) {
  CartPole env;
  env.Seed(5);
  for (int episode = 0; episode < 5; ++episode) {
    env.Reset(/*test_episode=*/true);
    EXPECT_NEAR(env.State()[1], M_PI, 0.05);
    int steps = 0;
    const double total = RunEpisode(env, 0, &steps);
    EXPECT_GE(total, -200 * (M_PI * M_PI + 0.01));
    EXPECT_LE(total, -200 * (M_PI - 0.05) * (M_PI - 0.05));
  }
}

TEST(CartPoleTest, StartsAreRandomisedInTestEpisodesToo) {
  CartPole env;
  env.Seed(1);
  env.Reset(true);
  const double a = env.State()[1];
  env.Reset(true);
  const double b = env.State()[1];
  EXPECT_NE(a, b);
  for (int i = 0; i < 500; ++i) {
    env.Reset(i % 2 == 0);
    EXPECT_GE(env.State()[1], M_PI - 0.05);
    EXPECT_LT(env.State()[1], M_PI + 0.05);
    EXPECT_EQ(env.State()[0], 0);
    EXPECT_EQ(env.State()[2], 0);
    EXPECT_EQ(env.State()[3], 0);
  }
}

TEST(CartPoleTest, GrlCompatUsesThetaSquaredInTheCentripetalTerm) {
  CartPole::IntegratedState x;
  x << 0.1, 0.7, 0.2, -1.3, 0;
  const auto correct = CartPole::Derivative(x, 2.0, false);
  const auto compat = CartPole::Derivative(x, 2.0, true);
  EXPECT_NE(correct[2], compat[2]);
  EXPECT_NE(correct[3], compat[3]);
  // With thetadot^2 = theta^2 both terms agree.
  x[3] = -0.7;
  EXPECT_EQ(CartPole::Derivative(x, 2.0, false),
            CartPole::Derivative(x, 2.0, true));
}

// Energy check: the frictionless cart pole with F = 0 conserves
// M xdot^2/2 + m_p l cos(theta) xdot thetadot + (2/3) m_p l^2 thetadot^2 +
// m_p g l cos(theta) away from the end stops. RK4 at h = 0.01 s keeps the
// drift of a 10 s fall-and-swing below 1e-6 J (measured 4.6e-8 of 0.47 J); the
// GRL centripetal term breaks conservation (measured drift 87 J).
TEST(CartPoleTest, EnergyIsConservedUnderTheCorrectDynamicsOnly) {
  for (bool compat : {false, true}) {
    CartPole env(compat);
    env.ResetToState(State4(0, 0.3, 0, 0));
    const double e0 = CartPole::Energy(env.State());
    double max_drift = 0;
    int steps = 0;
    StepResult r;
    do {
      r = env.Step(F(0));
      ++steps;
      // Horizontal momentum is conserved from rest: the cart stays within
      // m_p l / M ~ 0.05 m of its start, far from the stops. (The GRL term
      // pushes the cart into a stop.)
      if (!compat) {
        ASSERT_LT(std::fabs(env.State()[0]), 0.1);
      }
      max_drift =
          std::max(max_drift, std::fabs(CartPole::Energy(env.State()) - e0));
    } while (!r.timeout);
    if (compat) {
      EXPECT_GT(max_drift, 1e-3);
    } else {
      EXPECT_LT(max_drift, 1e-6);
    }
  }
}

TEST(CartPoleTest, RewardReadsTheNextState) {
  CartPole env;
  env.ResetToState(State4(0.5, 2.0, -1.0, 0.8));
  const StepResult r = env.Step(F(4));
  const Eigen::VectorXd n = env.State();
  const double a = WrappedAngleFromUpright(n[1]);
  EXPECT_DOUBLE_EQ(r.reward, -2 * n[0] * n[0] - 0.1 * n[2] * n[2] - a * a -
                                 0.1 * n[3] * n[3]);
}

TEST(CartPoleTest, EndStopHoldsTheCartButKeepsItsVelocity) {
  CartPole env;
  env.ResetToState(State4(2.3, M_PI, 3.0, 0));
  for (int i = 0; i < 20; ++i) env.Step(F(15));
  const Eigen::VectorXd s = env.State();
  // One substep can overshoot by at most xdot h = 3 * 0.01 before the stop.
  EXPECT_GT(s[0], 2.4);
  EXPECT_LT(s[0], 2.4 + 0.05);
  EXPECT_GT(s[2], 2.9);  // outward acceleration zeroed, velocity kept
}

TEST(CartPoleTest, ForceIsNotClippedByTheTask) {
  CartPole a, b;
  a.ResetToState(State4(0, M_PI, 0, 0));
  b.ResetToState(State4(0, M_PI, 0, 0));
  a.Step(F(30));
  b.Step(F(15));
  EXPECT_GT(a.State()[2], b.State()[2]);
}

TEST(CartPoleTest, EncodingHasFiveInputsInRange) {
  CartPole env;
  env.ResetToState(State4(-1.2, 0.4, 5.0, -2.0));
  const Eigen::VectorXd e = env.EncodedObservation();
  ASSERT_EQ(e.size(), 5);
  EXPECT_DOUBLE_EQ(e[0], (-1.2 + 2.4) / 4.8);
  const double a = 0.4 + M_PI;
  EXPECT_NEAR(e[1], std::sin(a), 1e-12);
  EXPECT_NEAR(e[2], std::cos(a), 1e-12);
  EXPECT_DOUBLE_EQ(e[3], (5.0 + 10) / 20);
  EXPECT_DOUBLE_EQ(e[4], (-2.0 + 5 * M_PI) / (10 * M_PI));
  for (int i : {0, 3, 4}) {
    EXPECT_GE(e[i], 0);
    EXPECT_LE(e[i], 1);
  }
}

}  // namespace
}  // namespace hbf
