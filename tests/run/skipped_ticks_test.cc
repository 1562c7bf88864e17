#include "run/skipped_ticks.h"

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(SkippedTicksTest, NoneSkippedIsNoIncident) {
  const SkippedTicks none{0, 2'000'000, false};
  EXPECT_EQ(none.Describe(), "");
  EXPECT_FALSE(none.Fail(0));
}

TEST(SkippedTicksTest, AStalledSimSaysHowLongItDidNotRun) {
  const SkippedTicks stalled{66, 2'040'000, false};
  EXPECT_EQ(stalled.Describe(),
            "66 ticks were skipped (the sim did not run for 2.0 s)");
  EXPECT_EQ((SkippedTicks{1, 300'000, false}.Describe()),
            "1 tick was skipped (the sim did not run for 0.3 s)");
}

TEST(SkippedTicksTest, AStarvedSimAndAPlantProcessSayWhatSkippedThem) {
  EXPECT_EQ((SkippedTicks{3, 0, false}.Describe()),
            "3 ticks were skipped (the sim came to them more than a period "
            "late)");
  EXPECT_EQ((SkippedTicks{4, 0, true}.Describe()),
            "4 ticks were skipped (the plant process's states skipped them)");
}

TEST(SkippedTicksTest, RunMaxSkippedTicksDecidesWhetherTheyFailTheRun) {
  const SkippedTicks some{66, 2'000'000, false};
  EXPECT_TRUE(some.Fail(0));  // the default: any skipped tick
  EXPECT_TRUE(some.Fail(65));
  EXPECT_FALSE(some.Fail(66));  // as many as allowed
  EXPECT_FALSE(some.Fail(-1));  // never
}

}  // namespace
}  // namespace hbf
