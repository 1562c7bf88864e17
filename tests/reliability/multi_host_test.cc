// Runs over several test hosts (network namespaces joined by a bridge, LCM
// ttl=1) equal the single-host run; ttl=0 keeps traffic on its host.
#include <signal.h>

#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

constexpr const char* kGroup = "udpm://239.255.76.67:";

// A run key in `dir` (one file: the test hosts share this file system, as
// the same path on every host would, copied with mode 0600).
std::string MakeKey(const std::string& dir) {
  const std::string key = dir + "/run.key";
  const auto made = RunCommand(Bin("common/hbf-keygen") + " " + key);
  EXPECT_EQ(made.exit_code, 0) << made.output;
  return key;
}

// Authenticated, as every ttl=1 run must be (docs/security.md).
TEST(MultiHostTest, SixteenLearnersOnThreeHostsEqualTheSingleHostRun) {
  const std::string dir = FreshDir("multihost");
  const std::string key = MakeKey(dir);
  const std::string flags = " --run.seed 3 --run.start_timeout_s 120";
  // The reference: everything in this test's own namespace (ttl=0).
  const auto single = RunCommand(LaunchLocal() + SmallRun(16, 400, 7811, 811) +
                                 flags + " --run.out " + dir + "/single");
  ASSERT_EQ(single.exit_code, 0) << single.output;

  // Host 1: sim, arbiter, members 0-5; hosts 2 and 3: members 6-10, 11-15.
  TestHosts hosts(3, 11);
  ASSERT_TRUE(hosts.ok());
  const std::string url = std::string(kGroup) + "7812?ttl=1";
  Background h2(hosts.In(2,
                         "launch_scripts/run_members.sh --members 6-10 "
                         "--key-file " +
                             key + " --lcm-url '" + url +
                             "' --run-id 812 --out " + dir + "/h2"),
                dir + "/h2.txt");
  Background h3(hosts.In(3,
                         "launch_scripts/run_members.sh --members 11-15 "
                         "--key-file " +
                             key + " --lcm-url '" + url +
                             "' --run-id 812 --out " + dir + "/h3"),
                dir + "/h3.txt");
  const auto multi =
      RunCommand(hosts.In(1, LaunchLocal() + SmallRun(16, 400, 7812, 812) +
                                 flags + " --ttl 1 --key-file " + key +
                                 " --members 0-5 --run.out " + dir + "/multi"));
  ASSERT_EQ(multi.exit_code, 0) << multi.output;
  EXPECT_EQ(h2.Wait(60), 0) << h2.Output();
  EXPECT_EQ(h3.Wait(60), 0) << h3.Output();

  EXPECT_EQ(ReadText(dir + "/multi/status"), "completed\n");
  // Every member answered every step: the same run, bit for bit.
  EXPECT_EQ(
      SummaryValue(dir + "/multi/arbiter_summary.txt", "member_steps_missing"),
      0);
  EXPECT_EQ(Column(ReadCsv(dir + "/multi/results.csv"), "test_return"),
            Column(ReadCsv(dir + "/single/results.csv"), "test_return"));
  EXPECT_EQ(Column(ReadCsv(dir + "/multi/episodes.csv"), "return"),
            Column(ReadCsv(dir + "/single/episodes.csv"), "return"));
  const std::string actions = ReadText(dir + "/single/actions.csv");
  EXPECT_GT(actions.size(), 600u * 4);
  EXPECT_EQ(ReadText(dir + "/multi/actions.csv"), actions);
  // The remote members wrote their files on their own hosts' folders.
  EXPECT_GT(ReadCsv(dir + "/h2/learner_08.csv").size(), 1u);
  EXPECT_FALSE(ReadText(dir + "/h3/checkpoints/member_15.ckpt").empty());
  // Every message was authenticated, none refused.
  EXPECT_EQ(
      SummaryValue(dir + "/multi/arbiter_summary.txt", "bus_unauthenticated"),
      0);
  EXPECT_EQ(
      NumberAfter(ReadText(dir + "/h3/logs/learner_15.log"), "foreign-run, "),
      0);
}

// The plant on a host of its own (docs/plants.md): the robot's computer
// runs hbf-plant, the ensemble runs elsewhere; the run is the one made with
// the pendulum inside hbf-sim.
// A member added to a running run from another host (docs/resume.md,
// "Joining a run"): the run started without it, it joins from scratch, the
// arbiter admits it at the lowest standing and the run's files say when.
TEST(MultiHostTest, AMemberJoinsARunningRunFromAnotherHost) {
  const std::string dir = FreshDir("multihost_join");
  const std::string key = MakeKey(dir);
  TestHosts hosts(2, 18);
  ASSERT_TRUE(hosts.ok());
  const std::string url = std::string(kGroup) + "7818?ttl=1";
  const std::string run = dir + "/run";
  // Members 0-2 here; the run does not wait for member 3.
  Background sim(
      hosts.In(1, LaunchLocal() + SmallRun(4, 12000, 7818, 818) +
                      " --run.start_timeout_s 2 --ttl 1 --key-file " + key +
                      " --members 0-2 --run.out " + run),
      dir + "/h1.txt");
  ASSERT_TRUE(
      WaitFor([&] { return ReadCsv(run + "/episodes.csv").size() >= 4; }, 90))
      << sim.Output();
  Background joiner(hosts.In(2,
                             "launch_scripts/run_members.sh --join "
                             "--members 3 --key-file " +
                                 key + " --lcm-url '" + url +
                                 "' --run-id 818 --out " + dir + "/h2"),
                    dir + "/h2.txt");
  // Started without member 3, which was missing until it joined: exit 4.
  EXPECT_EQ(sim.Wait(180), 4) << sim.Output();
  EXPECT_EQ(joiner.Wait(60), 0) << joiner.Output();
  const std::string arbiter = ReadText(run + "/arbiter_summary.txt");
  const double joined_at =
      SummaryValue(run + "/arbiter_summary.txt", "member 3 joined_at_step");
  EXPECT_GT(joined_at, 300) << arbiter;
  EXPECT_TRUE(
      Contains(ReadText(run + "/logs/arbiter.log"), "member 3 joined at step"));
  EXPECT_TRUE(
      Contains(ReadText(dir + "/h2/logs/learner_03.log"), "joined run 818"));
  // Missing before it joined, there after; its own rows from then on.
  const auto rows = ReadCsv(run + "/arbiter.csv");
  ASSERT_GT(rows.size(), 8u);
  EXPECT_EQ(rows.back()[2], "3");
  EXPECT_EQ(rows.back()[7], "0") << "member 3 missing at the end";
  EXPECT_EQ(rows[4][2], "3");
  EXPECT_EQ(rows[4][7], rows[4][3]) << "member 3 there in episode 0";
  EXPECT_GT(ReadCsv(dir + "/h2/learner_03.csv").size(), 2u);
  EXPECT_TRUE(Contains(ReadText(run + "/status"), "member 3 was lost for"))
      << ReadText(run + "/status");
}

// A member on another host that dies is restarted there by
// run_members.sh from its own newest part (docs/resume.md, "Self-healing
// members"); the run goes on meanwhile and completes.
TEST(MultiHostTest, ARemoteMemberThatDiesIsRestartedByRunMembers) {
  const std::string dir = FreshDir("multihost_restart");
  const std::string key = MakeKey(dir);
  TestHosts hosts(2, 19);
  ASSERT_TRUE(hosts.ok());
  const std::string url = std::string(kGroup) + "7819?ttl=1";
  const std::string run = dir + "/run";
  Background members(hosts.In(2,
                              "launch_scripts/run_members.sh --members 2-3 "
                              "--key-file " +
                                  key + " --lcm-url '" + url +
                                  "' --run-id 819 --out " + dir + "/h2"),
                     dir + "/h2.txt");
  Background sim(hosts.In(1, LaunchLocal() + SmallRun(4, 12000, 7819, 819) +
                                 " --run.checkpoint_every_episodes 2"
                                 " --run.start_timeout_s 120 --ttl 1 "
                                 "--key-file " +
                                 key + " --members 0-1 --run.out " + run),
                 dir + "/h1.txt");
  const std::string log = dir + "/h2/logs/learner_03.log";
  ASSERT_TRUE(WaitFor(
      [&] {
        return ReadCsv(run + "/episodes.csv").size() >= 5 &&
               RunCommand(
                   "ls '" + dir +
                   "/h2/resume' | grep -qE '^member_03[.]set_[0-9]+[.]ckpt$'")
                       .exit_code == 0;
      },
      90))
      << sim.Output() << ReadText(log);
  // On host 2, the namespace of its script.
  const auto pids = FindProcesses({"hbf-learner", "--member 3", "7819"},
                                  std::to_string(members.pid()));
  ASSERT_EQ(pids.size(), 1u);
  ASSERT_EQ(kill(pids[0], SIGKILL), 0);
  const std::string parts_at_kill =
      RunCommand("ls -l '" + dir + "/h2/resume'").output;
  // Lost for a while, back: the run completes with exit 4; the members'
  // script ends cleanly, having restarted it once.
  EXPECT_EQ(sim.Wait(180), 4) << sim.Output();
  EXPECT_EQ(members.Wait(60), 0) << members.Output();
  const std::string output = members.Output();
  EXPECT_TRUE(Contains(output,
                       "learner 3 was killed by signal 9; restarting it in 1 s "
                       "from its newest checkpoint (restart 1 of 3)"))
      << output;
  EXPECT_TRUE(Contains(output,
                       "learner 3 was restarted 1 time (was killed by signal "
                       "9)"))
      << output;
  // It came back from its own part, kept in its own folder with its memory.
  const std::string text = ReadText(log);
  EXPECT_TRUE(Contains(text, "=== run_members.sh: restart 1 of learner 3"))
      << text;
  EXPECT_TRUE(Contains(
      text, "from its last checkpoint " + dir + "/h2/resume/member_03.set_"))
      << text << "\nits parts when it was killed:\n"
      << parts_at_kill;
  EXPECT_TRUE(Contains(ReadText(run + "/status"),
                       "completed, but member 3 was lost for "))
      << ReadText(run + "/status");
}

// Scale (docs/multi-machine.md, "64 members on 4 hosts"): 64 members, 16 on
// each of 4 hosts, with a run key, complete a lockstep and a real-time run.
// Small networks and memories, so that 64 learners fit a 2-core machine.
void RunSixtyFourMembers(const std::string& name, int port,
                         const std::string& mode_flags, int steps) {
  SCOPED_TRACE(name);
  const std::string dir = FreshDir(name);
  const std::string key = MakeKey(dir);
  TestHosts hosts(4, port - 7800);
  ASSERT_TRUE(hosts.ok());
  const std::string id = std::to_string(port);
  const std::string url = std::string(kGroup) + id + "?ttl=1";
  std::vector<std::unique_ptr<Background>> others;
  for (int h = 2; h <= 4; ++h) {
    const std::string members =
        std::to_string(16 * (h - 1)) + "-" + std::to_string(16 * h - 1);
    others.push_back(std::make_unique<Background>(
        hosts.In(h, "launch_scripts/run_members.sh --members " + members +
                        " --key-file " + key + " --lcm-url '" + url +
                        "' --run-id " + id + " --out " + dir + "/h" +
                        std::to_string(h)),
        dir + "/h" + std::to_string(h) + ".txt"));
  }
  const auto run = RunCommand(hosts.In(
      1, LaunchLocal() + SmallRun(64, steps, port, port) + mode_flags +
             " --ddpg.layer1 16 --ddpg.layer2 16 --ddpg.memory_size 2000"
             " --ddpg.observation_steps " +
             std::to_string(steps / 2) +
             " --run.checkpoint_every_episodes 2"
             " --run.start_timeout_s 120 --ttl 1 --key-file " +
             key + " --members 0-15 --run.out " + dir + "/run"));
  // Real time on a busy machine may lose a member for a few steps (exit 4,
  // "completed, but ..."); lockstep never.
  const bool realtime = !mode_flags.empty();
  EXPECT_TRUE(run.exit_code == 0 || (realtime && run.exit_code == 4))
      << run.output;
  for (auto& h : others) EXPECT_EQ(h->Wait(60), 0) << h->Output();
  const std::string status = ReadText(dir + "/run/status");
  EXPECT_EQ(status.rfind("completed", 0), 0u) << status;
  if (!realtime) EXPECT_EQ(status, "completed\n");
  // Whole-run sets at that scale: every member wrote its part, the remote
  // ones into their own folders.
  EXPECT_TRUE(
      Contains(ReadText(dir + "/run/logs/sim.log"), "written (64 members, "))
      << ReadText(dir + "/run/logs/sim.log");
  EXPECT_EQ(RunCommand("ls '" + dir + "/h4/resume' | grep -q member_63.set_")
                .exit_code,
            0);
  // Every member of every host took part: its proposals decided steps.
  const auto arbiter = ReadCsv(dir + "/run/arbiter.csv");
  std::vector<double> received(64, 0), decided(64, 0);
  for (size_t r = 1; r < arbiter.size(); ++r) {
    const int m = std::stoi(arbiter[r][2]);
    ASSERT_TRUE(m >= 0 && m < 64) << m;
    decided[static_cast<size_t>(m)] += std::stod(arbiter[r][3]);
    received[static_cast<size_t>(m)] +=
        std::stod(arbiter[r][3]) - std::stod(arbiter[r][7]);
  }
  for (int m = 0; m < 64; ++m) {
    EXPECT_GT(decided[static_cast<size_t>(m)], 0) << "member " << m;
    EXPECT_GT(received[static_cast<size_t>(m)],
              0.9 * decided[static_cast<size_t>(m)])
        << "member " << m;
  }
  // Every message was authenticated, none refused.
  EXPECT_EQ(
      SummaryValue(dir + "/run/arbiter_summary.txt", "bus_unauthenticated"), 0);
  EXPECT_GT(ReadCsv(dir + "/h4/learner_63.csv").size(), 1u);
}

TEST(MultiHostTest, SixtyFourMembersOnFourHostsCompleteInLockstep) {
  RunSixtyFourMembers("multihost_64_lockstep", 7826, "", 400);
}

TEST(MultiHostTest, SixtyFourMembersOnFourHostsCompleteInRealTime) {
  RunSixtyFourMembers("multihost_64_realtime", 7827,
                      " --run.mode realtime --run.time_scale 1", 300);
}

TEST(MultiHostTest, APlantOnAnotherHostRunsAsTheEnvironmentInside) {
  const std::string dir = FreshDir("multihost_plant");
  const std::string key = MakeKey(dir);
  const std::string flags = " --run.seed 4 --run.start_timeout_s 120";
  const auto single = RunCommand(LaunchLocal() + SmallRun(4, 400, 7814, 814) +
                                 flags + " --run.out " + dir + "/single");
  ASSERT_EQ(single.exit_code, 0) << single.output;

  TestHosts hosts(2, 14);
  ASSERT_TRUE(hosts.ok());
  const std::string url = std::string(kGroup) + "7815?ttl=1";
  Background plant(
      hosts.In(2, Bin("plant/hbf-plant") + " --env pendulum --key-file " + key +
                      " --lcm-url '" + url + "'"),
      dir + "/plant.txt");
  const auto multi = RunCommand(hosts.In(
      1, LaunchLocal() + SmallRun(4, 400, 7815, 815) + flags +
             " --run.env external --plant.name pendulum --ttl 1 --key-file " +
             key + " --run.out " + dir + "/multi"));
  ASSERT_EQ(multi.exit_code, 0) << multi.output;
  EXPECT_EQ(plant.Wait(30), 0) << plant.Output();
  EXPECT_TRUE(Contains(plant.Output(), "serving run 815")) << plant.Output();
  EXPECT_EQ(ReadText(dir + "/multi/status"), "completed\n");
  const std::string actions = ReadText(dir + "/single/actions.csv");
  EXPECT_GT(actions.size(), 400u * 4);
  EXPECT_EQ(ReadText(dir + "/multi/actions.csv"), actions);
  EXPECT_TRUE(Contains(ReadText(dir + "/multi/summary.txt"),
                       "states accepted, 0 refused"));
  EXPECT_TRUE(
      Contains(ReadText(dir + "/multi/summary.txt"), "0 unauthenticated"));
}

// Listens in hosts 1 and 2 while hbf-sim in host 1 announces a run (it
// waits 2 s for an arbiter that never comes, then fails).
void CountAnnouncements(const TestHosts& hosts, const std::string& url,
                        const std::string& dir, long* local, long* remote) {
  RunCommand("mkdir -p " + dir);
  const std::string probe =
      Bin("tests/reliability/hbf-test-lcm-probe") + " '" + url + "' 5 HBF_RUN";
  Background in_h1(hosts.In(1, probe), dir + "/h1.txt");
  Background in_h2(hosts.In(2, probe), dir + "/h2.txt");
  ASSERT_TRUE(WaitFor(
      [&] {
        return Contains(in_h1.Output(), "listening") &&
               Contains(in_h2.Output(), "listening");
      },
      10));
  const auto sim =
      RunCommand(hosts.In(1, Bin("sim/hbf-sim") +
                                 " --config configs/pendulum/pendulum.ini "
                                 "--run.members 1 --run.start_timeout_s 2 "
                                 "--run.progress false --lcm.insecure true "
                                 "--lcm.url '" +
                                 url + "' --run.out " + dir + "/run"));
  EXPECT_EQ(sim.exit_code, 1) << sim.output;
  EXPECT_TRUE(Contains(sim.output, "no arbiter joined")) << sim.output;
  ASSERT_EQ(in_h1.Wait(20), 0);
  ASSERT_EQ(in_h2.Wait(20), 0);
  *local = NumberAfter(in_h1.Output(), "received ");
  *remote = NumberAfter(in_h2.Output(), "received ");
}

TEST(MultiHostTest, ARealtimeRunAcrossHostsHearsTheRemoteMembersInTime) {
  const std::string dir = FreshDir("multihost_realtime");
  const std::string key = MakeKey(dir);
  TestHosts hosts(2, 13);
  ASSERT_TRUE(hosts.ok());
  const std::string url = std::string(kGroup) + "7817?ttl=1";
  Background h2(hosts.In(2,
                         "launch_scripts/run_members.sh --members 2-3 "
                         "--key-file " +
                             key + " --lcm-url '" + url +
                             "' --run-id 817 --out " + dir + "/h2"),
                dir + "/h2.txt");
  const auto run = RunCommand(
      hosts.In(1, LaunchLocal() + SmallRun(4, 1000, 7817, 817) +
                      " --run.mode realtime --run.time_scale 3"
                      " --run.start_timeout_s 120 --ttl 1 --key-file " +
                      key + " --members 0-1 --run.out " + dir + "/run"));
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 4) << run.output;
  EXPECT_EQ(h2.Wait(60), 0) << h2.Output();
  // The remote members answered in time, as the local ones did: hardly a
  // decided step without them.
  const auto arbiter = ReadCsv(dir + "/run/arbiter.csv");
  double remote_missing = 0, steps = 0;
  for (size_t r = 1; r < arbiter.size(); ++r) {
    if (arbiter[r][2] == "2" || arbiter[r][2] == "3") {
      remote_missing += std::stod(arbiter[r][7]);
      steps += std::stod(arbiter[r][3]);
    }
  }
  EXPECT_GT(steps, 2000);
  EXPECT_LT(remote_missing, 0.02 * steps) << ReadText(dir + "/run/arbiter.csv");
  EXPECT_GT(ReadCsv(dir + "/h2/learner_03.csv").size(), 5u);
  EXPECT_TRUE(Contains(ReadText(dir + "/run/summary.txt"), "real time: "));
  EXPECT_TRUE(Contains(ReadText(dir + "/h2/logs/learner_02.log"),
                       "[learner 2] real time: "))
      << h2.Output();
}

TEST(MultiHostTest, TtlZeroStaysOnTheHostTtlOneReachesTheOthers) {
  const std::string dir = FreshDir("ttl");
  TestHosts hosts(2, 12);
  ASSERT_TRUE(hosts.ok());
  long local = -1, remote = -1;
  // The default: ttl=0 (the launch scripts' default too).
  CountAnnouncements(hosts, std::string(kGroup) + "7813?ttl=0", dir + "/ttl0",
                     &local, &remote);
  EXPECT_GE(local, 2);   // the announcements were sent, and heard at home
  EXPECT_EQ(remote, 0);  // but not on the other host
  CountAnnouncements(hosts, std::string(kGroup) + "7814?ttl=1", dir + "/ttl1",
                     &local, &remote);
  EXPECT_GE(local, 2);
  EXPECT_GE(remote, 2);
  // Nothing crosses between ports: a probe on another port hears nothing.
  Background other(hosts.In(2, Bin("tests/reliability/hbf-test-lcm-probe") +
                                   " '" + kGroup + "7816?ttl=1' 4 '.*'"),
                   dir + "/other.txt");
  ASSERT_TRUE(
      WaitFor([&] { return Contains(other.Output(), "listening"); }, 10));
  RunCommand(hosts.In(1, Bin("sim/hbf-sim") +
                             " --config configs/pendulum/pendulum.ini "
                             "--run.members 1 --run.start_timeout_s 2 "
                             "--run.progress false --lcm.insecure true "
                             "--lcm.url '" +
                             kGroup + "7815?ttl=1' --run.out " + dir +
                             "/other_run"));
  ASSERT_EQ(other.Wait(20), 0);
  EXPECT_EQ(NumberAfter(other.Output(), "received "), 0);
}

}  // namespace
}  // namespace hbf
