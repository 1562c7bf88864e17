#include "monitor/monitor_state.h"

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "common/settings.h"
#include "run/run_config.h"

namespace hbf {
namespace {

constexpr int64_t kSecond = 1000000;
// ready_t.role of a learner's claim (run/member_claim.h).
constexpr int8_t kClaimRole = 3;

// The announcement hbf-sim would make for run `run_id` of `members`
// members and a budget of `steps` learning steps.
run_announce_t Announce(int64_t run_id, int members, int64_t steps,
                        int8_t phase = run_announce_t::RUNNING) {
  Settings settings = MakeRunSettings();
  settings.Set("run.members", std::to_string(members));
  settings.Set("run.steps", std::to_string(steps));
  settings.Set("run.run_id", std::to_string(run_id));
  settings.Set("run.out", "x");
  const RunConfig config = ResolveRunConfig(&settings);
  run_announce_t a{};
  a.run_id = run_id;
  a.phase = phase;
  a.env = "pendulum";
  a.num_members = config.num_members();
  a.observation_dim = 3;
  a.state_dim = 3;
  a.action_dim = 1;
  a.action_min = {-3};
  a.action_max = {3};
  a.strategy = config.strategy.name;
  a.config_text = settings.ToIni();
  return a;
}

final_action_t Action(int64_t run_id, int64_t step, bool test,
                      std::vector<int8_t> received, std::vector<double> ma,
                      std::vector<int32_t> active) {
  final_action_t a{};
  a.run_id = run_id;
  a.step = step;
  a.test = test;
  a.action_dim = 1;
  a.action = {0.5f};
  a.num_members = static_cast<int32_t>(received.size());
  a.received = std::move(received);
  a.moving_average = std::move(ma);
  a.num_active = static_cast<int32_t>(active.size());
  a.active = std::move(active);
  return a;
}

learner_status_t Status(int64_t run_id, int member, int64_t transitions,
                        int64_t updates, int64_t nonfinite = 0) {
  learner_status_t s{};
  s.run_id = run_id;
  s.member = member;
  s.state = learner_status_t::RUNNING;
  s.transitions = transitions;
  s.updates = updates;
  s.replay_size = transitions;
  s.nonfinite = nonfinite;
  return s;
}

const MemberRow& Row(const MonitorView& v, int member) {
  for (const MemberRow& r : v.members) {
    if (r.member == member) return r;
  }
  ADD_FAILURE() << "no row of member " << member;
  return v.members.front();
}

TEST(MonitorStateTest, WaitsUntilARunIsAnnouncedAndIgnoresItsMessagesBefore) {
  MonitorState state;
  state.OnAction(Action(7, 0, false, {1, 1}, {0, 0}, {0}), 0);
  const MonitorView v = state.View(kSecond);
  EXPECT_EQ(v.phase, MonitorView::Phase::kWaiting);
  EXPECT_EQ(v.ignored, 1);
  EXPECT_TRUE(v.members.empty());
}

TEST(MonitorStateTest, FollowsTheAnnouncedRunAndCountsSharesOfLearningSteps) {
  MonitorState state;
  state.OnAnnounce(Announce(7, 3, 1000), 0);
  MonitorView v = state.View(0);
  ASSERT_EQ(v.phase, MonitorView::Phase::kRunning);
  EXPECT_EQ(v.run_id, 7);
  EXPECT_EQ(v.env, "pendulum");
  EXPECT_EQ(v.num_members, 3);
  EXPECT_EQ(v.budget_steps, 1000);
  // Four learning steps: member 2 active in 3, member 0 in 1; a test step
  // (member 1 active) and a repeated decision do not count.
  state.OnAction(Action(7, 0, false, {1, 1, 1}, {0.1, 0.2, 0.3}, {2}), 1);
  state.OnAction(Action(7, 1, false, {1, 0, 1}, {0.1, 0.2, 0.4}, {2}), 2);
  state.OnAction(Action(7, 1, false, {1, 0, 1}, {0.1, 0.2, 0.4}, {2}), 3);
  state.OnAction(Action(7, 2, false, {1, 1, 2}, {0.5, 0.2, 0.4}, {0}), 4);
  state.OnAction(Action(7, 3, true, {1, 1, 1}, {0.5, 0.9, 0.4}, {1}), 5);
  state.OnAction(Action(7, 4, false, {1, 1, 1}, {0.1, -0.5, 0.4}, {2}), 6);
  v = state.View(7);
  EXPECT_EQ(v.last_step, 4);
  EXPECT_EQ(v.learning_steps, 4);
  ASSERT_EQ(v.members.size(), 3u);
  // Sorted by score, best first.
  EXPECT_EQ(v.members[0].member, 2);
  EXPECT_EQ(v.members[1].member, 0);
  EXPECT_EQ(v.members[2].member, 1);
  EXPECT_DOUBLE_EQ(*Row(v, 2).active_share, 0.75);
  EXPECT_DOUBLE_EQ(*Row(v, 0).active_share, 0.25);
  EXPECT_DOUBLE_EQ(*Row(v, 1).active_share, 0.0);
  EXPECT_TRUE(Row(v, 2).active_now);
  EXPECT_FALSE(Row(v, 1).active_now);
  EXPECT_EQ(Row(v, 1).missing, 1);  // the repeat is not counted twice
  EXPECT_EQ(Row(v, 2).invalid, 1);
  EXPECT_DOUBLE_EQ(*Row(v, 1).score, -0.5);
}

TEST(MonitorStateTest, AMemberWhoseHeartbeatStopsIsNotAlive) {
  MonitorState state;
  state.OnAnnounce(Announce(7, 2, 1000), 0);
  state.OnLearnerStatus(Status(7, 0, 100, 50), kSecond);
  state.OnLearnerStatus(Status(7, 1, 100, 50), kSecond);
  MonitorView v = state.View(kSecond + 500000);
  EXPECT_TRUE(Row(v, 0).alive);
  EXPECT_TRUE(Row(v, 1).alive);
  EXPECT_DOUBLE_EQ(*Row(v, 0).updates_per_step, 0.5);
  EXPECT_EQ(Row(v, 0).replay_size, 100);
  state.OnLearnerStatus(Status(7, 0, 110, 55), 2 * kSecond);
  v = state.View(2 * kSecond + 500000);
  EXPECT_TRUE(Row(v, 0).alive);
  EXPECT_FALSE(Row(v, 1).alive);
  EXPECT_TRUE(Row(v, 1).heard);
}

TEST(MonitorStateTest, SeesDivergenceWhenTrainingStopsAfterNonFiniteValues) {
  MonitorState state;
  state.OnAnnounce(Announce(7, 1, 1000), 0);
  state.OnLearnerStatus(Status(7, 0, 100, 50, 1), 1);
  state.OnLearnerStatus(Status(7, 0, 110, 60, 1), 2);  // still training
  EXPECT_FALSE(Row(state.View(3), 0).diverged);
  state.OnLearnerStatus(Status(7, 0, 120, 60, 1), 4);  // stopped
  EXPECT_TRUE(Row(state.View(5), 0).diverged);
  EXPECT_EQ(Row(state.View(5), 0).nonfinite, 1);
}

TEST(MonitorStateTest, RateEtaEpisodesAndTheEnd) {
  MonitorState state;
  state.OnAnnounce(Announce(7, 1, 1000), 0);
  for (int s = 0; s < 100; ++s) {
    state.OnAction(Action(7, s, false, {1}, {0}, {0}), s * 10000);  // 100/s
  }
  episode_result_t e{};
  e.run_id = 7;
  e.episode = 3;
  e.test = true;
  e.episode_return = -123.5;
  e.learning_steps = 100;
  state.OnEpisode(e, 990000);
  MonitorView v = state.View(kSecond);
  EXPECT_EQ(v.episodes, 4);
  EXPECT_DOUBLE_EQ(*v.last_test_return, -123.5);
  ASSERT_TRUE(v.steps_per_s.has_value());
  // 100 learning steps between the announcement (at 0 s, none done) and
  // the episode result (at 0.99 s).
  EXPECT_NEAR(*v.steps_per_s, 100 / 0.99, 1e-9);
  EXPECT_NEAR(*v.eta_s, 900 / (100 / 0.99), 1e-9);
  run_end_t end{};
  end.run_id = 8;  // another run's end changes nothing
  state.OnRunEnd(end, kSecond);
  EXPECT_FALSE(state.ended());
  end.run_id = 7;
  end.status = run_end_t::FAILED;
  end.reason = "arbiter lost";
  state.OnRunEnd(end, kSecond);
  EXPECT_TRUE(state.ended());
  EXPECT_EQ(state.View(kSecond).end_text, "failed: arbiter lost");
  // A reason that says the status already is shown alone.
  MonitorState other;
  other.OnAnnounce(Announce(9, 1, 1000), 0);
  end.run_id = 9;
  end.status = run_end_t::COMPLETED;
  end.reason = "completed, but member 0 was lost for 5 steps";
  other.OnRunEnd(end, 1);
  EXPECT_EQ(other.View(2).end_text, end.reason);
}

TEST(MonitorStateTest, JoinsTheNextRunAfterTheEndOnlyAndOnlyTheWantedOne) {
  MonitorState any;
  any.OnAnnounce(Announce(7, 2, 1000), 0);
  any.OnAnnounce(Announce(8, 3, 1000), 1);  // 7 still runs
  EXPECT_EQ(any.View(2).run_id, 7);
  run_end_t end{};
  end.run_id = 7;
  any.OnRunEnd(end, 3);
  any.OnAnnounce(Announce(8, 3, 1000), 4);
  EXPECT_EQ(any.View(5).run_id, 8);
  EXPECT_EQ(any.View(5).num_members, 3);

  MonitorState wanted(8);
  wanted.OnAnnounce(Announce(7, 2, 1000), 0);
  EXPECT_EQ(wanted.View(1).phase, MonitorView::Phase::kWaiting);
  wanted.OnAnnounce(Announce(8, 3, 1000), 2);
  EXPECT_EQ(wanted.View(3).run_id, 8);
}

TEST(MonitorStateTest, BadMessagesAreCountedNotFollowed) {
  MonitorState state;
  run_announce_t bad = Announce(7, 2, 1000);
  bad.config_text = "[nonsense]\nkey = 1\n";
  state.OnAnnounce(bad, 0);
  MonitorView v = state.View(1);
  EXPECT_EQ(v.phase, MonitorView::Phase::kWaiting);
  EXPECT_NE(v.problem.find("bad announcement"), std::string::npos);
  state.OnAnnounce(Announce(7, 2, 1000), 2);
  // Wrong widths and a member outside the run.
  state.OnAction(Action(7, 0, false, {1, 1, 1}, {0, 0, 0}, {0}), 3);
  state.OnLearnerStatus(Status(7, 5, 1, 1), 4);
  v = state.View(5);
  EXPECT_EQ(v.last_step, -1);
  EXPECT_EQ(v.ignored, 3);  // the announcement, the action, the status
  EXPECT_NE(v.problem.find("member 5"), std::string::npos);
}

ready_t Ready(int64_t run_id, int8_t role, int member, int32_t pid,
              const std::string& host = "h1") {
  ready_t r{};
  r.run_id = run_id;
  r.role = role;
  r.member = member;
  r.pid = pid;
  r.host = host;
  return r;
}

TEST(MonitorStateTest, CountsEachNewProcessOfAMemberAsARestart) {
  MonitorState state;
  state.OnAnnounce(Announce(7, 3, 1000), 0);
  state.OnReady(Ready(7, ready_t::ROLE_LEARNER, 1, 100), 1);
  state.OnReady(Ready(7, ready_t::ROLE_LEARNER, 1, 100), 2);  // repeated
  EXPECT_EQ(Row(state.View(3), 1).processes, 1);
  // Restarted by run_local.sh: a new pid for member 1.
  state.OnReady(Ready(7, ready_t::ROLE_LEARNER, 1, 200), 4);
  // The same pid on another host is another process.
  state.OnReady(Ready(7, ready_t::ROLE_LEARNER, 1, 200, "h2"), 5);
  // A refused duplicate only claims; the arbiter and other runs do not
  // count.
  state.OnReady(Ready(7, kClaimRole, 1, 300), 6);
  state.OnReady(Ready(7, ready_t::ROLE_ARBITER, -1, 400), 7);
  state.OnReady(Ready(8, ready_t::ROLE_LEARNER, 1, 500), 8);
  const MonitorView v = state.View(9);
  EXPECT_EQ(Row(v, 1).processes, 3);
  EXPECT_EQ(Row(v, 0).processes, 0);
  // A ready of a member outside the run is ignored and named.
  state.OnReady(Ready(7, ready_t::ROLE_LEARNER, 5, 600), 10);
  EXPECT_NE(state.View(11).problem.find("member 5"), std::string::npos);
}

TEST(MonitorStateTest, SaysWhenTheSimStopsTheRunAtTheEpisodesEnd) {
  MonitorState state;
  state.OnAnnounce(Announce(7, 2, 1000), 0);
  EXPECT_FALSE(state.View(1).stopping);
  state.OnAnnounce(Announce(7, 2, 1000, run_announce_t::STOPPING), 2);
  const MonitorView v = state.View(3);
  EXPECT_EQ(v.phase, MonitorView::Phase::kRunning);
  EXPECT_TRUE(v.stopping);
}

}  // namespace
}  // namespace hbf
