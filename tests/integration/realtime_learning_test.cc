// Learning in real time, in a bounded budget: the reduced pendulum ensemble
// of the lockstep learning test (learning_test.cc: 8 real learner
// processes, DC-ED-DC, 30000 learning steps), now with the plant ticking on
// the wall clock and the learners training in the background, must reach
// the same threshold within the same number of steps: the mean of its last
// 10 test returns beats -1000. The time scale (HBF_REALTIME_SCALE, 3: 10 ms
// ticks) leaves the training threads about a third of a 2-core machine
// spare: they run at SCHED_IDLE, so other work on the machine (a build)
// takes their share first, and the summary then says the machine could not
// keep up (docs/real-time.md, "What a lost member or an overloaded machine
// does").

#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/run_helpers.h"

namespace hbf {
namespace {

using testing::FreshDir;
using testing::MeanOfLastTestReturns;
using testing::ReadText;
using testing::RunCommand;

// The ensemble explores with OU noise (configs/pendulum/reduced.ini). With
// the paper's Gaussian noise it failed in lockstep with 5 of run seeds 1-6
// (4 of them at -3508, the saturated trap), and one of three real-time runs
// (not reproducible: each is a draw) met the same trap.
TEST(RealtimeLearningTest, ReducedPendulumEnsembleSwingsUpInRealTime) {
  const std::string dir = FreshDir("realtime_learning");
  const auto run = RunCommand(
      "launch_scripts/run_local.sh configs/pendulum/reduced.ini "
      "--run.seed 1 --run.steps 30000 --run.mode realtime --run.time_scale " +
      std::string(HBF_REALTIME_SCALE) + " --run.out " + dir + "/run");
  // 4: completed, but a member was absent for a while (said in the summary).
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 4) << run.output;
  const double mean = MeanOfLastTestReturns(dir + "/run");
  const std::string summary = ReadText(dir + "/run/summary.txt");
  std::printf(
      "reduced pendulum ensemble in real time (time scale %s), 30000 "
      "steps: mean of the last 10 test returns %.1f\n%s",
      HBF_REALTIME_SCALE, mean, summary.c_str());
  EXPECT_GT(mean, -1000.0) << ReadText(dir + "/run/results.csv") << summary;
}

}  // namespace
}  // namespace hbf
