#include "run/realtime_report.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace hbf {
namespace {

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Folder(const std::string& name) {
  const std::string dir = std::string(HBF_BINARY_DIR) + "/tmp_" + name;
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  return dir;
}

TEST(OwedUpdatesTest, TheConfiguredRatioAfterTheWarmUp) {
  // 1000 transitions of warm-up: the 1000th is the first one counted.
  EXPECT_EQ(OwedUpdates(999, 1000, 64, 64), 0);
  EXPECT_EQ(OwedUpdates(1000, 1000, 64, 64), 1);
  EXPECT_EQ(OwedUpdates(1099, 1000, 64, 64), 100);
  // replay_steps / batch_size = 0.5 update per transition, rounded up.
  EXPECT_EQ(OwedUpdates(1002, 1000, 32, 64), 2);
  EXPECT_DOUBLE_EQ(AchievedUpdateShare(50, 100), 0.5);
  EXPECT_DOUBLE_EQ(AchievedUpdateShare(0, 0), 1.0);
}

TEST(RealtimeReportTest, WritesTicksAndEpisodesWithWholeRows) {
  const std::string dir = Folder("realtime_report");
  RealtimeReport report(dir, 2);
  report.OnTick({0, 0, false, 40, 900, ActionSource::kFinal, 1000040});
  report.OnTick({1, 0, false, 60, -1, ActionSource::kHeld, 1030060});
  report.OnTick({2, 0, false, 50, 1100, ActionSource::kFinal, 1060050});
  // Ticks are written when the episode ends, not before.
  EXPECT_EQ(Read(dir + "/ticks.csv"),
            "step,episode,test,tick_late_us,latency_us,source,published_us,"
            "monitor_ran,wakeup_lead_us\n");
  report.OnLateActions(1);
  std::vector<MemberTiming> members(2);
  members[0] = {3, 90, 100};
  members[1] = {0, 100, 100};
  report.EndEpisode(0, false, members, 0);
  EXPECT_EQ(Read(dir + "/ticks.csv"),
            "step,episode,test,tick_late_us,latency_us,source,published_us,"
            "monitor_ran,wakeup_lead_us\n"
            "0,0,0,40,900,final,1000040,0,-1\n"
            "1,0,0,60,-1,held,1030060,0,-1\n"
            "2,0,0,50,1100,final,1060050,0,-1\n");
  const std::string episodes = Read(dir + "/realtime.csv");
  EXPECT_NE(episodes.find("\n0,0,3,50,60,60,900,1100,1100,1,1,0,3,0.9,0.95\n"),
            std::string::npos)
      << episodes;
  EXPECT_EQ(report.missed(), 1);
  EXPECT_EQ(report.ticks(), 3);
  const std::string summary = report.Summary(members, 0, 1);
  EXPECT_NE(summary.find("3 ticks, 1 missed deadlines (33.333%)"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("late proposals per member: 3 0"), std::string::npos);
  EXPECT_NE(summary.find("updates per member: 90% 100%"), std::string::npos);
  EXPECT_NE(summary.find("could not keep up with training"), std::string::npos);
}

TEST(RealtimeReportTest, SecondEpisodeCountsOnlyItsOwn) {
  const std::string dir = Folder("realtime_report2");
  RealtimeReport report(dir, 1);
  std::vector<MemberTiming> members(1);
  report.OnTick({0, 0, false, 10, 500, ActionSource::kFinal, 10});
  members[0] = {2, 10, 10};
  report.OnLateActions(2);
  report.EndEpisode(0, false, members, 0);
  report.OnTick({1, 1, true, 20, 700, ActionSource::kFinal, 30020});
  members[0] = {2, 30, 20};  // 20 updates for 10 owed: the trainer caught up
  report.OnLateActions(2);
  report.EndEpisode(1, true, members, 5);
  const std::string episodes = Read(dir + "/realtime.csv");
  EXPECT_NE(episodes.find("\n1,1,1,20,20,20,700,700,700,0,0,5,0,2,2\n"),
            std::string::npos)
      << episodes;
  EXPECT_EQ(report.Summary(members, 5, 2).find("could not keep up"),
            std::string::npos);
}

// The ticks right after the machine's memory monitor ran are counted and
// summarized apart from the others, and marked in ticks.csv with the lead of
// the wake-up before them (monitor_wakeup.h); without any there is no such
// line.
TEST(RealtimeReportTest, SplitsTheLatencyByTheMachinesMemoryMonitor) {
  const std::string dir = Folder("realtime_report_monitor");
  RealtimeReport report(dir, 1);
  for (int i = 0; i < 20; ++i) {
    const bool after = i % 10 == 3;  // ticks 3 and 13
    report.OnTick({i, 0, false, 10, after ? 2500 + i : 800 + i,
                   ActionSource::kFinal, 30000 * i, after,
                   i == 13 ? 12000 : -1});
  }
  report.OnTick({20, 0, false, 10, -1, ActionSource::kHeld, 600000, true});
  std::vector<MemberTiming> members(1);
  members[0] = {0, 10, 10};
  report.EndEpisode(0, false, members, 0);
  const std::string summary = report.Summary(members, 0, 0);
  EXPECT_NE(summary.find("[sim] the 3 ticks right after the machine's memory "
                         "monitor ran: p50 2503 us, p99 2513 us, max 2513 "
                         "us; the other ticks: p50 809 us, p99 819 us, max "
                         "819 us\n"),
            std::string::npos)
      << summary;
  const std::string ticks = Read(dir + "/ticks.csv");
  EXPECT_NE(ticks.find("\n3,0,0,10,2503,final,90000,1,-1\n"),
            std::string::npos);
  EXPECT_NE(ticks.find("\n13,0,0,10,2513,final,390000,1,12000\n"),
            std::string::npos);
  EXPECT_NE(ticks.find("\n4,0,0,10,804,final,120000,0,-1\n"),
            std::string::npos);
  EXPECT_NE(ticks.find("\n20,0,0,10,-1,held,600000,1,-1\n"), std::string::npos);

  RealtimeReport without(Folder("realtime_report_no_monitor"), 1);
  without.OnTick({0, 0, false, 10, 800, ActionSource::kFinal, 0});
  EXPECT_EQ(without.Summary(members, 0, 0).find("memory monitor"),
            std::string::npos);
}

}  // namespace
}  // namespace hbf
