#include "run/step_exchange.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hbf {
namespace {

constexpr int64_t kMs = 1000;

class StepExchangeTest : public ::testing::Test {
 protected:
  StepExchangeTest()
      : exchange_(Eigen::Vector2d(-3, -1), Eigen::Vector2d(3, 1), Timing()) {
    exchange_.HeardArbiter(0);
  }

  static StepExchange::Timing Timing() {
    StepExchange::Timing t;
    t.resend_us = 1000 * kMs;
    t.peer_timeout_us = 5000 * kMs;
    return t;
  }

  static step_t Step(int64_t step, bool needs_action = true) {
    step_t msg{};
    msg.step = step;
    msg.needs_action = needs_action;
    return msg;
  }

  static final_action_t Action(int64_t step, float a0, float a1) {
    final_action_t msg{};
    msg.step = step;
    msg.action_dim = 2;
    msg.action = {a0, a1};
    return msg;
  }

  StepExchange exchange_;
};

TEST_F(StepExchangeTest, TheAwaitedActionArrives) {
  exchange_.Sent(Step(4), 10 * kMs);
  EXPECT_TRUE(exchange_.awaiting());
  EXPECT_EQ(exchange_.Poll(20 * kMs), StepExchange::Wait::kKeepWaiting);
  EXPECT_TRUE(exchange_.OnAction(Action(4, 1.5f, -0.5f), 30 * kMs));
  EXPECT_EQ(exchange_.Poll(31 * kMs), StepExchange::Wait::kArrived);
  Eigen::VectorXd action;
  EXPECT_EQ(exchange_.Apply(&action), StepExchange::Applied::kGood);
  EXPECT_EQ(action, Eigen::Vector2d(1.5, -0.5));
  EXPECT_EQ(exchange_.stale_actions(), 0);
}

TEST_F(StepExchangeTest, AnActionForAnotherStepIsStale) {
  exchange_.Sent(Step(4), 0);
  EXPECT_FALSE(exchange_.OnAction(Action(3, 0, 0), kMs));  // the last step's
  EXPECT_FALSE(exchange_.OnAction(Action(5, 0, 0), kMs));  // a future one
  EXPECT_EQ(exchange_.stale_actions(), 2);
  EXPECT_TRUE(exchange_.awaiting());
}

TEST_F(StepExchangeTest, ASecondCopyOfTheAwaitedActionIsStale) {
  exchange_.Sent(Step(4), 0);
  EXPECT_TRUE(exchange_.OnAction(Action(4, 1, 0), kMs));
  EXPECT_FALSE(exchange_.OnAction(Action(4, 2, 0), 2 * kMs));
  EXPECT_EQ(exchange_.stale_actions(), 1);
  EXPECT_EQ(exchange_.action().action[0], 1.f);  // the first one counts
}

TEST_F(StepExchangeTest, AnExpiredStepsActionIsLateAndNeverApplied) {
  // Real time: step 4's deadline passes; the plant moves on to step 5.
  exchange_.Sent(Step(4), 0);
  exchange_.Expire();
  EXPECT_FALSE(exchange_.awaiting());
  EXPECT_EQ(exchange_.expired_steps(), 1);
  exchange_.Sent(Step(5), 10 * kMs);
  // Step 4's action comes now: late, not taken for step 5.
  EXPECT_FALSE(exchange_.OnAction(Action(4, 1, 0), 11 * kMs));
  EXPECT_EQ(exchange_.late_actions(), 1);
  EXPECT_TRUE(exchange_.awaiting());
  EXPECT_FALSE(exchange_.arrived());
  // A second copy of it, or an action of a step that never expired, is
  // stale.
  EXPECT_FALSE(exchange_.OnAction(Action(4, 1, 0), 12 * kMs));
  EXPECT_FALSE(exchange_.OnAction(Action(2, 1, 0), 12 * kMs));
  EXPECT_EQ(exchange_.late_actions(), 1);
  EXPECT_EQ(exchange_.stale_actions(), 2);
  EXPECT_TRUE(exchange_.OnAction(Action(5, -1, 0), 13 * kMs));
  Eigen::VectorXd action;
  exchange_.Apply(&action);
  EXPECT_EQ(action, Eigen::Vector2d(-1, 0));
}

TEST_F(StepExchangeTest, ExpiringAStepThatArrivedChangesNothing) {
  exchange_.Sent(Step(4), 0);
  EXPECT_TRUE(exchange_.OnAction(Action(4, 1, 0), kMs));
  exchange_.Expire();
  EXPECT_TRUE(exchange_.arrived());
  EXPECT_EQ(exchange_.expired_steps(), 0);
}

TEST_F(StepExchangeTest, AnEpisodeEndAwaitsNothing) {
  exchange_.Sent(Step(9, /*needs_action=*/false), 0);
  EXPECT_FALSE(exchange_.awaiting());
  EXPECT_FALSE(exchange_.OnAction(Action(9, 0, 0), kMs));
  EXPECT_EQ(exchange_.Poll(60'000 * kMs), StepExchange::Wait::kKeepWaiting);
}

TEST_F(StepExchangeTest, AnUnansweredStepIsResentEveryResendPeriod) {
  exchange_.Sent(Step(2), 0);
  int resends = 0;
  for (int64_t t = 0; t <= 3500 * kMs; t += 20 * kMs) {
    exchange_.HeardArbiter(t);  // the arbiter is alive, the action is lost
    if (exchange_.Poll(t) == StepExchange::Wait::kResend) resends++;
  }
  EXPECT_EQ(resends, 3);  // at 1.0, 2.0 and 3.0 s
  EXPECT_EQ(exchange_.resent_steps(), 3);
  EXPECT_EQ(exchange_.last_step().step, 2);
}

TEST_F(StepExchangeTest, ASilentArbiterIsLostAfterThePeerTimeout) {
  exchange_.HeardArbiter(100 * kMs);
  exchange_.Sent(Step(2), 100 * kMs);
  EXPECT_NE(exchange_.Poll(5100 * kMs), StepExchange::Wait::kArbiterLost);
  EXPECT_EQ(exchange_.Poll(5101 * kMs), StepExchange::Wait::kArbiterLost);
  EXPECT_NEAR(exchange_.arbiter_silent_s(5101 * kMs), 5.001, 1e-9);
}

TEST_F(StepExchangeTest, TheSimsOwnPauseIsNotTheArbitersSilence) {
  exchange_.HeardArbiter(100 * kMs);
  exchange_.Sent(Step(2), 100 * kMs);
  exchange_.Paused(6000 * kMs);  // hbf-sim was stopped for 6 s
  EXPECT_NE(exchange_.Poll(6200 * kMs), StepExchange::Wait::kArbiterLost);
  EXPECT_EQ(exchange_.Poll(11'200 * kMs), StepExchange::Wait::kArbiterLost);
}

TEST_F(StepExchangeTest, AnyMessageOfTheArbiterKeepsItAlive) {
  exchange_.Sent(Step(2), 0);
  for (int64_t t = 0; t < 20'000 * kMs; t += 500 * kMs) {
    exchange_.HeardArbiter(t);  // status messages at 2 Hz
    EXPECT_NE(exchange_.Poll(t), StepExchange::Wait::kArbiterLost);
  }
  // A stale action proves it alive too.
  exchange_.OnAction(Action(1, 0, 0), 24'000 * kMs);
  EXPECT_NE(exchange_.Poll(28'000 * kMs), StepExchange::Wait::kArbiterLost);
}

TEST_F(StepExchangeTest, AnArrivedActionIsClampedIntoTheBounds) {
  exchange_.Sent(Step(0), 0);
  exchange_.OnAction(Action(0, 7.f, -1.5f), kMs);
  Eigen::VectorXd action;
  EXPECT_EQ(exchange_.Apply(&action), StepExchange::Applied::kGood);
  EXPECT_EQ(action, Eigen::Vector2d(3, -1));
}

TEST_F(StepExchangeTest,
       ANonFiniteOrWrongWidthActionIsBadAndTheSafeOneApplied) {
  Eigen::VectorXd action;
  exchange_.Sent(Step(0), 0);
  exchange_.OnAction(Action(0, NAN, 0), kMs);
  EXPECT_EQ(exchange_.Apply(&action), StepExchange::Applied::kBad);
  EXPECT_EQ(action, Eigen::Vector2d(0, 0));

  exchange_.Sent(Step(1), 2 * kMs);
  final_action_t narrow = Action(1, 1, 1);
  narrow.action_dim = 1;
  narrow.action.resize(1);
  exchange_.OnAction(narrow, 3 * kMs);
  EXPECT_EQ(exchange_.Apply(&action), StepExchange::Applied::kBad);
  EXPECT_EQ(exchange_.bad_actions(), 2);
}

TEST(StepExchangeSafeActionTest, TheSafeActionIsZeroClampedIntoTheBounds) {
  StepExchange exchange(Eigen::Vector2d(0.5, -1), Eigen::Vector2d(2, 1), {});
  exchange.Sent(step_t{}, 0);  // step 0, needs_action false by default
  step_t msg{};
  msg.needs_action = true;
  exchange.Sent(msg, 0);
  final_action_t bad{};
  bad.action_dim = 2;
  bad.action = {INFINITY, 0};
  exchange.OnAction(bad, 1);
  Eigen::VectorXd action;
  EXPECT_EQ(exchange.Apply(&action), StepExchange::Applied::kBad);
  EXPECT_EQ(action, Eigen::Vector2d(0.5, 0));
}

}  // namespace
}  // namespace hbf
