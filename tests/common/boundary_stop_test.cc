#include "common/boundary_stop.h"

#include <gtest/gtest.h>

namespace hbf {
namespace {

constexpr StopSignals kNone{};
constexpr StopSignals kFirst{true, false, 5'000'000};
constexpr StopSignals kAgain{true, true, 5'000'000};

TEST(SimStopRuleTest, AStopWhileRunningWithSetsWaitsForTheEpisodesEnd) {
  SimStopRule rule;
  EXPECT_FALSE(rule.StopNow(kNone, true));
  EXPECT_FALSE(rule.at_boundary());
  EXPECT_FALSE(rule.StopNow(kFirst, true));
  EXPECT_TRUE(rule.at_boundary());
  EXPECT_TRUE(rule.TakeNewlyDeferred());
  EXPECT_FALSE(rule.TakeNewlyDeferred());  // said once
  // The checkpoint round at the boundary cannot defer again: still going.
  EXPECT_FALSE(rule.StopNow(kFirst, false));
  EXPECT_TRUE(rule.at_boundary());
  // Asked again: at once.
  EXPECT_TRUE(rule.StopNow(kAgain, true));
}

TEST(SimStopRuleTest, AStopBeforeTheRunRunsOrWithoutSetsIsImmediate) {
  SimStopRule waiting;
  EXPECT_TRUE(waiting.StopNow(kFirst, false));
  EXPECT_FALSE(waiting.at_boundary());
  EXPECT_FALSE(waiting.TakeNewlyDeferred());
  // Decided once: the run starting afterwards does not make it deferrable.
  EXPECT_TRUE(waiting.StopNow(kFirst, true));
}

TEST(FollowSimStopRuleTest, AProcessFollowsASimThatStopsAtTheBoundary) {
  const FollowSimStopRule rule(1'000'000);
  EXPECT_FALSE(rule.StopNow(kNone, false, 9'000'000));
  // Within the grace: waiting for the sim's word.
  EXPECT_FALSE(rule.StopNow(kFirst, false, 5'999'999));
  // The sim says it stops at the episode's end: going on until the run
  // ends, however long that takes.
  EXPECT_FALSE(rule.StopNow(kFirst, true, 60'000'000));
  // A second Ctrl-C stops it at once.
  EXPECT_TRUE(rule.StopNow(kAgain, true, 60'000'000));
}

TEST(FollowSimStopRuleTest, AProcessStoppedAloneStopsAfterTheGrace) {
  const FollowSimStopRule rule(1'000'000);
  EXPECT_FALSE(rule.StopNow(kFirst, false, 5'500'000));
  EXPECT_TRUE(rule.StopNow(kFirst, false, 6'000'000));
  // Busy past the grace without having read its messages: not yet.
  EXPECT_FALSE(rule.StopNow(kFirst, false, 4'000'000));
}

}  // namespace
}  // namespace hbf
