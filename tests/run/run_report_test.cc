#include "run/run_report.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(StepRateTest, IsTheRateOverTheLastWindowNotTheWholeRun) {
  StepRate rate(0, 60);
  EXPECT_TRUE(std::isnan(rate.Recent()));
  // 100 steps/s for two minutes, then 50 steps/s.
  int64_t steps = 0;
  double t = 0;
  for (; t < 120; t += 0.5) {
    rate.Add(t, steps);
    steps += 50;
  }
  EXPECT_NEAR(rate.Recent(), 100, 1);
  for (; t < 240; t += 0.5) {
    rate.Add(t, steps);
    steps += 25;
  }
  // The whole run's mean is 75 steps/s; the line says what it is now.
  EXPECT_NEAR(rate.Recent(), 50, 1);
}

TEST(StepRateTest, TheStepsBeforeTrainingDoNotCount) {
  StepRate rate(1000, 60);  // training starts at step 1000
  rate.Add(0, 0);
  rate.Add(1.2, 900);  // steps without training, many times faster
  rate.Add(1.5, 1000);
  EXPECT_TRUE(std::isnan(rate.Recent()));  // less than a second of samples
  rate.Add(11.5, 1600);
  EXPECT_NEAR(rate.Recent(), 60, 1e-9);
}

TEST(ProgressLineTest, TheEtaFollowsTheRecentRate) {
  RunTally tally;
  tally.learning_steps = 5000;
  tally.episodes = 50;
  const std::string line = ProgressLine(tally, 40000, 70, 50.0, 1000);
  EXPECT_NE(line.find("[sim] steps 5000/40000 (12%) | episodes 50 | last "
                      "test - | 50.0 steps/s | ETA 11m40s"),
            std::string::npos)
      << line;
  // Without a recent rate: the mean since the start.
  const std::string mean = ProgressLine(tally, 40000, 100);
  EXPECT_NE(mean.find("| 50.0 steps/s | ETA 11m40s"), std::string::npos)
      << mean;
}

TEST(ProgressLineTest, BeforeTrainingStartsTheEtaIsNotKnownAndSaysWhy) {
  RunTally tally;
  tally.learning_steps = 600;
  const std::string line = ProgressLine(tally, 40000, 1, 600.0, 1000);
  EXPECT_NE(line.find("| 600.0 steps/s | ETA ? (training starts at step "
                      "1000)"),
            std::string::npos)
      << line;
  // Training has just started: the mean since the start (the fast steps
  // before training) is no estimate.
  tally.learning_steps = 1000;
  const std::string started = ProgressLine(tally, 40000, 0.5, NAN, 1000);
  EXPECT_NE(started.find("| 2000.0 steps/s | ETA ?"), std::string::npos)
      << started;
  EXPECT_EQ(started.find("training starts"), std::string::npos) << started;
}

}  // namespace
}  // namespace hbf
