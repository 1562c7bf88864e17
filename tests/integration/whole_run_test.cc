// Whole runs through launch_scripts/run_local.sh: real hbf-sim, hbf-arbiter
// and 16 hbf-learner processes over real LCM udpm, inside this test's own
// network namespace.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tests/integration/run_helpers.h"

namespace hbf {
namespace {

using testing::Column;
using testing::FreshDir;
using testing::ReadCsv;
using testing::ReadText;
using testing::RunCommand;

// Checks the files every completed run folder must hold.
void ExpectCompleteRunFolder(const std::string& out, int members,
                             int expected_tests) {
  EXPECT_EQ(ReadText(out + "/status"), "completed\n");
  EXPECT_NE(ReadText(out + "/config.ini").find("[run]"), std::string::npos);
  EXPECT_NE(ReadText(out + "/versions.txt").find("mujoco 2.2.2"),
            std::string::npos);
  const auto results = ReadCsv(out + "/results.csv");
  ASSERT_FALSE(results.empty());
  EXPECT_EQ(results[0],
            (std::vector<std::string>{"learning_episodes", "learning_steps",
                                      "test_return", "wall_s"}));
  EXPECT_EQ(static_cast<int>(results.size()) - 1, expected_tests);
  for (size_t r = 1; r < results.size(); ++r) {
    ASSERT_EQ(results[r].size(), 4u);
    EXPECT_TRUE(std::isfinite(std::stod(results[r][2])));
  }
  const auto episodes = ReadCsv(out + "/episodes.csv");
  ASSERT_GT(episodes.size(), 1u);
  for (size_t r = 1; r < episodes.size(); ++r) {
    EXPECT_EQ(episodes[r].size(), 8u);
  }
  // Per-member and arbiter statistics.
  for (int m = 0; m < members; ++m) {
    char name[64];
    std::snprintf(name, sizeof(name), "/learner_%02d.csv", m);
    EXPECT_GT(ReadCsv(out + name).size(), 1u) << name;
    std::snprintf(name, sizeof(name), "/checkpoints/member_%02d.ckpt", m);
    EXPECT_FALSE(ReadText(out + name).empty()) << name;
  }
  const auto arbiter = ReadCsv(out + "/arbiter.csv");
  EXPECT_EQ((arbiter.size() - 1) % static_cast<size_t>(members), 0u);
  EXPECT_EQ((arbiter.size() - 1) / members, episodes.size() - 1);
  EXPECT_NE(ReadText(out + "/arbiter_summary.txt").find("outcome completed"),
            std::string::npos);
}

TEST(WholeRunTest, PendulumSixteenLearnersCompletesAndIsDeterministic) {
  const std::string dir = FreshDir("pendulum16");
  // 2200 learning steps: 1000 of warm-up, then 1200 with replay updates;
  // test episodes after learning episodes 10 and 20.
  const std::string common =
      "launch_scripts/run_local.sh configs/pendulum/good.ini --log "
      "--run.steps 2200 --run.seed 7 --run.record_actions true";
  const auto first = RunCommand(common + " --run.out " + dir + "/a");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ExpectCompleteRunFolder(dir + "/a", 16, 2);
  const auto second = RunCommand(common + " --run.out " + dir + "/b");
  ASSERT_EQ(second.exit_code, 0) << second.output;
  ExpectCompleteRunFolder(dir + "/b", 16, 2);

  // Same seed: the same test returns, bit for bit, and the same actions.
  EXPECT_EQ(Column(ReadCsv(dir + "/a/results.csv"), "test_return"),
            Column(ReadCsv(dir + "/b/results.csv"), "test_return"));
  EXPECT_EQ(Column(ReadCsv(dir + "/a/episodes.csv"), "return"),
            Column(ReadCsv(dir + "/b/episodes.csv"), "return"));
  const std::string actions_a = ReadText(dir + "/a/actions.csv");
  EXPECT_GT(actions_a.size(), 2200u * 5);
  EXPECT_EQ(actions_a, ReadText(dir + "/b/actions.csv"));
  // Training happened: members did replay updates.
  const auto learner = ReadCsv(dir + "/a/learner_00.csv");
  double updates = 0;
  for (double u : Column(learner, "updates")) updates += u;
  EXPECT_GE(updates, 1200 * 4 - 8);  // 64 samples / batch 16 per step

  // The logged run re-arbitrated offline gives the online actions.
  const auto offline = RunCommand(
      "'" + testing::BinaryDir() + "/arbiter/hbf-arbiter-offline' --input " +
      dir + "/a/run.lcmlog --compare --output " + dir + "/offline.csv");
  EXPECT_EQ(offline.exit_code, 0) << offline.output;
  EXPECT_GT(ReadCsv(dir + "/offline.csv").size(), 2000u);
}

}  // namespace
}  // namespace hbf
