// A learner killed in the middle of a run: the run goes on without it, the
// arbiter and the results say so, and the learner restarted with --resume
// (from the checkpoint it wrote on request) joins the running run again.
#include <signal.h>

#include <string>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

TEST(LearnerFaultTest, KilledLearnerIsMissingThenResumesAndCountsAgain) {
  const std::string dir = FreshDir("learnerfault");
  const std::string run = dir + "/run";
  const std::string url = "udpm://239.255.76.67:7821?ttl=0";
  // 225 episodes of 100 steps: 150 learning (15000 steps), 75 test. The
  // restarted learner needs about 2.5 s to be back (the run's announcement
  // comes once a second, the member claim listens for 1 s), so the run
  // must go on well after that at its fastest: 15 s at 1000 steps/s. With
  // 6000 steps the run ended first in 4 runs of 5 on a fast machine.
  constexpr int kEpisodes = 225;
  Background script(
      LaunchLocal() + SmallRun(4, 15000, 7821, 821) +
          " --no-restart --run.checkpoint_every_episodes 0 --run.out " + run,
      dir + "/script.txt");
  const auto episodes_done = [&] {
    return static_cast<int>(ReadCsv(run + "/episodes.csv").size()) - 1;
  };
  ASSERT_TRUE(WaitFor([&] { return episodes_done() >= 2; }, 90))
      << script.Output();

  // A checkpoint on request, then SIGKILL: no final checkpoint is written
  // (and, without whole-run sets, the requested one is its newest).
  const auto request =
      RunCommand(Bin("common/hbf-checkpoint") + " --lcm-url '" + url +
                 "' --run-id 821 --member 2 --tag mid");
  ASSERT_EQ(request.exit_code, 0) << request.output;
  const std::string mid = run + "/checkpoints/member_02.mid.ckpt";
  ASSERT_TRUE(WaitFor([&] { return !ReadText(mid).empty(); }, 20));
  const auto pids = FindProcesses({"hbf-learner", "--member 2", "7821"});
  ASSERT_EQ(pids.size(), 1u);
  ASSERT_EQ(kill(pids[0], SIGKILL), 0);
  const int killed_at = episodes_done();

  // The run goes on without member 2 for two episodes or more.
  ASSERT_TRUE(WaitFor([&] { return episodes_done() >= killed_at + 3; }, 90))
      << script.Output();
  EXPECT_TRUE(Contains(script.Output(), "learner 2 exited with code 137"))
      << script.Output();
  Background again(Bin("learner/hbf-learner") + " --member 2 --lcm-url '" +
                       url + "' --run-id 821 --out " + run + " --resume",
                   dir + "/learner_02_again.txt");
  ASSERT_EQ(script.Wait(180), 4) << script.Output();
  EXPECT_TRUE(
      Contains(script.Output(), "the run completed without member(s) 2"));
  EXPECT_EQ(again.Wait(30), 0) << again.Output();
  EXPECT_TRUE(Contains(again.Output(), "from its last checkpoint " + mid))
      << again.Output();

  // The status names the member the run went on without for a while.
  const std::string status = ReadText(run + "/status");
  EXPECT_EQ(status.rfind("completed, but member 2 was lost for ", 0), 0u)
      << status;
  EXPECT_TRUE(Contains(status, " steps, back)")) << status;
  // The sim's summary counts the member-steps missing.
  const std::string summary = ReadText(run + "/summary.txt");
  EXPECT_GT(NumberAfter(summary, "member-steps missing "), 0) << summary;
  // arbiter.csv: member 2 missing after the kill, counted again at the end;
  // the other members never missing.
  const auto rows = ReadCsv(run + "/arbiter.csv");
  ASSERT_EQ(rows.size(), 1u + kEpisodes * 4);
  std::vector<double> missing2;
  for (size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), rows[0].size());
    const double missing = std::stod(rows[r][7]);
    if (rows[r][2] == "2") {
      missing2.push_back(missing);
    } else {
      EXPECT_EQ(missing, 0) << "row " << r;
    }
  }
  ASSERT_EQ(missing2.size(), static_cast<size_t>(kEpisodes));
  double during = 0;
  for (int e = killed_at - 1; e <= killed_at + 1; ++e) {
    during += missing2[static_cast<size_t>(e)];
  }
  EXPECT_GT(during, 0);
  for (int e = kEpisodes - 5; e < kEpisodes; ++e) {
    EXPECT_EQ(missing2[static_cast<size_t>(e)], 0) << "episode " << e;
  }
  // learner_02.csv kept the rows of before the kill and has rows after.
  const auto learner = ReadCsv(run + "/learner_02.csv");
  ExpectWellFormedCsv(run + "/learner_02.csv");
  const auto episodes = Column(learner, "episode");
  ASSERT_GE(episodes.size(), 4u);
  EXPECT_EQ(episodes.front(), 0);
  EXPECT_EQ(episodes.back(), kEpisodes - 1);
  EXPECT_FALSE(ReadText(run + "/checkpoints/member_02.ckpt").empty());
}

// Self-healing (docs/resume.md): run_local.sh restarts a learner that
// dies, from its part of the newest whole-run checkpoint set, and says so.
TEST(LearnerFaultTest, AKilledLearnerIsRestartedFromTheNewestSetTwice) {
  const std::string dir = FreshDir("learnerrestart");
  const std::string run = dir + "/run";
  // hbf-top follows the run on a pipe: it shows the restarts too.
  Background top(Bin("monitor/hbf-top") +
                     " --lcm-url 'udpm://239.255.76.67:7822?ttl=0' "
                     "--run-id 822 --interval 0.5",
                 dir + "/top.txt");
  Background script(LaunchLocal() + SmallRun(4, 20000, 7822, 822) +
                        " --run.checkpoint_every_episodes 2 --run.out " + run,
                    dir + "/script.txt");
  const auto episodes_done = [&] {
    return static_cast<int>(ReadCsv(run + "/episodes.csv").size()) - 1;
  };
  const std::string log = run + "/logs/learner_02.log";
  for (int kill_number = 1; kill_number <= 2; ++kill_number) {
    SCOPED_TRACE("kill " + std::to_string(kill_number));
    // Running, past a set (the first time), or back after its restart.
    ASSERT_TRUE(WaitFor(
        [&] {
          const auto pids =
              FindProcesses({"hbf-learner", "--member 2", "7822"});
          const std::string text = ReadText(log);
          size_t joined = 0;
          for (size_t at = 0;
               (at = text.find("] joined run", at)) != std::string::npos;
               ++at) {
            ++joined;
          }
          return episodes_done() >= 4 && pids.size() == 1 &&
                 joined == static_cast<size_t>(kill_number) &&
                 Contains(ReadText(run + "/logs/sim.log"),
                          "checkpoint set 2 written");
        },
        90))
        << script.Output();
    const auto pids = FindProcesses({"hbf-learner", "--member 2", "7822"});
    ASSERT_EQ(pids.size(), 1u);
    ASSERT_EQ(kill(pids[0], SIGKILL), 0);
    ASSERT_TRUE(WaitFor(
        [&] {
          return Contains(script.Output(),
                          "restart " + std::to_string(kill_number) + " of 3");
        },
        10))
        << script.Output();
  }
  // Lost for a while, back, the run completes: exit 4 as for any member the
  // run went on without for a while, never "completed without member 2".
  EXPECT_EQ(script.Wait(240), 4) << script.Output();
  const std::string output = script.Output();
  EXPECT_TRUE(Contains(output,
                       "learner 2 was killed by signal 9; restarting it in 1 "
                       "s from its newest checkpoint (restart 1 of 3)"))
      << output;
  EXPECT_TRUE(Contains(output, "in 2 s from its newest checkpoint (restart 2"))
      << output;
  EXPECT_FALSE(Contains(output, "completed without member(s)")) << output;
  const std::string summary = ReadText(run + "/summary.txt");
  EXPECT_TRUE(Contains(summary,
                       "learner 2 was restarted 2 times (was killed by signal "
                       "9; was killed by signal 9)"))
      << summary;
  EXPECT_EQ(
      ReadText(run + "/status").rfind("completed, but member 2 was lost", 0),
      0u)
      << ReadText(run + "/status");
  // It came back from its part of a set both times (a set written while it
  // was down has none; the set before is kept for it), its memory from the
  // run's record.
  const std::string text = ReadText(log);
  const std::string from =
      "from its last checkpoint " + run + "/resume/member_02.set_";
  const size_t first = text.find(from);
  ASSERT_NE(first, std::string::npos) << text;
  EXPECT_NE(text.find(from, first + 1), std::string::npos) << text;
  // Its rows: every episode once it was back, to the last one.
  const auto episodes = Column(ReadCsv(run + "/learner_02.csv"), "episode");
  ASSERT_FALSE(episodes.empty());
  EXPECT_EQ(episodes.back(), episodes_done() - 1);
  // hbf-top's last frame: member 2 restarted twice, the others never.
  kill(-top.pid(), SIGINT);
  EXPECT_EQ(top.Wait(10), 0) << top.Output();
  const std::string frames = top.Output();
  const size_t header = frames.rfind("late restarts");
  ASSERT_NE(header, std::string::npos) << frames;
  const size_t header_start = frames.rfind('\n', header) + 1;
  const size_t column_end = header + std::string("late restarts").size() -
                            header_start;  // the column's last character
  for (int m = 0; m < 4; ++m) {
    const std::string start = "\n     " + std::to_string(m) + " ";
    const size_t at = frames.find(start, header);
    ASSERT_NE(at, std::string::npos) << frames.substr(header);
    const std::string line =
        frames.substr(at + 1, frames.find('\n', at + 1) - at - 1);
    ASSERT_GE(line.size(), column_end) << line;
    EXPECT_EQ(line.substr(column_end - 9, 9),
              m == 2 ? "        2" : "        -")
        << line;
  }
}

}  // namespace
}  // namespace hbf
