// Whole runs against the Java pendulum plant (plant/java/), started by
// run_local.sh --plant-cmd as a user starts a plant of their own: the
// reduced ensemble learns to swing it up in lockstep as it does the
// built-in pendulum (tests/integration/learning_test.cc). The real-time
// run against it is java_pendulum_realtime_test.cc (ctest label timing).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/plant/java_plant_helpers.h"
#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

TEST(JavaPendulumRunTest, TheReducedEnsembleSwingsUpTheJavaPendulum) {
  REQUIRE_JAVA_PLANT();
  const std::string dir = FreshDir("java_learning");
  const double start = NowSeconds();
  const auto run = RunCommand(
      "launch_scripts/run_local.sh configs/pendulum/reduced.ini --port 7962" +
      JavaPlant() + " --run.seed 1 --run.steps 30000 --run.out " + dir +
      "/run");
  const double wall_s = NowSeconds() - start;
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(ReadText(dir + "/run/status"), "completed\n");
  const std::string summary = ReadText(dir + "/run/summary.txt");
  // Every state the plant sent was usable.
  EXPECT_TRUE(Contains(summary, "[sim] plant pendulum_java: ")) << summary;
  EXPECT_TRUE(Contains(summary, " refused (0 wrong widths")) << summary;
  EXPECT_TRUE(Contains(summary, "0 forced time limits")) << summary;
  const double mean = MeanOfLastTestReturns(dir + "/run");
  std::printf(
      "reduced pendulum ensemble against the Java plant, 30000 steps: mean "
      "of the last 10 test returns %.1f, %.0f s\n",
      mean, wall_s);
  EXPECT_GT(mean, -1000.0) << ReadText(dir + "/run/results.csv");
}

}  // namespace
}  // namespace hbf
