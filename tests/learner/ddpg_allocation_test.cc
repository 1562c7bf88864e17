// Checks that a DDPG update does no heap allocation once the sizes are
// known. Every malloc of the process goes through the counter below (it
// interposes the C library's), which catches operator new as well as
// Eigen's own aligned allocations.

#include <atomic>
#include <cstddef>

#include <gtest/gtest.h>

#include "learner/ddpg_agent.h"

extern "C" void* __libc_malloc(size_t size);

namespace {
std::atomic<long> g_mallocs{0};
}  // namespace

extern "C" void* malloc(size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}

namespace hbf {
namespace {

struct Shape {
  int obs, act, batch, l1, l2;
  Activation activation;
};

class DdpgAllocationTest : public ::testing::TestWithParam<Shape> {};

TEST_P(DdpgAllocationTest, TrainAllocatesNothing) {
  const Shape s = GetParam();
  DdpgConfig c;
  c.layer1 = s.l1;
  c.layer2 = s.l2;
  c.batch_size = s.batch;
  c.replay_steps = 2 * s.batch;
  c.activation = s.activation;
  c.observation_steps = 100;
  c.memory_size = 1000;
  c.target_interval = 3;
  DdpgAgent agent(c, s.obs, Eigen::VectorXd::Constant(s.act, -1),
                  Eigen::VectorXd::Constant(s.act, 1), 1, 2);
  Eigen::VectorXd obs = Eigen::VectorXd::Constant(s.obs, 0.1);
  Eigen::VectorXd action = Eigen::VectorXd::Constant(s.act, 0.2);
  // The counter works: a vector allocates.
  const long probe = g_mallocs.load();
  { std::vector<int> v(100); }
  ASSERT_GT(g_mallocs.load(), probe);
  for (int t = 0; t < 100; ++t) agent.Observe(obs, action, -1.0, obs, false);
  const long before = g_mallocs.load();
  int updates = 0;
  for (int t = 0; t < 10; ++t) {
    agent.Observe(obs, action, -1.0, obs, t == 5);
    updates += agent.Train();
  }
  const long allocations = g_mallocs.load() - before;
  EXPECT_EQ(updates, 2 * 10 + 2);
  EXPECT_EQ(allocations, 0);
}

INSTANTIATE_TEST_SUITE_P(
    PaperShapes, DdpgAllocationTest,
    ::testing::Values(Shape{3, 1, 16, 400, 300, Activation::kRelu},
                      Shape{17, 6, 256, 400, 300, Activation::kRelu},
                      Shape{17, 6, 64, 100, 50, Activation::kSoftmax},
                      Shape{8, 1, 64, 300, 200, Activation::kElu}));

}  // namespace
}  // namespace hbf
