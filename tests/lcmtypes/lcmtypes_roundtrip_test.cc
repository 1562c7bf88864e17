// Every message type encodes and decodes to itself, directly and over the
// in-process transport.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/lcm_bus.h"
#include "hbf/arbiter_status_t.hpp"
#include "hbf/checkpoint_done_t.hpp"
#include "hbf/checkpoint_request_t.hpp"
#include "hbf/episode_result_t.hpp"
#include "hbf/final_action_t.hpp"
#include "hbf/learner_status_t.hpp"
#include "hbf/plant_command_t.hpp"
#include "hbf/plant_spec_t.hpp"
#include "hbf/plant_state_t.hpp"
#include "hbf/proposal_t.hpp"
#include "hbf/ready_t.hpp"
#include "hbf/run_announce_t.hpp"
#include "hbf/run_checkpoint_t.hpp"
#include "hbf/run_end_t.hpp"
#include "hbf/step_t.hpp"

namespace hbf {
namespace {

template <class Msg>
std::vector<uint8_t> Encode(const Msg& msg) {
  std::vector<uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
  EXPECT_EQ(msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  return bytes;
}

// Round trip through encode/decode and through memq; the re-encoded bytes
// must equal the original bytes (every field survived).
template <class Msg>
void ExpectRoundTrip(const Msg& msg) {
  const std::vector<uint8_t> bytes = Encode(msg);
  Msg decoded;
  ASSERT_EQ(decoded.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  EXPECT_EQ(Encode(decoded), bytes);
  // A truncated buffer must not decode.
  Msg truncated;
  EXPECT_LT(
      truncated.decode(bytes.data(), 0, static_cast<int>(bytes.size()) - 1), 0);

  LcmBus bus("memq://");
  std::vector<uint8_t> received;
  bus.Subscribe<Msg>("CHANNEL", [&](const Msg& m, const std::string&) {
    received = Encode(m);
  });
  ASSERT_TRUE(bus.Publish("CHANNEL", msg));
  bus.HandleTimeout(100);
  EXPECT_EQ(received, bytes);
}

TEST(LcmTypesRoundTripTest, RunAnnounce) {
  run_announce_t m{};
  m.utime = 123456789;
  m.run_id = 42;
  m.seq = 3;
  m.phase = 1;
  m.env = "half_cheetah";
  m.observation_dim = 17;
  m.state_dim = 18;
  m.action_dim = 2;
  m.action_min = {-1, -2};
  m.action_max = {1, 2};
  m.num_members = 16;
  m.strategy = "DC-ED-DC";
  m.seed = 7;
  m.replay_seed = 8;
  m.config_text = "[run]\nenv = half_cheetah\n";
  m.steps_done = 99;
  m.resume_set = 40;
  m.resume_transitions = 3600;
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, Ready) {
  ready_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.role = 1;
  m.member = 15;
  m.pid = 1234;
  m.host = "learner-host";
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, Step) {
  step_t m{};
  m.utime = 5;
  m.run_id = 6;
  m.step = 1000;
  m.episode = 10;
  m.episode_step = 99;
  m.test = true;
  m.needs_action = false;
  m.observation_dim = 3;
  m.state_dim = 2;
  m.action_dim = 1;
  m.has_transition = true;
  m.prev_observation = {0.1f, 0.2f, 0.3f};
  m.prev_action = {-3.f};
  m.reward = -49.3;
  m.absorbing = false;
  m.timeout = true;
  m.observation = {0.4f, 0.5f, 0.6f};
  m.state = {3.14, -1.0};
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, Proposal) {
  proposal_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.step = 3;
  m.member = 4;
  m.test = false;
  m.action_dim = 6;
  m.action = {1, 2, 3, 4, 5, 6};
  m.compute_us = 77;
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, FinalAction) {
  final_action_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.step = 3;
  m.test = false;
  m.action_dim = 1;
  m.action = {0.25f};
  m.safe_action = false;
  m.num_members = 3;
  m.received = {1, 0, 2};
  m.moving_average = {-0.1, -0.2, -0.3};
  m.num_active = 1;
  m.active = {0};
  m.num_received = 1;
  m.num_missing = 1;
  m.wait_us = 100;
  m.decide_us = 5;
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, LearnerStatus) {
  learner_status_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.member = 3;
  m.state = 2;
  m.last_step = 4;
  m.transitions = 5;
  m.updates = 6;
  m.replay_size = 7;
  m.critic_loss = 0.5;
  m.actor_q = -3.5;
  m.update_us = 900;
  m.nonfinite = 0;
  m.ignored = 1;
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, ArbiterStatus) {
  arbiter_status_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.state = 2;
  m.steps_decided = 3;
  m.missing = 4;
  m.invalid = 5;
  m.ignored = 6;
  m.safe_actions = 7;
  m.num_members = 2;
  m.live = {1, 0};
  m.late = {0, 9};
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, EpisodeResult) {
  episode_result_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.episode = 10;
  m.test = true;
  m.steps = 100;
  m.episode_return = -812.5;
  m.absorbed = false;
  m.learning_episodes = 10;
  m.learning_steps = 1000;
  m.wall_s = 12.5;
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, RunEnd) {
  run_end_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.status = 0;
  m.reason = "completed";
  m.learning_steps = 3;
  m.episodes = 4;
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, CheckpointRequest) {
  checkpoint_request_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.member = -1;
  m.tag = "mid-run";
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, RunCheckpoint) {
  run_checkpoint_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.set = 40;
  m.last_step = 4099;
  m.transitions = 3600;
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, CheckpointDone) {
  checkpoint_done_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.set = 40;
  m.role = checkpoint_done_t::ROLE_LEARNER;
  m.member = 15;
  m.file = "member_15.set_000040.ckpt";
  m.error = "";
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, PlantSpec) {
  plant_spec_t m{};
  m.utime = 1;
  m.run_id = 0;
  m.seq = 3;
  m.protocol_version = 1;
  m.name = "pendulum";
  m.control_step_s = 0.03;
  m.max_episode_steps = 100;
  m.action_dim = 1;
  m.action_min = {-3.0};
  m.action_max = {3.0};
  m.state_dim = 2;
  m.encoding = plant_spec_t::ENCODE_RAW;
  m.observation_dim = 2;
  m.observation_min = {-3.14, -12.0};
  m.observation_max = {3.14, 12.0};
  m.sin_cos = {true, false};
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, PlantCommand) {
  plant_command_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.seq = 3;
  m.plant = "pendulum";
  m.kind = plant_command_t::ACT;
  m.realtime = true;
  m.tick_period_us = 30000;
  m.test = false;
  m.seed = 7;
  m.episode = 4;
  m.state_seq = 11;
  m.action_dim = 2;
  m.action = {0.5, -0.25};
  ExpectRoundTrip(m);
}

TEST(LcmTypesRoundTripTest, PlantState) {
  plant_state_t m{};
  m.utime = 1;
  m.run_id = 2;
  m.seq = 12;
  m.command_seq = 3;
  m.plant = "pendulum";
  m.plant_time_us = 123456;
  m.tick_late_us = 42;
  m.episode = 4;
  m.episode_step = 5;
  m.has_transition = true;
  m.reward = -1.5;
  m.absorbing = false;
  m.timeout = true;
  m.action_held = true;
  m.action_dim = 1;
  m.applied_action = {0.75};
  m.observation_dim = 3;
  m.observation = {0.1, 0.2, 0.3};
  m.state_dim = 2;
  m.state = {3.14, -1.0};
  ExpectRoundTrip(m);
}

}  // namespace
}  // namespace hbf
