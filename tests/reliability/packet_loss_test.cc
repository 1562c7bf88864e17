// Packet loss (nftables drop rules) and disorder (a relay that delays,
// reorders, duplicates and replays messages): the run completes, what was
// lost or late is counted, and nothing is acted on for the wrong step.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

// Sum of the number before `label` on the learners' last log lines.
long LearnerCount(const std::string& run, int first, int last,
                  const std::string& label) {
  long sum = 0;
  for (int m = first; m <= last; ++m) {
    char name[64];
    std::snprintf(name, sizeof(name), "/logs/learner_%02d.log", m);
    const std::string log = ReadText(run + name);
    const size_t end = log.rfind(" " + label);
    if (end == std::string::npos) {
      ADD_FAILURE() << "no '" << label << "' in " << name << ":\n" << log;
      continue;
    }
    const size_t start = log.rfind(' ', end - 1);
    sum += std::stol(log.substr(start + 1, end - start - 1));
  }
  return sum;
}

TEST(PacketLossTest, FivePercentLossCompletesAndEqualsTheLosslessRun) {
  RequireNft();
  const std::string dir = FreshDir("loss");
  const std::string common =
      SmallRun(4, 400, 7841, 841) + " --run.seed 5 --run.resend_ms 100";
  const auto clean =
      RunCommand(LaunchLocal() + common + " --run.out " + dir + "/clean");
  ASSERT_EQ(clean.exit_code, 0) << clean.output;
  // About 1 in 20 datagrams to the run's port is dropped, for every
  // receiver of this namespace.
  DropUdp(7841, 20);
  const auto lossy =
      RunCommand(LaunchLocal() + common + " --run.out " + dir + "/lossy");
  ASSERT_EQ(lossy.exit_code, 0) << lossy.output;
  const long dropped = DroppedPackets();
  EXPECT_GT(dropped, 100);
  const std::string run = dir + "/lossy";
  EXPECT_EQ(ReadText(run + "/status"), "completed\n");
  // Lost steps, proposals and actions were repeated and counted...
  const std::string summary = ReadText(run + "/summary.txt");
  EXPECT_GT(NumberAfter(summary, "steps resent "), 10) << summary;
  EXPECT_GT(SummaryValue(run + "/arbiter_summary.txt", "actions_repeated") +
                SummaryValue(run + "/arbiter_summary.txt", "proposals_ignored"),
            0);
  EXPECT_GT(LearnerCount(run, 0, 3, "proposals repeated"), 0);
  // ...and no decision used a proposal of another step: the run is the
  // lossless one, action for action.
  EXPECT_EQ(SummaryValue(run + "/arbiter_summary.txt", "member_steps_missing"),
            0);
  EXPECT_EQ(ReadText(run + "/actions.csv"),
            ReadText(dir + "/clean/actions.csv"));
  EXPECT_EQ(Column(ReadCsv(run + "/results.csv"), "test_return"),
            Column(ReadCsv(dir + "/clean/results.csv"), "test_return"));
  std::printf("dropped %ld datagrams\n", dropped);
}

TEST(PacketLossTest, ReorderedDuplicatedAndReplayedMessagesAreCounted) {
  const std::string dir = FreshDir("reorder");
  const std::string run = dir + "/run";
  const std::string url_a = "udpm://239.255.76.67:7842?ttl=0";
  const std::string url_b = "udpm://239.255.76.67:7843?ttl=0";
  // Sim, arbiter, logger and member 0 on port A; members 1-3 on port B,
  // which hears the sim and the arbiter only through the relay.
  Background relay(Bin("tests/reliability/hbf-test-reorder-relay") + " --a '" +
                       url_a + "' --b '" + url_b +
                       "' --seed 3 --delay-ms 10 --duplicate 0.05 "
                       "--replay 0.02",
                   dir + "/relay.txt");
  ASSERT_TRUE(WaitFor([&] { return Contains(relay.Output(), "relay:"); }, 10));
  Background members("launch_scripts/run_members.sh --members 1-3 --lcm-url '" +
                         url_b + "' --run-id 842 --out " + run,
                     dir + "/members.txt");
  const auto script = RunCommand(LaunchLocal() + SmallRun(4, 400, 7842, 842) +
                                 " --members 0-0 --log --run.out " + run);
  ASSERT_EQ(script.exit_code, 0) << script.output;
  EXPECT_EQ(members.Wait(60), 0) << members.Output();
  kill(-relay.pid(), SIGTERM);
  ASSERT_EQ(relay.Wait(10), 0);
  const std::string stats = relay.Output();
  std::printf("%s", stats.c_str());
  EXPECT_GT(NumberAfter(stats, "reordered "), 0) << stats;
  EXPECT_GT(NumberAfter(stats, "duplicated "), 0) << stats;
  EXPECT_GT(NumberAfter(stats, "replayed "), 0) << stats;

  EXPECT_EQ(ReadText(run + "/status"), "completed\n");
  // Duplicated and replayed proposals were ignored, not used twice; old
  // and repeated steps were ignored or answered with the same proposal.
  EXPECT_GT(SummaryValue(run + "/arbiter_summary.txt", "proposals_ignored"), 0);
  EXPECT_GT(LearnerCount(run, 1, 3, "ignored") +
                LearnerCount(run, 1, 3, "proposals repeated"),
            0);
  // Every executed action is finite, for a step after the one before.
  const auto actions = ReadCsv(run + "/actions.csv");
  ASSERT_GT(actions.size(), 600u);
  for (size_t r = 1; r < actions.size(); ++r) {
    ASSERT_EQ(actions[r].size(), 4u);
    EXPECT_TRUE(std::isfinite(std::stod(actions[r][3])));
    if (r > 1)
      EXPECT_GT(std::stol(actions[r][0]), std::stol(actions[r - 1][0]));
  }
  // Each logged decision is what the strategy makes of the proposals
  // logged for that very step.
  const auto offline =
      RunCommand(Bin("arbiter/hbf-arbiter-offline") + " --input " + run +
                 "/run.lcmlog --compare "
                 "--output " +
                 dir + "/offline.csv");
  EXPECT_EQ(offline.exit_code, 0) << offline.output;
}

}  // namespace
}  // namespace hbf
