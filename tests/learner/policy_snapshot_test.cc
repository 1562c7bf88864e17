#include "learner/policy_snapshot.h"

#include <atomic>
#include <thread>

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(PolicySnapshotTest, TheReaderGetsTheNewestPublishedWeights) {
  PolicySnapshot snapshot(Eigen::VectorXf::Constant(4, 0.f));
  EXPECT_EQ(snapshot.Latest(), Eigen::VectorXf::Constant(4, 0.f));
  snapshot.Publish(Eigen::VectorXf::Constant(4, 1.f));
  snapshot.Publish(Eigen::VectorXf::Constant(4, 2.f));
  EXPECT_EQ(snapshot.Latest(), Eigen::VectorXf::Constant(4, 2.f));
  EXPECT_EQ(snapshot.Latest(), Eigen::VectorXf::Constant(4, 2.f));
  EXPECT_EQ(snapshot.published(), 2);
  EXPECT_EQ(snapshot.taken(), 1);
}

TEST(PolicySnapshotTest, WhatTheReaderHoldsStaysUntilItsNextCall) {
  PolicySnapshot snapshot(Eigen::VectorXf::Constant(3, 0.f));
  snapshot.Publish(Eigen::VectorXf::Constant(3, 1.f));
  const Eigen::VectorXf& held = snapshot.Latest();
  for (int i = 2; i < 10; ++i) {
    snapshot.Publish(Eigen::VectorXf::Constant(3, static_cast<float>(i)));
  }
  EXPECT_EQ(held, Eigen::VectorXf::Constant(3, 1.f));
  EXPECT_EQ(snapshot.Latest(), Eigen::VectorXf::Constant(3, 9.f));
}

TEST(PolicySnapshotTest, UnderConcurrencyEveryReadIsOneWholePublishedVector) {
  // Each published vector holds one value throughout; a torn read would
  // mix two. Versions never go backwards.
  constexpr int kSize = 20000;
  constexpr int kPublishes = 3000;
  PolicySnapshot snapshot(Eigen::VectorXf::Constant(kSize, 0.f));
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Eigen::VectorXf v(kSize);
    for (int i = 1; i <= kPublishes; ++i) {
      v.setConstant(static_cast<float>(i));
      snapshot.Publish(v);
    }
    done = true;
  });
  float last = 0;
  int64_t torn = 0, backwards = 0, reads = 0;
  while (!done || reads < 10) {
    const Eigen::VectorXf& v = snapshot.Latest();
    reads++;
    if (v.minCoeff() != v.maxCoeff()) torn++;
    if (v[0] < last) backwards++;
    last = v[0];
  }
  writer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(backwards, 0);
  EXPECT_EQ(snapshot.Latest()[0], static_cast<float>(kPublishes));
}

}  // namespace
}  // namespace hbf
