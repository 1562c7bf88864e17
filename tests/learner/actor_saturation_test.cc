#include "learner/actor_saturation.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/random.h"
#include "learner/ddpg.h"

namespace hbf {
namespace {

Eigen::MatrixXf RandomStates(int rows, int cols, uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    m.data()[i] = static_cast<float>(rng.Uniform(0, 1));
  }
  return m;
}

DdpgConfig SmallConfig() {
  DdpgConfig c;
  c.layer1 = 32;
  c.layer2 = 16;
  c.batch_size = 16;
  return c;
}

// Sets the output layer's biases of the actor, the simplest way to move
// its pre-activation.
void SetOutputBias(Ddpg* ddpg, float bias) {
  Network& actor = ddpg->actor();
  actor.layer(actor.num_layers() - 1).Biases(&actor.params()).setConstant(bias);
}

TEST(ActorSaturationTest, AFreshActorIsNowhereOnItsBounds) {
  Ddpg ddpg(SmallConfig(), /*obs_dim=*/5, /*action_dim=*/2, 3);
  const ActorSaturation s =
      MeasureActorSaturation(ddpg.actor(), RandomStates(5, 200, 1));
  EXPECT_EQ(s.states, 200);
  EXPECT_EQ(s.outputs, 400);
  EXPECT_EQ(s.pinned, 0);
  EXPECT_EQ(s.nonfinite, 0);
  EXPECT_FALSE(s.Frozen());
  EXPECT_LT(s.min_preactivation, s.max_preactivation);
  EXPECT_LT(std::fabs(s.min_preactivation), 5);
  EXPECT_LT(std::fabs(s.max_preactivation), 5);
}

// In float32 tanh(7) is still below 1, tanh(30) is exactly 1 (Eigen's
// float tanh, which hbf uses, is exactly 1 from about 8 on).
TEST(ActorSaturationTest, PinnedMeansExactlyOnTheBoundInFloat) {
  Ddpg ddpg(SmallConfig(), 5, 1, 3);
  const Eigen::MatrixXf states = RandomStates(5, 100, 2);
  SetOutputBias(&ddpg, 30);
  ActorSaturation s = MeasureActorSaturation(ddpg.actor(), states);
  EXPECT_TRUE(s.Frozen());
  EXPECT_EQ(s.pinned, 100);
  EXPECT_GT(s.min_preactivation, 25);
  SetOutputBias(&ddpg, -30);
  s = MeasureActorSaturation(ddpg.actor(), states);
  EXPECT_TRUE(s.Frozen());
  EXPECT_LT(s.max_preactivation, -25);
  // Just short of the bound: not pinned.
  SetOutputBias(&ddpg, 0);
  const float z0 =
      MeasureActorSaturation(ddpg.actor(), states.col(0)).min_preactivation;
  SetOutputBias(&ddpg, 7 - z0);
  s = MeasureActorSaturation(ddpg.actor(), states.col(0));
  EXPECT_NEAR(s.min_preactivation, 7, 1e-4);
  EXPECT_EQ(s.pinned, 0) << "tanh(7) < 1 in float";
}

// The mechanism of the frozen actor, as in the original (TensorFlow 1's
// TanhGrad is dy (1 - y^2) with the float output y): once the output is
// exactly on its bound at every state of the batch, the actor's gradient
// is exactly zero and no update moves it, whatever the critic says.
TEST(ActorSaturationTest, AFrozenActorGetsNoGradientAndNeverMoves) {
  DdpgConfig config = SmallConfig();
  Ddpg ddpg(config, 5, 1, 3);
  Rng rng(4);
  Minibatch& b = ddpg.batch();
  for (Eigen::Index i = 0; i < b.obs.size(); ++i) {
    b.obs.data()[i] = static_cast<float>(rng.Uniform(0, 1));
    b.next_obs.data()[i] = static_cast<float>(rng.Uniform(0, 1));
  }
  for (Eigen::Index i = 0; i < b.action.size(); ++i) {
    b.action.data()[i] = static_cast<float>(rng.Uniform(-1, 1));
  }
  b.reward.setConstant(1);
  b.continuation.setOnes();

  SetOutputBias(&ddpg, 6);  // near the bound, not on it
  ddpg.ActorLoss(/*gradients=*/true);
  EXPECT_GT(ddpg.actor().grads().cwiseAbs().maxCoeff(), 0);

  SetOutputBias(&ddpg, 30);
  ASSERT_TRUE(MeasureActorSaturation(ddpg.actor(), b.obs).Frozen());
  ddpg.ActorLoss(/*gradients=*/true);
  EXPECT_EQ(ddpg.actor().grads().cwiseAbs().maxCoeff(), 0);
  const Eigen::VectorXf before = ddpg.actor().params();
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(ddpg.Update().finite);
  EXPECT_TRUE(ddpg.actor().params() == before);
  EXPECT_TRUE(MeasureActorSaturation(ddpg.actor(), b.obs).Frozen());
}

TEST(ActorSaturationTest, NonFiniteOutputsAreCountedNotRanged) {
  Ddpg ddpg(SmallConfig(), 5, 1, 3);
  SetOutputBias(&ddpg, std::numeric_limits<float>::quiet_NaN());
  const ActorSaturation s =
      MeasureActorSaturation(ddpg.actor(), RandomStates(5, 10, 5));
  EXPECT_EQ(s.nonfinite, 10);
  EXPECT_EQ(s.pinned, 0);
  EXPECT_FALSE(s.Frozen());
  EXPECT_EQ(s.min_preactivation, 0);
  EXPECT_EQ(s.max_preactivation, 0);
  EXPECT_EQ(MeasureActorSaturation(ddpg.actor(), Eigen::MatrixXf(5, 0)).states,
            0);
}

}  // namespace
}  // namespace hbf
