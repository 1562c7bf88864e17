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
  report.OnTick(0, 0, false, 40, 900, ActionSource::kFinal);
  report.OnTick(1, 0, false, 60, -1, ActionSource::kHeld);
  report.OnTick(2, 0, false, 50, 1100, ActionSource::kFinal);
  // Ticks are written when the episode ends, not before.
  EXPECT_EQ(Read(dir + "/ticks.csv"),
            "step,episode,test,tick_late_us,latency_us,source\n");
  report.OnLateActions(1);
  std::vector<MemberTiming> members(2);
  members[0] = {3, 90, 100};
  members[1] = {0, 100, 100};
  report.EndEpisode(0, false, members, 0);
  EXPECT_EQ(Read(dir + "/ticks.csv"),
            "step,episode,test,tick_late_us,latency_us,source\n"
            "0,0,0,40,900,final\n"
            "1,0,0,60,-1,held\n"
            "2,0,0,50,1100,final\n");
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
  report.OnTick(0, 0, false, 10, 500, ActionSource::kFinal);
  members[0] = {2, 10, 10};
  report.OnLateActions(2);
  report.EndEpisode(0, false, members, 0);
  report.OnTick(1, 1, true, 20, 700, ActionSource::kFinal);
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

}  // namespace
}  // namespace hbf
