// Bad configuration and arguments stop before anything starts, with a
// message naming the problem and exit code 2, and leave no run folder that
// looks complete.
#include <string>

#include <gtest/gtest.h>

#include "tests/integration/run_helpers.h"

namespace hbf {
namespace {

using testing::BinaryDir;
using testing::FreshDir;
using testing::ReadText;
using testing::RunCommand;

std::string Sim() { return "'" + BinaryDir() + "/sim/hbf-sim'"; }

void ExpectBadInput(const std::string& command, const std::string& message) {
  const auto result = RunCommand(command);
  EXPECT_EQ(result.exit_code, 2) << command << "\n" << result.output;
  EXPECT_NE(result.output.find(message), std::string::npos) << command << "\n"
                                                            << result.output;
}

TEST(BadInputTest, SimNamesTheKeyAndAcceptedValues) {
  ExpectBadInput(Sim() + " --check --run.stepz 10", "run.stepz");
  ExpectBadInput(Sim() + " --check --run.env moon",
                 "pendulum, cart_pole, cart_double_pole, half_cheetah");
  ExpectBadInput(Sim() + " --check --run.steps -5", "run.steps");
  ExpectBadInput(Sim() + " --check --ddpg.actor_lr fast", "ddpg.actor_lr");
  ExpectBadInput(Sim() + " --check --arbiter.strategy DC-XX", "DC-ED-DC");
  ExpectBadInput(Sim() + " --check --arbiter.percentile 1.5", "percentile");
  ExpectBadInput(Sim() + " --check --lcm.url 'udpm://239.255.76.67:7667?ttl=9'",
                 "ttl");
  ExpectBadInput(Sim() + " --check --run.members 4 --member.6.actor_lr 0.001",
                 "member.6.actor_lr");
  ExpectBadInput(Sim() + " --check --config /nonexistent.ini",
                 "/nonexistent.ini");
  const std::string dir = FreshDir("badini");
  RunCommand("printf '[run]\\nsteps = 10\\n[ddpg]\\nlayer3 = 5\\n' > " + dir +
             "/bad.ini");
  ExpectBadInput(Sim() + " --check --config " + dir + "/bad.ini",
                 "ddpg.layer3");
}

TEST(BadInputTest, LaunchScriptStopsBeforeStartingAnything) {
  const std::string dir = FreshDir("badlaunch");
  ExpectBadInput(
      "launch_scripts/run_local.sh configs/pendulum/good.ini "
      "--run.steps lots --run.out " +
          dir + "/run",
      "run.steps");
  // No run folder was made.
  EXPECT_EQ(RunCommand("test -e " + dir + "/run").exit_code, 1);
  ExpectBadInput("launch_scripts/run_local.sh nowhere.ini", "nowhere.ini");
  ExpectBadInput(
      "launch_scripts/run_local.sh configs/pendulum/good.ini "
      "--ttl 5",
      "--ttl");
  ExpectBadInput(
      "launch_scripts/run_members.sh --members 3-1 --lcm-url "
      "'udpm://239.255.76.67:7700?ttl=1'",
      "--members");
}

TEST(BadInputTest, ProcessesRejectBadArguments) {
  ExpectBadInput("'" + BinaryDir() + "/learner/hbf-learner' --member 99",
                 "--member 99");
  ExpectBadInput("'" + BinaryDir() + "/learner/hbf-learner'", "member");
  ExpectBadInput(
      "'" + BinaryDir() + "/arbiter/hbf-arbiter' --lcm-url http://nowhere",
      "udpm://");
  ExpectBadInput("'" + BinaryDir() + "/common/hbf-logger' --output", "output");
}

}  // namespace
}  // namespace hbf
