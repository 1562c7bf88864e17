#include "learner/background_trainer.h"

#include <gtest/gtest.h>

#include "common/random.h"
#include "learner/acting_policy.h"

namespace hbf {
namespace {

DdpgConfig Small() {
  DdpgConfig c;
  c.layer1 = 32;
  c.layer2 = 16;
  c.batch_size = 16;
  c.replay_steps = 32;  // 2 updates per transition
  c.observation_steps = 50;
  c.memory_size = 500;
  c.target_interval = 5;
  return c;
}

Eigen::VectorXd Bound(double x) { return Eigen::VectorXd::Constant(2, x); }

// Synthetic transitions, the same for every caller with the same seed.
std::vector<Transition> Transitions(int n, uint64_t seed) {
  Rng data(seed);
  std::vector<Transition> out;
  Eigen::VectorXd obs(3);
  for (int i = 0; i < 3; ++i) obs[i] = data.Uniform(-1, 1);
  for (int t = 0; t < n; ++t) {
    Transition tr;
    tr.obs = obs;
    tr.next_obs.resize(3);
    for (int i = 0; i < 3; ++i) tr.next_obs[i] = data.Uniform(-1, 1);
    tr.action.resize(2);
    for (int i = 0; i < 2; ++i) tr.action[i] = data.Uniform(-2, 2);
    tr.reward = -obs.squaredNorm();
    tr.absorbing = t % 40 == 39;
    obs = tr.next_obs;
    out.push_back(tr);
  }
  return out;
}

constexpr int64_t kWaitUs = 30'000'000;

TEST(BackgroundTrainerTest, OneTransitionAtATimeTrainsExactlyAsInLockstep) {
  const std::vector<Transition> data = Transitions(120, 7);
  DdpgAgent lockstep(Small(), 3, Bound(-2), Bound(2), 11, 5);
  for (const Transition& t : data) {
    lockstep.Observe(t.obs, t.action, t.reward, t.next_obs, t.absorbing);
    lockstep.Train();
  }
  DdpgAgent agent(Small(), 3, Bound(-2), Bound(2), 11, 5);
  PolicySnapshot snapshot(agent.ddpg().actor().params());
  {
    BackgroundTrainer trainer(&agent, &snapshot, 1000, false);
    for (const Transition& t : data) {
      trainer.Add(t);
      ASSERT_TRUE(trainer.WaitIdle(kWaitUs));
    }
    const BackgroundTrainer::Report report = trainer.report();
    EXPECT_EQ(report.stats.transitions, 120);
    EXPECT_EQ(report.stats.updates, lockstep.stats().updates);
    EXPECT_EQ(report.stats.updates, 2 * (120 - 50 + 1));
    EXPECT_EQ(report.replay_size, 120);
    EXPECT_EQ(report.owed_updates, 0);
    EXPECT_EQ(report.dropped_updates, 0);
    EXPECT_FALSE(trainer.priority().empty());
  }
  // Bit for bit: the same minibatches in the same order.
  EXPECT_EQ(agent.ddpg().actor().params(), lockstep.ddpg().actor().params());
  EXPECT_EQ(agent.ddpg().critic().params(), lockstep.ddpg().critic().params());
  // The snapshot holds the weights after the last update.
  EXPECT_EQ(snapshot.Latest(), agent.ddpg().actor().params());
  EXPECT_EQ(snapshot.published(), agent.stats().updates);
}

TEST(BackgroundTrainerTest, ATrainerFarBehindDropsTheOldestOwedUpdates) {
  DdpgAgent agent(Small(), 3, Bound(-2), Bound(2), 11, 5);
  PolicySnapshot snapshot(agent.ddpg().actor().params());
  BackgroundTrainer trainer(&agent, &snapshot, /*max_owed_updates=*/3, false);
  // The thread is held while 100 transitions arrive: 2 × 51 updates are
  // owed when it stores them, of which it keeps 3.
  trainer.WithAgent([&](DdpgAgent&) {
    for (const Transition& t : Transitions(100, 3)) trainer.Add(t);
  });
  ASSERT_TRUE(trainer.WaitIdle(kWaitUs));
  const BackgroundTrainer::Report report = trainer.report();
  EXPECT_EQ(report.stats.transitions, 100);
  EXPECT_EQ(report.stats.updates, 3);
  EXPECT_EQ(report.dropped_updates, 2 * 51 - 3);
  EXPECT_EQ(report.owed_updates, 0);
}

TEST(BackgroundTrainerTest, ActingUsesTheNewestSnapshotAsTheAgentWould) {
  DdpgAgent agent(Small(), 3, Bound(-2), Bound(2), 11, 5);
  PolicySnapshot snapshot(agent.ddpg().actor().params());
  ActingPolicy acting(agent.ddpg().actor(), Bound(-2), Bound(2), &snapshot);
  const Eigen::Vector3d obs(0.3, -0.2, 0.9);
  Eigen::VectorXd action;
  EXPECT_TRUE(acting.Act(obs, nullptr, &action));
  EXPECT_EQ(action, agent.Act(obs, false));
  {
    BackgroundTrainer trainer(&agent, &snapshot, 1000, false);
    for (const Transition& t : Transitions(80, 9)) trainer.Add(t);
    ASSERT_TRUE(trainer.WaitIdle(kWaitUs));
    EXPECT_GT(trainer.report().stats.updates, 0);
  }
  // After training, the acting copy follows the trained weights.
  EXPECT_TRUE(acting.Act(obs, nullptr, &action));
  EXPECT_EQ(action, agent.Act(obs, false));
  EXPECT_EQ(acting.nonfinite_actions(), 0);
}

TEST(BackgroundTrainerTest, ResetWindowStartsANewStatsWindow) {
  DdpgAgent agent(Small(), 3, Bound(-2), Bound(2), 11, 5);
  PolicySnapshot snapshot(agent.ddpg().actor().params());
  BackgroundTrainer trainer(&agent, &snapshot, 1000, false);
  for (const Transition& t : Transitions(60, 2)) trainer.Add(t);
  ASSERT_TRUE(trainer.WaitIdle(kWaitUs));
  EXPECT_GT(trainer.report().stats.window_updates, 0);
  trainer.ResetWindow();
  ASSERT_TRUE(trainer.WaitIdle(kWaitUs));
  trainer.Add(Transitions(61, 2).back());
  ASSERT_TRUE(trainer.WaitIdle(kWaitUs));
  EXPECT_EQ(trainer.report().stats.window_updates, 2);
}

}  // namespace
}  // namespace hbf
