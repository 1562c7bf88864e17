#include "run/plant_session.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace hbf {
namespace {

constexpr int64_t kRun = 42;
constexpr int64_t kSecond = 1'000'000;

plant_spec_t PendulumSpec() {
  plant_spec_t spec{};
  spec.run_id = 0;
  spec.protocol_version = kPlantProtocolVersion;
  spec.name = "pendulum_test";
  spec.control_step_s = 0.03;
  spec.max_episode_steps = 100;
  spec.action_dim = 1;
  spec.action_min = {-3};
  spec.action_max = {3};
  spec.state_dim = 2;
  spec.encoding = plant_spec_t::ENCODE_RAW;
  spec.observation_dim = 2;
  spec.observation_min = {0, -12 * M_PI};
  spec.observation_max = {2 * M_PI, 12 * M_PI};
  spec.sin_cos = {true, false};
  return spec;
}

PlantSession::Options Options(bool realtime) {
  PlantSession::Options o;
  o.run_id = kRun;
  o.realtime = realtime;
  o.tick_period_us = 30'000;
  o.resend_us = 100'000;
  o.timeout_us = 3 * kSecond;
  o.seed = 7;
  return o;
}

// The state a well-behaved plant sends for `command` at `episode_step`.
plant_state_t StateFor(const plant_command_t& command, int64_t seq,
                       int episode_step) {
  plant_state_t s{};
  s.run_id = kRun;
  s.seq = seq;
  s.command_seq = command.seq;
  s.plant = "pendulum_test";
  s.episode = command.episode;
  s.episode_step = episode_step;
  s.has_transition = episode_step > 0;
  s.reward = episode_step > 0 ? -1.5 : 0;
  s.action_dim = 1;
  s.applied_action = {command.kind == plant_command_t::ACT ? command.action[0]
                                                           : 0.0};
  s.observation_dim = 2;
  s.observation = {1.0, 0.5};
  s.state_dim = 2;
  s.state = {0.1, 0.5};
  return s;
}

class PlantSessionTest : public ::testing::Test {
 protected:
  void Join(PlantSession* session) {
    std::string why;
    ASSERT_EQ(session->OnSpec(PendulumSpec(), now_, &why),
              PlantSession::SpecVerdict::kJoined)
        << why;
  }
  PlantSession::StateVerdict Send(PlantSession* session,
                                  const plant_state_t& s) {
    std::string why;
    return session->OnState(s, now_, &why);
  }
  int64_t now_ = 1000 * kSecond;
};

TEST(CheckPlantSpecTest, AcceptsAValidSpecAndNamesWhatIsWrong) {
  EXPECT_EQ(CheckPlantSpec(PendulumSpec()), "");
  plant_spec_t s = PendulumSpec();
  s.protocol_version = 2;
  EXPECT_NE(CheckPlantSpec(s).find("protocol_version"), std::string::npos);
  s = PendulumSpec();
  s.name = "bad name";
  EXPECT_NE(CheckPlantSpec(s).find("name"), std::string::npos);
  s = PendulumSpec();
  s.control_step_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(CheckPlantSpec(s).find("control_step_s"), std::string::npos);
  s = PendulumSpec();
  s.action_min = {3};
  EXPECT_NE(CheckPlantSpec(s).find("action bounds"), std::string::npos);
  s = PendulumSpec();
  s.observation_max = {0, 1};
  EXPECT_NE(CheckPlantSpec(s).find("observation bounds"), std::string::npos);
  s = PendulumSpec();
  s.encoding = 5;
  EXPECT_NE(CheckPlantSpec(s).find("encoding"), std::string::npos);
  s = PendulumSpec();
  s.max_episode_steps = 0;
  EXPECT_NE(CheckPlantSpec(s).find("max_episode_steps"), std::string::npos);
  // Already encoded observations need no bounds.
  s = PendulumSpec();
  s.encoding = plant_spec_t::ALREADY_ENCODED;
  s.observation_max = {0, 0};
  EXPECT_EQ(CheckPlantSpec(s), "");
}

TEST_F(PlantSessionTest, JoinsTheWantedPlantOnlyAndRefusesAChangedSpec) {
  PlantSession::Options o = Options(false);
  o.plant_name = "pendulum_test";
  PlantSession session(o);
  std::string why;
  plant_spec_t other = PendulumSpec();
  other.name = "cart_pole";
  EXPECT_EQ(session.OnSpec(other, now_, &why),
            PlantSession::SpecVerdict::kIgnored);
  plant_spec_t busy = PendulumSpec();
  busy.run_id = kRun + 1;  // serves another run
  EXPECT_EQ(session.OnSpec(busy, now_, &why),
            PlantSession::SpecVerdict::kIgnored);
  plant_spec_t broken = PendulumSpec();
  broken.action_dim = 0;
  broken.action_min.clear();
  broken.action_max.clear();
  EXPECT_EQ(session.OnSpec(broken, now_, &why),
            PlantSession::SpecVerdict::kRejected);
  EXPECT_NE(why.find("action_dim"), std::string::npos) << why;
  EXPECT_FALSE(session.joined());
  Join(&session);
  plant_spec_t again = PendulumSpec();
  again.seq = 5;
  again.run_id = kRun;
  EXPECT_EQ(session.OnSpec(again, now_, &why),
            PlantSession::SpecVerdict::kHeartbeat);
  again.action_max = {4};
  EXPECT_EQ(session.OnSpec(again, now_, &why),
            PlantSession::SpecVerdict::kRejected);
  EXPECT_NE(why.find("changed"), std::string::npos) << why;
  EXPECT_EQ(session.spec().action_max[0], 3);
}

TEST_F(PlantSessionTest, LockstepAcceptsTheAnswersAndRefusesTheRest) {
  PlantSession session(Options(false));
  Join(&session);
  const plant_command_t reset = session.Reset(false, 0, now_);
  EXPECT_EQ(reset.kind, plant_command_t::RESET);
  EXPECT_EQ(reset.seed, 7);
  EXPECT_EQ(reset.run_id, kRun);
  EXPECT_EQ(session.Poll(now_), PlantSession::Wait::kWaiting);
  EXPECT_EQ(Send(&session, StateFor(reset, 10, 0)),
            PlantSession::StateVerdict::kAccepted);
  EXPECT_EQ(session.Poll(now_), PlantSession::Wait::kArrived);

  const plant_command_t act =
      session.Act(Eigen::VectorXd::Constant(1, 1.25), now_);
  EXPECT_EQ(act.state_seq, 10);
  // Each of these is refused and counted.
  plant_state_t wide = StateFor(act, 11, 1);
  wide.observation_dim = 3;
  wide.observation.push_back(0);
  EXPECT_EQ(Send(&session, wide), PlantSession::StateVerdict::kRejected);
  plant_state_t nan = StateFor(act, 12, 1);
  nan.observation[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Send(&session, nan), PlantSession::StateVerdict::kRejected);
  plant_state_t old = StateFor(reset, 13, 1);  // for the reset, not the act
  EXPECT_EQ(Send(&session, old), PlantSession::StateVerdict::kRejected);
  plant_state_t wrong_action = StateFor(act, 14, 1);
  wrong_action.applied_action = {1.0};
  EXPECT_EQ(Send(&session, wrong_action),
            PlantSession::StateVerdict::kRejected);
  plant_state_t behind = StateFor(act, 9, 1);  // seq below the last
  EXPECT_EQ(Send(&session, behind), PlantSession::StateVerdict::kRejected);
  EXPECT_FALSE(session.arrived());
  EXPECT_EQ(session.counters().wrong_width, 1);
  EXPECT_EQ(session.counters().non_finite, 1);
  EXPECT_EQ(session.counters().stale, 1);
  EXPECT_EQ(session.counters().malformed, 1);
  EXPECT_EQ(session.counters().out_of_order, 1);
  EXPECT_EQ(session.counters().rejected(), 5);

  // The answer, then its repeat.
  EXPECT_EQ(Send(&session, StateFor(act, 15, 1)),
            PlantSession::StateVerdict::kAccepted);
  EXPECT_EQ(session.state().reward, -1.5);
  EXPECT_EQ(Send(&session, StateFor(act, 15, 1)),
            PlantSession::StateVerdict::kRepeat);
  EXPECT_EQ(session.counters().accepted, 2);
  EXPECT_EQ(session.counters().repeats, 1);
}

TEST_F(PlantSessionTest, LockstepResendsThenLosesASilentPlant) {
  PlantSession session(Options(false));
  Join(&session);
  session.Reset(true, 0, now_);
  EXPECT_EQ(session.Poll(now_ + 50'000), PlantSession::Wait::kWaiting);
  EXPECT_EQ(session.Poll(now_ + 100'000), PlantSession::Wait::kResend);
  EXPECT_EQ(session.Poll(now_ + 150'000), PlantSession::Wait::kWaiting);
  EXPECT_EQ(session.resent_commands(), 1);
  EXPECT_EQ(session.last_command().test, true);
  // A pause of hbf-sim's own is not the plant's silence.
  session.Paused(10 * kSecond);
  EXPECT_NE(session.Poll(now_ + 5 * kSecond), PlantSession::Wait::kLost);
  EXPECT_EQ(session.Poll(now_ + 14 * kSecond), PlantSession::Wait::kLost);
  EXPECT_NE(session.LostReason(now_ + 14 * kSecond).find("nothing heard"),
            std::string::npos);
}

TEST_F(PlantSessionTest, LockstepLosesAPlantThatIsAliveButNeverAnswers) {
  PlantSession session(Options(false));
  Join(&session);
  session.Reset(false, 0, now_);
  plant_spec_t heartbeat = PendulumSpec();
  for (int i = 1; i <= 4; ++i) {
    heartbeat.seq = i;
    std::string why;
    session.OnSpec(heartbeat, now_ + i * kSecond, &why);
  }
  const int64_t later = now_ + 4 * kSecond;
  EXPECT_EQ(session.Poll(later), PlantSession::Wait::kLost);
  EXPECT_NE(session.LostReason(later).find("no usable answer"),
            std::string::npos)
      << session.LostReason(later);
}

TEST_F(PlantSessionTest, RealTimeTakesEveryTickQueuesEarlyOnesCountsGaps) {
  PlantSession session(Options(true));
  Join(&session);
  const plant_command_t reset = session.Reset(false, 3, now_);
  EXPECT_TRUE(reset.realtime);
  EXPECT_EQ(reset.tick_period_us, 30'000);
  // A tick of the previous episode is stale.
  plant_state_t previous = StateFor(reset, 1, 5);
  previous.episode = 2;
  previous.command_seq = reset.seq - 1;
  EXPECT_EQ(Send(&session, previous), PlantSession::StateVerdict::kRejected);
  EXPECT_EQ(Send(&session, StateFor(reset, 2, 0)),
            PlantSession::StateVerdict::kAccepted);

  // Decided in time: an act; the next tick applied it.
  const plant_command_t act = session.Act(Eigen::VectorXd::Zero(1), now_);
  EXPECT_EQ(Send(&session, StateFor(act, 3, 1)),
            PlantSession::StateVerdict::kAccepted);

  // Missed: no act; the next tick held the previous action. It came
  // before hbf-sim awaited it: kept until then.
  plant_state_t held = StateFor(act, 4, 2);
  held.action_held = true;
  EXPECT_EQ(Send(&session, held), PlantSession::StateVerdict::kQueued);
  session.AwaitNextTick(now_);
  EXPECT_TRUE(session.arrived());
  EXPECT_EQ(session.state().episode_step, 2);
  EXPECT_EQ(session.counters().held, 1);

  // A lost tick: the next one is the successor, the gap counted.
  session.AwaitNextTick(now_);
  EXPECT_EQ(Send(&session, StateFor(act, 6, 4)),
            PlantSession::StateVerdict::kAccepted);
  EXPECT_EQ(session.counters().lost, 1);
  // Real time repeats no act.
  session.AwaitNextTick(now_);
  EXPECT_EQ(session.Poll(now_ + 200'000), PlantSession::Wait::kWaiting);
  EXPECT_EQ(session.resent_commands(), 0);
}

TEST_F(PlantSessionTest, RealTimeRepeatsAnUnansweredReset) {
  PlantSession session(Options(true));
  Join(&session);
  session.Reset(false, 0, now_);
  EXPECT_EQ(session.Poll(now_ + 100'000), PlantSession::Wait::kResend);
}

TEST_F(PlantSessionTest, StatesOfAnotherPlantAreRefused) {
  PlantSession session(Options(false));
  Join(&session);
  const plant_command_t reset = session.Reset(false, 0, now_);
  plant_state_t stranger = StateFor(reset, 1, 0);
  stranger.plant = "other";
  EXPECT_EQ(Send(&session, stranger), PlantSession::StateVerdict::kRejected);
  EXPECT_EQ(session.counters().malformed, 1);
  EXPECT_FALSE(session.arrived());
}

}  // namespace
}  // namespace hbf
