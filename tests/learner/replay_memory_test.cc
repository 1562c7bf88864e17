#include "learner/replay_memory.h"

#include <vector>

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(ReplayMemoryTest, RingOverwritesTheOldest) {
  ReplayMemory m(3, 1, 1);
  for (int i = 0; i < 5; ++i) {
    m.Add(Eigen::VectorXf::Constant(1, i), Eigen::VectorXf::Constant(1, -i),
          float(i), Eigen::VectorXf::Constant(1, i + 1), i == 4);
  }
  EXPECT_EQ(m.size(), 3);
  EXPECT_EQ(m.head(), 2);
  // Slots hold transitions 3, 4, 2.
  EXPECT_EQ(m.obs()(0, 0), 3);
  EXPECT_EQ(m.obs()(0, 1), 4);
  EXPECT_EQ(m.obs()(0, 2), 2);
  EXPECT_EQ(m.continuation()[1], 0);
  EXPECT_EQ(m.continuation()[0], 1);
}

TEST(ReplayMemoryTest, SamplesUniformlyWithReplacementAndReproducibly) {
  ReplayMemory m(10, 1, 1);
  for (int i = 0; i < 4; ++i) {
    m.Add(Eigen::VectorXf::Constant(1, i), Eigen::VectorXf::Zero(1), float(i),
          Eigen::VectorXf::Constant(1, i), false);
  }
  Minibatch a(1, 1, 8), b(1, 1, 8);
  Rng r1(5), r2(5);
  std::vector<int> counts(4, 0);
  for (int rep = 0; rep < 2000; ++rep) {
    m.Sample(&r1, &a);
    m.Sample(&r2, &b);
    ASSERT_EQ(a.obs, b.obs);
    for (int j = 0; j < 8; ++j) {
      const int i = static_cast<int>(a.obs(0, j));
      ASSERT_TRUE(i >= 0 && i < 4);  // only filled slots
      EXPECT_EQ(a.reward[j], float(i));
      ++counts[i];
    }
  }
  for (int c : counts) EXPECT_NEAR(c, 4000, 250);
}

}  // namespace
}  // namespace hbf
