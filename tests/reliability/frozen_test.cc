// Processes frozen with SIGSTOP and resumed with SIGCONT (a debugger, a
// suspended laptop, a starved machine): the arbiter does not count members
// that were alive all along as missing because it was itself frozen, and a
// learner that fell behind catches up at once, dropping the stale steps
// instead of grinding through them.
#include <signal.h>
#include <unistd.h>

#include <string>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

TEST(FrozenTest, AFrozenArbiterCountsNoLiveMemberMissing) {
  const std::string dir = FreshDir("frozen_arbiter");
  const std::string run = dir + "/run";
  // 12000 steps: the run must outlast the four freezes (7.2 s) with
  // direct receive too, where 8000 steps ran in about 3 s of their own; with
  // 2500 the run ended before the last freeze.
  Background script(
      LaunchLocal() + SmallRun(4, 12000, 7881, 7881) + " --run.out " + run,
      dir + "/script.txt");
  ASSERT_TRUE(
      WaitFor([&] { return ReadCsv(run + "/episodes.csv").size() >= 3; }, 90))
      << script.Output();
  const auto pids = FindProcesses({"hbf-arbiter", "7881"});
  ASSERT_EQ(pids.size(), 1u);
  // Several freezes, each longer than the heartbeat timeout (1 s): when one
  // ends, the members' heartbeats are still unread in the socket.
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(kill(pids[0], SIGSTOP), 0);
    usleep(1'500'000);
    ASSERT_EQ(kill(pids[0], SIGCONT), 0);
    usleep(300'000);
  }
  const int code = script.Wait(180);
  ASSERT_EQ(code, 0) << script.Output();
  EXPECT_EQ(SummaryValue(run + "/arbiter_summary.txt", "member_steps_missing"),
            0)
      << ReadText(run + "/arbiter_summary.txt");
  EXPECT_GE(SummaryValue(run + "/arbiter_summary.txt", "stalls"), 4);
}

TEST(FrozenTest, AWholeRunFrozenTogetherGoesOnWhereItStopped) {
  // A suspended machine, or a debugger stopping the whole group: every
  // process is stopped for longer than run.peer_timeout_s (5 s), the sim
  // in the middle of waiting for an action. On resume each one's own gap
  // is no one else's silence: the run goes on and completes.
  const std::string dir = FreshDir("frozen_all");
  const std::string run = dir + "/run";
  Background script(
      LaunchLocal() + SmallRun(2, 2500, 7883, 7883) + " --run.out " + run,
      dir + "/script.txt");
  ASSERT_TRUE(
      WaitFor([&] { return ReadCsv(run + "/episodes.csv").size() >= 3; }, 90))
      << script.Output();
  std::vector<pid_t> pids;
  for (const char* name : {"hbf-sim", "hbf-arbiter", "hbf-learner"}) {
    for (const pid_t pid : FindProcesses({name, "7883"})) pids.push_back(pid);
  }
  ASSERT_EQ(pids.size(), 4u);
  for (const pid_t pid : pids) ASSERT_EQ(kill(pid, SIGSTOP), 0);
  sleep(7);
  for (const pid_t pid : pids) ASSERT_EQ(kill(pid, SIGCONT), 0);
  const int code = script.Wait(180);
  ASSERT_EQ(code, 0) << script.Output() << ReadText(run + "/logs/sim.log");
  EXPECT_EQ(ReadText(run + "/status"), "completed\n");
}

TEST(FrozenTest, AFrozenLearnerCatchesUpAtOnce) {
  const std::string dir = FreshDir("frozen_learner");
  const std::string run = dir + "/run";
  // Wider members than SmallRun's, so that training on a backlog would
  // take long: 4 updates of a 256-256 member per step.
  Background script(LaunchLocal() + SmallRun(4, 100000, 7882, 7882) +
                        " --member.1.layer1 256 --member.1.layer2 256"
                        " --run.out " +
                        run,
                    dir + "/script.txt");
  ASSERT_TRUE(
      WaitFor([&] { return ReadCsv(run + "/episodes.csv").size() >= 4; }, 90))
      << script.Output();
  const auto pids = FindProcesses({"hbf-learner", "--member 1", "7882"});
  ASSERT_EQ(pids.size(), 1u);
  ASSERT_EQ(kill(pids[0], SIGSTOP), 0);
  sleep(5);
  ASSERT_EQ(kill(pids[0], SIGCONT), 0);
  const double resumed = NowSeconds();
  // Caught up: within a few seconds it answers every step of an episode
  // again (arbiter.csv: member 1 missing no step of an episode that ended
  // after the resume). Its own rows cannot tell: datagrams that overflowed
  // its socket while it was stopped are lost, episode ends among them.
  const size_t rows_at_resume = ReadCsv(run + "/arbiter.csv").size();
  const bool caught_up = WaitFor(
      [&] {
        const auto rows = ReadCsv(run + "/arbiter.csv");
        for (size_t r = rows_at_resume; r < rows.size(); ++r) {
          if (rows[r].size() == rows[0].size() && rows[r][2] == "1" &&
              rows[r][7] == "0") {
            return true;
          }
        }
        return false;
      },
      20);
  const double took = NowSeconds() - resumed;
  ASSERT_EQ(kill(-script.pid(), SIGINT), 0);
  script.Wait(60);
  ASSERT_TRUE(caught_up) << script.Output();
  EXPECT_LT(took, 5.0);
  const std::string log = ReadText(run + "/logs/learner_01.log");
  const long backlog = NumberAfter(log, "repeated, ");
  EXPECT_GT(backlog, 500) << log;  // steps of the 5 s it was stopped
  // It did not train on the backlog: it did about 4 updates per backlog
  // step fewer than a member that ran all along.
  auto total_updates = [&](const std::string& file) {
    double sum = 0;
    for (double u : Column(ReadCsv(run + file), "updates")) sum += u;
    return sum;
  };
  const double others = total_updates("/learner_00.csv");
  const double frozen = total_updates("/learner_01.csv");
  EXPECT_LT(frozen, others - 2.0 * backlog) << others << " vs " << frozen;
  EXPECT_EQ(ReadText(run + "/status").rfind("stopped: ", 0), 0u);
}

}  // namespace
}  // namespace hbf
