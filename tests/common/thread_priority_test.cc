#include "common/thread_priority.h"

#include <sched.h>

#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace hbf {
namespace {

std::vector<int> AllowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  EXPECT_EQ(sched_getaffinity(0, sizeof(set), &set), 0);
  std::vector<int> cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set)) cpus.push_back(cpu);
  }
  return cpus;
}

// What a fresh thread (with this process's affinity) gets for `index`, and
// the CPUs it may use afterwards, and a thread it starts afterwards.
struct Pinned {
  PriorityGrant grant;
  std::vector<int> after;
  std::vector<int> child_after;
};

Pinned PinInFreshThread(int index) {
  Pinned pinned;
  std::thread([&] {
    pinned.grant = PinThreadToCpu(index);
    pinned.after = AllowedCpus();
    std::thread([&] { pinned.child_after = AllowedCpus(); }).join();
  }).join();
  return pinned;
}

TEST(PinThreadToCpuTest, MembersAreSpreadOverTheCpusInTurn) {
  const std::vector<int> cpus = AllowedCpus();
  ASSERT_FALSE(cpus.empty());
  const int n = static_cast<int>(cpus.size());
  for (int index = 0; index < 2 * n + 1; ++index) {
    const Pinned pinned = PinInFreshThread(index);
    const int expected = cpus[static_cast<size_t>(index % n)];
    ASSERT_TRUE(pinned.grant.granted) << pinned.grant.what;
    EXPECT_EQ(pinned.after, std::vector<int>{expected}) << "index " << index;
    EXPECT_EQ(pinned.child_after, std::vector<int>{expected})
        << "a thread started afterwards keeps to the same CPU";
    EXPECT_EQ(
        pinned.grant.what.rfind("CPU " + std::to_string(expected) + " (of ", 0),
        0u)
        << pinned.grant.what;
  }
  // The process's own affinity is untouched.
  EXPECT_EQ(AllowedCpus(), cpus);
}

TEST(PinThreadToCpuTest, ARestrictedThreadKeepsToItsOwnCpus) {
  // As under `taskset -c K`: only CPU K is offered, whatever the member.
  const int last = AllowedCpus().back();
  std::thread([&] {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(last, &one);
    ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);
    const PriorityGrant grant = PinThreadToCpu(7);
    EXPECT_TRUE(grant.granted);
    const std::string k = std::to_string(last);
    EXPECT_EQ(grant.what, "CPU " + k + " (of " + k + ")");
    EXPECT_EQ(AllowedCpus(), std::vector<int>{last});
  }).join();
}

TEST(PinThreadToCpuTest, ANegativeIndexPinsNothing) {
  const std::vector<int> cpus = AllowedCpus();
  std::thread([&] {
    const PriorityGrant grant = PinThreadToCpu(-1);
    EXPECT_FALSE(grant.granted);
    EXPECT_EQ(grant.what, "not pinned");
    EXPECT_EQ(AllowedCpus(), cpus);
  }).join();
}

}  // namespace
}  // namespace hbf
