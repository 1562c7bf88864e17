// Learning in real time, in a bounded budget: the reduced pendulum ensemble
// of the lockstep learning test (learning_test.cc: 8 real learner
// processes, DC-ED-DC, 30000 learning steps), now with the plant ticking on
// the wall clock and the learners training in the background, must reach
// the same threshold within the same number of steps: the mean of its last
// 10 test returns beats -1000. The time scale (HBF_REALTIME_SCALE, 6: 5 ms
// ticks, 165 s of wall time) leaves the training threads spare CPU on an
// idle 2-core machine (every member achieved 100 % of its updates there,
// 0.18 % of the deadlines were missed; at scale 3 the test took 333 s):
// they run at SCHED_IDLE, so other work on the machine (a build) takes
// their share first, the summary then says the machine could not keep up
// (docs/real-time.md, "What a lost member or an overloaded machine does"),
// and a failure says so. The ctest label timing runs it alone.

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/busy_machine_note.h"
#include "tests/integration/run_helpers.h"

namespace hbf {
namespace {

using testing::FreshDir;
using testing::MeanOfLastTestReturns;
using testing::ReadText;
using testing::RunCommand;

// The lowest "achieved share of the configured updates per member" of a
// real-time run's summary, percent (100 when the line is missing).
double LowestUpdateShare(const std::string& summary) {
  const std::string label =
      "achieved share of the configured updates per "
      "member:";
  const size_t at = summary.find(label);
  if (at == std::string::npos) return 100;
  std::istringstream line(summary.substr(
      at + label.size(), summary.find('\n', at) - at - label.size()));
  double lowest = 100, share = 0;
  std::string word;
  while (line >> word) {
    if (std::sscanf(word.c_str(), "%lf%%", &share) == 1) {
      lowest = std::min(lowest, share);
    }
  }
  return lowest;
}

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
  // A machine too busy for the learners' training shows in their achieved
  // share of the configured updates (100 % on an idle machine): a failure
  // says so, so that it is not read as a learning defect.
  const double share = LowestUpdateShare(summary);
  EXPECT_GT(mean, -1000.0)
      << (share < 95
              ? "the machine was busy: a member achieved only " +
                    std::to_string(share) + " % of its configured updates\n"
              : std::string())
      << ReadText(dir + "/run/results.csv") << summary;
}

}  // namespace
}  // namespace hbf
