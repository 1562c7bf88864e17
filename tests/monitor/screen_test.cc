#include "monitor/screen.h"

#include <string>

#include <gtest/gtest.h>

namespace hbf {
namespace {

bool Has(const std::vector<std::string>& lines, const std::string& part) {
  for (const std::string& l : lines) {
    if (l.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST(ScreenTest, SaysItIsWaitingWithoutARun) {
  ScreenContext context;
  context.url = "udpm://239.255.76.67:7667?ttl=0";
  const auto lines = DrawScreen(MonitorView{}, context);
  EXPECT_TRUE(Has(lines, "waiting for a run on " + context.url));
  EXPECT_TRUE(Has(lines, "q or Ctrl-C quits"));
}

TEST(ScreenTest, ShowsTheRunAndOneLinePerMemberInTheViewsOrder) {
  MonitorView v;
  v.phase = MonitorView::Phase::kRunning;
  v.run_id = 42;
  v.env = "pendulum";
  v.strategy = "DC-ED-DC";
  v.num_members = 2;
  v.budget_steps = 1000;
  v.learning_steps = 250;
  v.steps_per_s = 50.0;
  v.eta_s = 15.0;
  v.episodes = 3;
  v.last_test_return = -812.25;
  MemberRow a;
  a.member = 1;
  a.heard = a.alive = true;
  a.state = 2;
  a.score = 0.5;
  a.active_share = 0.625;
  a.active_now = true;
  a.latency_us = 812.0;
  MemberRow b;
  b.member = 0;
  b.heard = true;
  b.state = 2;
  b.missing = 17;
  b.processes = 3;  // restarted twice
  v.members = {a, b};
  ScreenContext context;
  context.width = 200;
  const auto lines = DrawScreen(v, context);
  EXPECT_TRUE(Has(lines, "run 42 | pendulum | DC-ED-DC | 2 members"));
  EXPECT_TRUE(Has(lines, "steps 250/1000 (25%)"));
  EXPECT_TRUE(Has(lines, "50.0 steps/s"));
  EXPECT_TRUE(Has(lines, "episode 3"));
  EXPECT_TRUE(Has(lines, "last test -812.2"));
  EXPECT_TRUE(Has(lines, "ETA 15s"));
  // Member 1's line comes before member 0's; 0 is lost.
  size_t first = 0, second = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("     1 ", 0) == 0) first = i;
    if (lines[i].rfind("     0 ", 0) == 0) second = i;
  }
  ASSERT_GT(first, 0u);
  EXPECT_GT(second, first);
  EXPECT_NE(lines[first].find("62.5%"), std::string::npos) << lines[first];
  EXPECT_NE(lines[first].find("812"), std::string::npos) << lines[first];
  EXPECT_NE(lines[second].find("NO LOST"), std::string::npos) << lines[second];
  EXPECT_NE(lines[second].find(" 17 "), std::string::npos) << lines[second];
  // Restarts: member 0 was restarted twice, member 1 never.
  EXPECT_TRUE(Has(lines, "late restarts"));
  EXPECT_NE(lines[second].find("      0        2"), std::string::npos)
      << lines[second];
  EXPECT_NE(lines[first].find("      0        -"), std::string::npos)
      << lines[first];
}

TEST(ScreenTest, SaysWhenTheRunStopsAtTheEpisodesEnd) {
  MonitorView v;
  v.phase = MonitorView::Phase::kRunning;
  v.stopping = true;
  ScreenContext context;
  context.width = 200;
  EXPECT_TRUE(Has(DrawScreen(v, context),
                  "STOPPING at the episode's end (a whole-run set, then the "
                  "run ends)"));
}

TEST(ScreenTest, SaysWhenTheRunEndedAndCutsLinesToTheWidth) {
  MonitorView v;
  v.phase = MonitorView::Phase::kEnded;
  v.end_text = "completed";
  v.num_members = 1;
  ScreenContext context;
  context.width = 30;
  const auto lines = DrawScreen(v, context);
  EXPECT_TRUE(Has(lines, "RUN ENDED: completed"));
  for (const std::string& l : lines) EXPECT_LE(l.size(), 30u) << l;
}

TEST(ScreenTest, FormatsDurations) {
  EXPECT_EQ(FormatDuration(12.4), "12s");
  EXPECT_EQ(FormatDuration(247), "4m07s");
  EXPECT_EQ(FormatDuration(3720), "1h02m");
  EXPECT_EQ(FormatDuration(-5), "0s");
}

}  // namespace
}  // namespace hbf
