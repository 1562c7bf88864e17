// Authenticated traffic (docs/security.md): in a run with a run key, forged
// messages (without the key or with another key) and messages of the run
// captured and replayed later are refused and counted by every process,
// and change nothing; a ttl=1 run refuses to start without a key unless
// told to run insecure, and then warns in every process.
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "common/lcm_bus.h"
#include "hbf/final_action_t.hpp"
#include "hbf/proposal_t.hpp"
#include "hbf/run_end_t.hpp"
#include "hbf/step_t.hpp"
#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

constexpr int kEach = 15;  // forged messages of each kind, per forger

std::string MakeKey(const std::string& path) {
  const auto made = RunCommand(Bin("common/hbf-keygen") + " " + path);
  EXPECT_EQ(made.exit_code, 0) << made.output;
  return path;
}

// Publishes one forged step, proposal, final action and run end of run
// `run_id` for step `now` on `bus`.
void Forge(LcmBus* bus, int64_t run_id, int64_t now, const step_t& step_seen) {
  step_t step = step_seen;
  step.step = now + 1;
  bus->Publish("HBF_STEP", step);
  proposal_t proposal{};
  proposal.run_id = run_id;
  proposal.step = now;
  proposal.member = 1;
  proposal.action_dim = 1;
  proposal.action = {2.0f};
  bus->Publish("HBF_PROPOSAL_01", proposal);
  final_action_t action{};
  action.run_id = run_id;
  action.step = now;
  action.action_dim = 1;
  action.action = {2.0f};
  bus->Publish("HBF_ACTION", action);
  run_end_t end{};
  end.run_id = run_id;
  end.status = run_end_t::FAILED;
  end.reason = "forged";
  bus->Publish("HBF_RUN_END", end);
}

TEST(AuthTrafficTest, ForgedAndReplayedMessagesAreRefusedAndChangeNothing) {
  const std::string dir = FreshDir("auth");
  const std::string key = MakeKey(dir + "/run.key");
  MakeKey(dir + "/other.key");
  const std::string common = " --run.seed 5";
  // The undisturbed reference runs without a key: authentication changes
  // nothing in a run.
  Background reference(LaunchLocal() + SmallRun(4, 2500, 7931, 931) + common +
                           " --run.out " + dir + "/reference",
                       dir + "/reference.txt");
  Background target(LaunchLocal() + SmallRun(4, 2500, 7932, 932) + common +
                        " --log --key-file " + key + " --run.out " + dir +
                        "/target",
                    dir + "/target.txt");
  const std::string url = "udpm://239.255.76.67:7932?ttl=0";

  // A recorder without the key captures the run's datagrams as they
  // travel, to replay them later.
  ASSERT_TRUE(WaitFor(
      [&] { return access((dir + "/target/logs").c_str(), F_OK) == 0; }, 60));
  Background capture(Bin("common/hbf-logger") + " --lcm-url '" + url +
                         "' --output " + dir + "/capture.lcmlog",
                     dir + "/capture.txt");

  // Watches the run without the key: a bus without a key checks nothing
  // and decodes the messages before their trailers.
  LcmBus watcher(url);
  std::atomic<int64_t> current{-1};
  step_t seen_step{};
  bool have_step = false;
  watcher.Subscribe<step_t>("HBF_STEP",
                            [&](const step_t& msg, const std::string&) {
                              if (msg.run_id != 932 || msg.step <= current)
                                return;
                              current = msg.step;
                              if (!have_step && msg.needs_action) {
                                seen_step = msg;
                                have_step = true;
                              }
                            });
  while ((current < 300 || !have_step) && target.Running()) {
    watcher.HandleTimeout(50);
  }
  ASSERT_GE(current, 300) << target.Output();
  kill(-capture.pid(), SIGTERM);
  ASSERT_EQ(capture.Wait(10), 0) << capture.Output();

  RunKey other{};
  {
    std::ifstream in(dir + "/other.key", std::ios::binary);
    in.read(reinterpret_cast<char*>(other.data()), other.size());
  }
  LcmBus stranger(url), wrong(url);
  wrong.SetRunKey(other);
  int rounds = 0;
  for (; rounds < kEach && target.Running(); ++rounds) {
    watcher.HandlePending();
    Forge(&stranger, 932, current, seen_step);
    Forge(&wrong, 932, current, seen_step);
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  ASSERT_EQ(rounds, kEach) << "the run ended early: " << target.Output();
  // The captured messages of this run, replayed with lcm-logplayer.
  const auto replay =
      RunCommand("launch_scripts/replay.sh " + dir +
                 "/capture.lcmlog --speed 4 --lcm-url '" + url + "'");
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  ASSERT_TRUE(target.Running()) << "replay ended the run: " << target.Output();

  ASSERT_EQ(target.Wait(180), 0) << target.Output();
  ASSERT_EQ(reference.Wait(60), 0) << reference.Output();
  const std::string t = dir + "/target", r = dir + "/reference";
  EXPECT_EQ(ReadText(t + "/status"), "completed\n");
  // Counted by every process: the sim hears the forged and the replayed
  // final actions...
  const std::string summary = ReadText(t + "/summary.txt");
  EXPECT_GT(NumberAfter(summary, "foreign-run, "), 2 * kEach) << summary;
  // ...the arbiter the steps, proposals and run ends too...
  const std::string arbiter = t + "/arbiter_summary.txt";
  EXPECT_GT(SummaryValue(arbiter, "bus_unauthenticated"), 2 * 3 * kEach);
  EXPECT_EQ(SummaryValue(arbiter, "bus_undecodable"), 0);
  EXPECT_EQ(SummaryValue(arbiter, "proposals_ignored"),
            SummaryValue(r + "/arbiter_summary.txt", "proposals_ignored"));
  // ...and each learner the steps and run ends.
  for (int m = 0; m < 4; ++m) {
    char name[64];
    std::snprintf(name, sizeof(name), "/logs/learner_%02d.log", m);
    const std::string log = ReadText(t + name);
    EXPECT_GT(NumberAfter(log, "foreign-run, "), 2 * 2 * kEach) << log;
    // Not one forged step reached a learner's own checks.
    EXPECT_FALSE(Contains(log, "ignoring step")) << log;
  }
  // The reference (no key) heard none of it.
  EXPECT_EQ(SummaryValue(r + "/arbiter_summary.txt", "bus_unauthenticated"), 0);
  // None of it changed anything: the same actions as the reference.
  const std::string actions = ReadText(r + "/actions.csv");
  EXPECT_GT(actions.size(), 2000u);
  EXPECT_EQ(ReadText(t + "/actions.csv"), actions);
  // The run's log (hbf-logger with the key: authenticated messages only,
  // trailers kept) is re-arbitrated offline to the same actions.
  const auto offline =
      RunCommand(Bin("arbiter/hbf-arbiter-offline") + " --input " + t +
                 "/run.lcmlog --compare " + "--output " + dir + "/offline.csv");
  EXPECT_EQ(offline.exit_code, 0) << offline.output;
}

TEST(AuthTrafficTest, TtlOneNeedsAKeyOrAnExplicitInsecureRun) {
  const std::string dir = FreshDir("auth_ttl");
  const std::string run = SmallRun(2, 300, 7934, 934) + " --ttl 1";
  const auto refused =
      RunCommand(LaunchLocal() + run + " --run.out " + dir + "/nokey");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_TRUE(Contains(refused.output, "hbf-keygen FILE")) << refused.output;
  EXPECT_TRUE(Contains(refused.output, "--key-file FILE")) << refused.output;
  EXPECT_NE(access((dir + "/nokey").c_str(), F_OK), 0);
  // Each process refuses by itself too.
  const std::string lan = " --lcm-url 'udpm://239.255.76.67:7935?ttl=1'";
  for (const std::string& process :
       {Bin("learner/hbf-learner") + " --member 0" + lan,
        Bin("arbiter/hbf-arbiter") + lan, Bin("monitor/hbf-top") + lan,
        Bin("common/hbf-logger") + lan + " --output " + dir + "/x.lcmlog",
        Bin("common/hbf-checkpoint") + lan + " --run-id 1"}) {
    const auto result = RunCommand(process);
    EXPECT_EQ(result.exit_code, 2) << process << ": " << result.output;
    EXPECT_TRUE(Contains(result.output, "hbf-keygen FILE")) << result.output;
  }
  // A key others can read is refused, naming the fix.
  const std::string key = MakeKey(dir + "/run.key");
  ASSERT_EQ(chmod(key.c_str(), 0644), 0);
  const auto open_key = RunCommand(LaunchLocal() + run + " --key-file " + key +
                                   " --run.out " + dir + "/openkey");
  EXPECT_EQ(open_key.exit_code, 2) << open_key.output;
  EXPECT_TRUE(Contains(open_key.output, "chmod 600")) << open_key.output;
  // The explicit opt-out runs, and every process says so.
  const auto insecure = RunCommand(
      LaunchLocal() + run + " --insecure --run.out " + dir + "/insecure");
  ASSERT_EQ(insecure.exit_code, 0) << insecure.output;
  for (const char* log :
       {"sim.log", "arbiter.log", "learner_00.log", "learner_01.log"}) {
    EXPECT_TRUE(
        Contains(ReadText(dir + "/insecure/logs/" + log), "WARNING: insecure"))
        << log;
  }
}

}  // namespace
}  // namespace hbf
