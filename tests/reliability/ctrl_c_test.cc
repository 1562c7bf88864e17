// Ctrl-C of a whole run (SIGINT to the launch script's process group) is a
// stop, whichever process notices it first: exit code 3, a "stopped: "
// status, never "the run failed". A Ctrl-C reaches every process at once;
// a running run with whole-run sets stops at the end of the episode in
// progress with a set (docs/resume.md, "Stopping a run"), the others
// following hbf-sim. Under load the arbiter or a learner often sees the
// signal before hbf-sim does; that order is forced here by signalling them
// a moment before the rest of the group, and, for longer than their wait
// for the sim's word, so that they stop alone first.
#include <signal.h>
#include <unistd.h>

#include <string>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

// Signals the processes named `first`, then after `lead_us` the whole
// group; returns the run folder's status.
std::string StopWithFirst(const std::string& name, int port,
                          const std::string& first, useconds_t lead_us) {
  const std::string dir = FreshDir(name);
  const std::string run = dir + "/run";
  Background script(LaunchLocal() + SmallRun(4, 100000, port, port) +
                        " --run.checkpoint_every_episodes 2 --run.out " + run,
                    dir + "/script.txt");
  EXPECT_TRUE(
      WaitFor([&] { return ReadCsv(run + "/episodes.csv").size() >= 3; }, 90))
      << script.Output();
  const auto pids = FindProcesses({first, std::to_string(port)});
  EXPECT_FALSE(pids.empty()) << first;
  for (pid_t p : pids) EXPECT_EQ(kill(p, SIGINT), 0);
  usleep(lead_us);
  EXPECT_EQ(kill(-script.pid(), SIGINT), 0);
  const int code = script.Wait(60);
  const std::string output = script.Output();
  EXPECT_EQ(code, 3) << output;
  const std::string status = ReadText(run + "/status");
  EXPECT_EQ(status.rfind("stopped: ", 0), 0u) << status;
  EXPECT_FALSE(Contains(output, "the run failed")) << output;
  EXPECT_FALSE(Contains(output, "completed without member")) << output;
  EXPECT_TRUE(Contains(output,
                       "continue it with: launch_scripts/run_local.sh "
                       "--resume " +
                           run))
      << output;
  ExpectWellFormedCsv(run + "/episodes.csv", 3);
  return status;
}

// Signalled 0.3 s before the others, they hear hbf-sim's stop within their
// second of waiting and follow it: the run stops at an episode's end with
// a set.
TEST(CtrlCTest, AStopIsAStopWhenTheArbiterNoticesFirst) {
  const std::string status =
      StopWithFirst("ctrlc_arbiter", 7861, "hbf-arbiter", 300'000);
  EXPECT_TRUE(Contains(status, ", at the end of episode ")) << status;
  EXPECT_TRUE(Contains(status, " written")) << status;
}

TEST(CtrlCTest, AStopIsAStopWhenTheLearnersNoticeFirst) {
  const std::string status =
      StopWithFirst("ctrlc_learners", 7862, "hbf-learner", 300'000);
  EXPECT_TRUE(Contains(status, ", at the end of episode ")) << status;
}

// Signalled 1.5 s before the others, the arbiter stops alone; the sim's
// stop cannot reach the episode's end without it, and is still a stop.
TEST(CtrlCTest, AStopIsAStopWhenTheArbiterStoppedAloneFirst) {
  const std::string status =
      StopWithFirst("ctrlc_arbiter_alone", 7864, "hbf-arbiter", 1'500'000);
  EXPECT_TRUE(Contains(status, "before its end: arbiter lost: ")) << status;
  EXPECT_TRUE(Contains(status, "(the previous set holds the run)")) << status;
}

// A member stopped alone waits a second for the sim's stop, hears none and
// stops; the run goes on without it. Long enough that the run sees it
// missing after that second.
TEST(CtrlCTest, AMemberStoppedAloneIsReportedWhenTheRunCompletes) {
  const std::string dir = FreshDir("ctrlc_one_member");
  const std::string run = dir + "/run";
  Background script(
      LaunchLocal() + SmallRun(4, 15000, 7863, 7863) + " --run.out " + run,
      dir + "/script.txt");
  ASSERT_TRUE(
      WaitFor([&] { return ReadCsv(run + "/episodes.csv").size() >= 3; }, 90))
      << script.Output();
  const auto pids = FindProcesses({"hbf-learner", "--member 2", "7863"});
  ASSERT_EQ(pids.size(), 1u);
  ASSERT_EQ(kill(pids[0], SIGTERM), 0);
  const int code = script.Wait(180);
  const std::string output = script.Output();
  EXPECT_EQ(code, 4) << output;  // completed, but without a member
  EXPECT_TRUE(Contains(output, "completed without member(s) 2")) << output;
  // The status names the member the run went on without.
  const std::string status = ReadText(run + "/status");
  EXPECT_EQ(status.rfind("completed, but member 2 was lost for ", 0), 0u)
      << status;
}

}  // namespace
}  // namespace hbf
