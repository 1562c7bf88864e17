// A run with no member left cannot learn: it fails, it does not run to its
// end on safe actions and call that a completion. Members that cannot fit
// in memory are refused before anything starts.
#include <signal.h>

#include <string>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

TEST(NoMembersTest, ARunWhoseMembersAllDieFails) {
  const std::string dir = FreshDir("no_members_left");
  const std::string run = dir + "/run";
  // --no-restart: the sim's own judgement, not run_local.sh's restarts.
  Background script(LaunchLocal() + SmallRun(3, 100000, 7886, 7886) +
                        " --no-restart --run.peer_timeout_s 2 --run.out " + run,
                    dir + "/script.txt");
  ASSERT_TRUE(
      WaitFor([&] { return ReadCsv(run + "/episodes.csv").size() >= 3; }, 90))
      << script.Output();
  for (pid_t p : FindProcesses({"hbf-learner", "7886"})) kill(p, SIGKILL);
  const double killed = NowSeconds();
  const int code = script.Wait(60);
  const std::string output = script.Output();
  EXPECT_EQ(code, 1) << output;
  EXPECT_LT(NowSeconds() - killed, 20) << output;
  EXPECT_EQ(ReadText(run + "/status").rfind("failed: no member left", 0), 0u)
      << ReadText(run + "/status");
  ExpectWellFormedCsv(run + "/episodes.csv", 3);
}

TEST(NoMembersTest, MembersThatCannotFitAreRefusedByCheck) {
  const std::string dir = FreshDir("no_members_fit");
  const auto result = RunCommand(
      LaunchLocal() + SmallRun(1, 1000, 7887, 7887) +
      " --ddpg.layer1 100000 --ddpg.layer2 100000 --run.out " + dir + "/run");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_TRUE(Contains(result.output, "member 0 cannot fit")) << result.output;
}

}  // namespace
}  // namespace hbf
