// Learning quality, in a bounded budget: the reduced pendulum ensemble
// (configs/pendulum/reduced.ini: 8 real learner processes, DC-ED-DC) must
// swing up: the mean of its last 10 test returns beats -1000 (hanging still
// scores -4935; the original's best single learners -724 to -768).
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

TEST(LearningTest, ReducedPendulumEnsembleSwingsUp) {
  const std::string dir = FreshDir("learning");
  const auto run = RunCommand(
      "launch_scripts/run_local.sh configs/pendulum/reduced.ini "
      "--run.seed 1 --run.steps 30000 --run.out " +
      dir + "/run");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const double mean = MeanOfLastTestReturns(dir + "/run");
  std::printf(
      "reduced pendulum ensemble, 30000 steps: mean of the last 10 "
      "test returns %.1f\n",
      mean);
  EXPECT_GT(mean, -1000.0) << ReadText(dir + "/run/results.csv");
}

}  // namespace
}  // namespace hbf
