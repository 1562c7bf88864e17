#include "run/tick_schedule.h"

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(TickScheduleTest, TicksAreDueOnAnAbsoluteGridThatDoesNotDrift) {
  TickSchedule ticks(10'000, 3'000);
  ticks.Start(1'000'000);
  EXPECT_EQ(ticks.NextDue(1'000'000), 1'000'000);
  EXPECT_EQ(ticks.Fire(1'000'200), 200);  // 200 us late
  EXPECT_EQ(ticks.deadline_us(), 1'003'000);
  // However long a step took (here 9.9 ms), the next tick is due on the
  // grid, not a period after the last one fired.
  EXPECT_EQ(ticks.NextDue(1'009'900), 1'010'000);
  EXPECT_EQ(ticks.Fire(1'010'000), 0);
  EXPECT_EQ(ticks.NextDue(1'010'000), 1'020'000);
  EXPECT_EQ(ticks.Fire(1'019'000), 0);  // early is never negative lateness
  EXPECT_EQ(ticks.last_due_us(), 1'020'000);
  EXPECT_EQ(ticks.fired(), 3);
  EXPECT_EQ(ticks.skipped(), 0);
}

TEST(TickScheduleTest, LessThanAPeriodLateIsLatenessNotASkip) {
  TickSchedule ticks(10'000, 3'000);
  ticks.Start(0);
  ticks.Fire(0);
  EXPECT_EQ(ticks.NextDue(19'000), 10'000);
  EXPECT_EQ(ticks.Fire(19'000), 9'000);
  EXPECT_EQ(ticks.skipped(), 0);
  EXPECT_EQ(ticks.NextDue(19'500), 20'000);
}

TEST(TickScheduleTest, ASimStoppedForSeveralPeriodsSkipsTheTicksItMissed) {
  TickSchedule ticks(10'000, 3'000);
  ticks.Start(0);
  ticks.Fire(0);
  // Stopped from 1 ms to 55 ms: ticks at 10, 20, 30, 40 ms are gone; the
  // schedule goes on at 50 ms (fired 5 ms late), then 60 ms.
  EXPECT_EQ(ticks.NextDue(55'000), 50'000);
  EXPECT_EQ(ticks.skipped(), 4);
  EXPECT_EQ(ticks.Fire(55'000), 5'000);
  EXPECT_EQ(ticks.deadline_us(), 53'000);
  EXPECT_EQ(ticks.NextDue(55'100), 60'000);
  EXPECT_EQ(ticks.skipped(), 4);
}

TEST(TickScheduleDeathTest, ADeadlineOutsideThePeriodIsABug) {
  EXPECT_DEATH(TickSchedule(10'000, 10'000), "");
  EXPECT_DEATH(TickSchedule(10'000, 0), "");
}

// A whole-run checkpoint between two episodes pauses the clock on purpose:
// the schedule starts anew, the ticks not fired meanwhile are no skips.
TEST(TickScheduleTest, ARestartAfterAChosenPauseSkipsNothingAndKeepsCounting) {
  TickSchedule ticks(10'000, 3'000);
  ticks.Start(0);
  ticks.Fire(0);
  ticks.Fire(10'000);
  ticks.Restart(500'000);
  EXPECT_EQ(ticks.NextDue(480'000), 500'000);
  EXPECT_EQ(ticks.Fire(500'100), 100);
  EXPECT_EQ(ticks.NextDue(501'000), 510'000);
  EXPECT_EQ(ticks.fired(), 3);
  EXPECT_EQ(ticks.skipped(), 0);
}

}  // namespace
}  // namespace hbf
