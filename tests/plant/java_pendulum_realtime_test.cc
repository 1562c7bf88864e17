// A real-time run against the Java pendulum plant (plant/java/), started
// by run_local.sh --plant-cmd as a user starts a plant of their own: it
// completes with its real-time figures, the plant on its own clock. Its
// wall-clock bounds need a machine no other test shares (ctest label
// timing).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/busy_machine_note.h"
#include "tests/plant/java_plant_helpers.h"
#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

TEST(JavaPendulumRealtimeTest, ARealTimeRunAgainstTheJavaPlantCompletes) {
  REQUIRE_JAVA_PLANT();
  const std::string dir = FreshDir("java_realtime");
  const std::string run = dir + "/run";
  // 600 steps of 30 ms: about 20 s of plant time at time scale 1, on the
  // plant's own clock; 4 members of 64-64 (reduced.ini's eight members
  // are its own sections).
  const auto result = RunCommand(
      "launch_scripts/run_local.sh configs/pendulum/pendulum.ini --port 7963" +
      JavaPlant() +
      " --run.mode realtime --run.steps 600 --run.members 4"
      " --ddpg.layer1 64 --ddpg.layer2 64 --run.test_interval 2"
      " --run.record_actions true --run.out " +
      run);
  // On a loaded machine a member may count as absent for a while (exit
  // code 4, "completed, but ..."); the run itself must complete.
  ASSERT_TRUE(result.exit_code == 0 || result.exit_code == 4) << result.output;
  const std::string status = ReadText(run + "/status");
  EXPECT_EQ(status.rfind("completed", 0), 0u) << status;
  const std::string summary = ReadText(run + "/summary.txt");
  std::printf("real-time run against the Java plant: %s%s", status.c_str(),
              summary.c_str());

  // The figures agree with the files: every tick of the plant is a row.
  for (const char* file :
       {"ticks.csv", "realtime.csv", "actions.csv", "episodes.csv"}) {
    ExpectWellFormedCsv(run + "/" + file);
  }
  const auto ticks_csv = ReadCsv(run + "/ticks.csv");
  const auto realtime = ReadCsv(run + "/realtime.csv");
  double ticks = 0, missed = 0;
  for (double t : Column(realtime, "ticks")) ticks += t;
  for (double m : Column(realtime, "missed")) missed += m;
  EXPECT_GE(ticks, 600);
  EXPECT_EQ(ticks, ticks_csv.size() - 1);
  EXPECT_EQ(ReadCsv(run + "/actions.csv").size(), ticks_csv.size());
  EXPECT_TRUE(Contains(
      summary, "[sim] real time: " + std::to_string(static_cast<long>(ticks)) +
                   " ticks, " + std::to_string(static_cast<long>(missed)) +
                   " missed deadlines"))
      << summary;
  EXPECT_TRUE(Contains(summary, "[sim] tick lateness: p50 ")) << summary;
  EXPECT_TRUE(Contains(summary, "[sim] observation-to-action latency: p50 "))
      << summary;
  // The plant's states were all usable, and it ticked on its own clock:
  // the run took at least ticks x 30 ms of wall time.
  EXPECT_TRUE(Contains(summary, "[sim] plant pendulum_java: ")) << summary;
  EXPECT_TRUE(Contains(summary, " refused (0 wrong widths")) << summary;
  const double wall_s = Column(ReadCsv(run + "/episodes.csv"), "wall_s").back();
  EXPECT_GT(wall_s, 0.95 * ticks * 0.030) << summary;
  EXPECT_LT(wall_s, 3.0 * ticks * 0.030) << summary;
  // Each row's executed action came from its step's decision, the held
  // previous action, or the safe one.
  const auto actions = ReadCsv(run + "/actions.csv");
  const size_t source = [&] {
    for (size_t i = 0; i < actions[0].size(); ++i) {
      if (actions[0][i] == "source") return i;
    }
    return actions[0].size();
  }();
  ASSERT_LT(source, actions[0].size());
  for (size_t r = 1; r < actions.size(); ++r) {
    const std::string& s = actions[r][source];
    EXPECT_TRUE(s == "final" || s == "held" || s == "safe") << "row " << r;
  }
  // The plant ended with the run, by its stop.
  const std::string plant_log = ReadText(run + "/logs/plant.log");
  EXPECT_TRUE(Contains(plant_log, "(real time)")) << plant_log;
  EXPECT_TRUE(Contains(plant_log, " ended: ")) << plant_log;
}

}  // namespace
}  // namespace hbf
