// Whole runs through launch_scripts/run_local.sh: real hbf-sim, hbf-arbiter
// and 16 hbf-learner processes over real LCM udpm, inside this test's own
// network namespace.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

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

  // launch_scripts/replay.sh puts the log back on the network (for
  // lcm-spy): a listener on the replay URL hears the run's final actions.
  // The listener stops a second after the replay ends, however long the
  // replay took on a loaded machine.
  const auto decided = ReadCsv(dir + "/a/actions.csv").size() - 1;
  const std::string url = "udpm://239.255.76.67:7751?ttl=0";
  const auto replay = RunCommand(
      "'" + testing::BinaryDir() + "/tests/reliability/hbf-test-lcm-probe' '" +
      url + "' 600 HBF_ACTION > " + dir + "/probe.txt & probe=$!; sleep 1; " +
      "'" + testing::SourceDir() + "/launch_scripts/replay.sh' " + dir +
      "/a --speed 10 --lcm-url '" + url +
      "'; status=$?; sleep 1; kill -TERM $probe; wait $probe; exit $status");
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  const std::string probe = ReadText(dir + "/probe.txt");
  const size_t at = probe.find("received ");
  ASSERT_NE(at, std::string::npos) << probe;
  const long heard = std::stol(probe.substr(at + 9));
  EXPECT_GE(heard, static_cast<long>(decided) * 95 / 100) << probe;
  EXPECT_LE(heard, static_cast<long>(decided) + 50) << probe;  // + repeats
}

TEST(WholeRunTest, HalfCheetahSixteenLearnersPastTheWarmUp) {
  const std::string dir = FreshDir("cheetah16");
  // Three 1000-step episodes: one of warm-up (observation_steps 1000), two
  // with replay updates (256 samples / batch 128 = 2 per step).
  const auto run = RunCommand(
      "launch_scripts/run_local.sh configs/half_cheetah/good.ini "
      "--run.steps 3000 --run.test_interval 2 --run.out " +
      dir + "/run");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ExpectCompleteRunFolder(dir + "/run", 16, 1);
  EXPECT_NE(
      ReadText(dir + "/run/versions.txt").find("half_cheetah_model_fnv1a64 "),
      std::string::npos);
  const auto episodes = ReadCsv(dir + "/run/episodes.csv");
  ASSERT_EQ(episodes.size(), 5u);  // header, 2 learning, 1 test, 1 learning
  EXPECT_EQ(Column(episodes, "steps"),
            (std::vector<double>{1000, 1000, 1000, 1000}));
  const auto learner = ReadCsv(dir + "/run/learner_03.csv");
  double updates = 0;
  for (double u : Column(learner, "updates")) updates += u;
  EXPECT_GE(updates, 2 * 2000 - 4);
}

TEST(WholeRunTest, CtrlCStopsTheGroupCleanly) {
  const std::string dir = FreshDir("sigint");
  // The script gets a process group of its own and SIGINT goes to the whole
  // group, as Ctrl-C in a terminal does.
  const std::string command =
      "cd '" + testing::SourceDir() + "' && HBF_BUILD_DIR='" +
      testing::BinaryDir() +
      "' exec launch_scripts/run_local.sh configs/pendulum/good.ini "
      "--run.steps 100000 --run.out " +
      dir + "/run > " + dir + "/out.txt 2>&1";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    setpgid(0, 0);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  // Wait until the run is stepping (past the warm-up start), then stop it.
  for (int i = 0; i < 600; ++i) {
    if (ReadText(dir + "/run/logs/sim.log").find("steps 1/") !=
        std::string::npos) {
      break;
    }
    usleep(100'000);
  }
  sleep(3);
  ASSERT_EQ(kill(-pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 3) << ReadText(dir + "/out.txt");
  EXPECT_EQ(ReadText(dir + "/run/status").rfind("stopped: ", 0), 0u)
      << ReadText(dir + "/run/status");
  // What was written so far is intact and every learner checkpointed.
  const auto episodes = ReadCsv(dir + "/run/episodes.csv");
  ASSERT_GE(episodes.size(), 1u);
  for (size_t r = 1; r < episodes.size(); ++r) {
    EXPECT_EQ(episodes[r].size(), 8u);
  }
  for (int m = 0; m < 16; ++m) {
    char name[64];
    std::snprintf(name, sizeof(name), "/run/checkpoints/member_%02d.ckpt", m);
    EXPECT_FALSE(ReadText(dir + name).empty()) << name;
  }
  // Nothing of the group is left running (tee may take a moment to see the
  // end of the sim's output).
  int alive = 0;
  for (int i = 0; i < 50 && (alive = kill(-pid, 0)) == 0; ++i) {
    usleep(100'000);
  }
  EXPECT_EQ(alive, -1);
}

}  // namespace
}  // namespace hbf
