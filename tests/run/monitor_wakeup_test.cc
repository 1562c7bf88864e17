#include "run/monitor_wakeup.h"

#include <gtest/gtest.h>

namespace hbf {
namespace {

constexpr int64_t kPoll = 2'000;
constexpr int64_t kMargin = 1'000;
constexpr int64_t kTick = 30'000;  // the next tick, for every check below

TEST(MonitorWakeupTest, NeverWakesWhileTheMonitorDoesNotRun) {
  MonitorWakeup wakeup(kPoll, kMargin);
  for (int64_t now = 0; now < kTick; now += kPoll) {
    EXPECT_FALSE(wakeup.Check(false, now, kTick));
  }
  EXPECT_EQ(wakeup.wakeups(), 0);
  EXPECT_EQ(wakeup.too_late(), 0);
  EXPECT_EQ(wakeup.poll_us(), kPoll);
}

TEST(MonitorWakeupTest, WakesOnceAtTheFirstCheckAfterASampleIsOver) {
  MonitorWakeup wakeup(kPoll, kMargin);
  EXPECT_FALSE(wakeup.Check(false, 0, kTick));
  // A sample that spans three checks: no wake-up while it may go on.
  EXPECT_FALSE(wakeup.Check(true, 2'000, kTick));
  EXPECT_FALSE(wakeup.Check(true, 4'000, kTick));
  EXPECT_FALSE(wakeup.Check(true, 6'000, kTick));
  EXPECT_TRUE(wakeup.Check(false, 8'000, kTick));
  // One wake-up per sample.
  EXPECT_FALSE(wakeup.Check(false, 10'000, kTick));
  EXPECT_FALSE(wakeup.Check(false, 12'000, kTick));
  EXPECT_EQ(wakeup.wakeups(), 1);
  // The next sample gets its own.
  EXPECT_FALSE(wakeup.Check(true, 14'000, kTick));
  EXPECT_TRUE(wakeup.Check(false, 16'000, kTick));
  EXPECT_EQ(wakeup.wakeups(), 2);
  EXPECT_EQ(wakeup.too_late(), 0);
}

TEST(MonitorWakeupTest, LeavesASampleOverTooCloseToTheTickToThatTick) {
  MonitorWakeup wakeup(kPoll, kMargin);
  EXPECT_FALSE(wakeup.Check(true, 27'000, kTick));
  // 999 us before the tick: the tick's own chain pays for it.
  EXPECT_FALSE(wakeup.Check(false, kTick - kMargin + 1, kTick));
  EXPECT_EQ(wakeup.too_late(), 1);
  // ... and it is not woken for later either: the tick woke everyone.
  EXPECT_FALSE(wakeup.Check(false, kTick + 2'000, kTick + 30'000));
  EXPECT_EQ(wakeup.wakeups(), 0);
  // Exactly the margin away is still in time.
  EXPECT_FALSE(wakeup.Check(true, kTick + 4'000, kTick + 30'000));
  EXPECT_TRUE(wakeup.Check(false, kTick + 29'000, kTick + 30'000));
  EXPECT_EQ(wakeup.wakeups(), 1);
  EXPECT_EQ(wakeup.too_late(), 1);
}

TEST(MonitorWakeupTest, ASampleOverAfterTheTickWasDueCountsAsTooLate) {
  // A sim behind its schedule: the tick is already due.
  MonitorWakeup wakeup(kPoll, kMargin);
  EXPECT_FALSE(wakeup.Check(true, 28'000, kTick));
  EXPECT_FALSE(wakeup.Check(false, 31'000, kTick));
  EXPECT_EQ(wakeup.too_late(), 1);
}

TEST(MonitorWakeupDeathTest, RejectsAPollOfZero) {
  EXPECT_DEATH(MonitorWakeup(0, kMargin), "poll_us > 0");
  EXPECT_DEATH(MonitorWakeup(kPoll, -1), "margin_us >= 0");
}

}  // namespace
}  // namespace hbf
