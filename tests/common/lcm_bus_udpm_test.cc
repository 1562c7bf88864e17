// Tests common/lcm_bus.cc over real UDP multicast, inside the private network
// namespace the test runs in (hbf_test NETNS).
#include <pthread.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/channels.h"
#include "common/clock.h"
#include "common/lcm_bus.h"
#include "hbf/proposal_t.hpp"
#include "tests/common/raw_datagram.h"
#include "tests/common/schedule_on_cpu0.h"

namespace hbf {
namespace {

constexpr const char* kUrl = "udpm://239.255.76.67:7671?ttl=0";

// Child: waits for the go byte, then publishes `count` proposals.
[[noreturn]] void Publisher(int member, int count, int go_fd) {
  char go = 0;
  if (read(go_fd, &go, 1) != 1) _exit(3);
  try {
    LcmBus bus(kUrl);
    proposal_t p{};
    p.run_id = 1;
    p.member = member;
    p.action_dim = 6;
    p.action.assign(6, 0.5f);
    for (int i = 0; i < count; ++i) {
      p.utime = WallMicros();
      p.step = i;
      if (!bus.Publish(ProposalChannel(member), p)) _exit(4);
      // Paced like learners answering steps, ~1 kHz per publisher.
      std::this_thread::sleep_for(std::chrono::microseconds(1000));
    }
  } catch (...) {
    _exit(5);
  }
  _exit(0);
}

TEST(LcmBusUdpmTest, SixteenPublishersThousandMessagesNoneLost) {
  constexpr int kPublishers = 16;
  constexpr int kMessages = 1000;
  int go_pipe[2];
  ASSERT_EQ(pipe(go_pipe), 0);
  // Fork before this process starts LCM threads.
  std::vector<pid_t> children;
  for (int m = 0; m < kPublishers; ++m) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      close(go_pipe[1]);
      Publisher(m, kMessages, go_pipe[0]);
    }
    children.push_back(pid);
  }
  close(go_pipe[0]);

  LcmBus bus(kUrl);
  std::vector<std::set<int64_t>> seen(kPublishers);
  int64_t total = 0;
  bus.Subscribe<proposal_t>(kProposalChannelPattern,
                            [&](const proposal_t& p, const std::string&) {
                              ASSERT_GE(p.member, 0);
                              ASSERT_LT(p.member, kPublishers);
                              seen[p.member].insert(p.step);
                              ++total;
                            });
  const char go[kPublishers] = {};
  ASSERT_EQ(write(go_pipe[1], go, kPublishers), kPublishers);
  close(go_pipe[1]);

  const int64_t deadline = MonotonicMicros() + 30'000'000;
  while (total < kPublishers * kMessages && MonotonicMicros() < deadline) {
    bus.HandleTimeout(100);
  }
  for (pid_t pid : children) {
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  }
  bus.HandlePending();
  for (int m = 0; m < kPublishers; ++m) {
    EXPECT_EQ(seen[m].size(), static_cast<size_t>(kMessages))
        << "publisher " << m;
  }
  EXPECT_EQ(total, kPublishers * kMessages);
  EXPECT_EQ(bus.counters().decode_errors, 0);
}

TEST(LcmBusUdpmTest, GarbageDatagramOnSubscribedChannelIsCounted) {
  LcmBus bus(kUrl);
  int count = 0;
  bus.Subscribe<proposal_t>(
      kProposalChannelPattern,
      [&](const proposal_t&, const std::string&) { ++count; });
  // A raw LCM packet (short header: magic, sequence, channel, payload) whose
  // payload is garbage, sent with a plain UDP socket.
  std::vector<uint8_t> garbage;
  for (int i = 0; i < 40; ++i) garbage.push_back(static_cast<uint8_t>(i * 7));
  const std::vector<uint8_t> packet =
      ShortLcmDatagram("HBF_PROPOSAL_03", garbage);
  ASSERT_EQ(SendToGroup(7671, packet), static_cast<ssize_t>(packet.size()));
  // Then a good message: it must still arrive.
  proposal_t p{};
  p.run_id = 1;
  p.member = 3;
  p.action_dim = 1;
  p.action = {0.f};
  bus.Publish(ProposalChannel(3), p);
  const int64_t deadline = MonotonicMicros() + 5'000'000;
  while (count < 1 && MonotonicMicros() < deadline) bus.HandleTimeout(100);
  bus.HandlePending();
  EXPECT_EQ(count, 1);
  EXPECT_EQ(bus.counters().decode_errors, 1);
}

TEST(LcmBusUdpmTest, NegativeArrayLengthIsCountedNotThrown) {
  LcmBus bus(kUrl);
  int count = 0;
  bus.Subscribe<proposal_t>(
      kProposalChannelPattern,
      [&](const proposal_t&, const std::string&) { ++count; });
  // A well-formed proposal whose action_dim (bytes 37..40 after the 8-byte
  // fingerprint, utime, run_id, step, member and test) is then set to -5:
  // the fingerprint matches, and lcm-gen's decoder would throw.
  proposal_t p{};
  p.run_id = 1;
  p.member = 3;
  p.action_dim = 1;
  p.action = {0.f};
  std::vector<unsigned char> bytes(static_cast<size_t>(p.getEncodedSize()));
  ASSERT_EQ(p.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  ASSERT_EQ(bytes[40], 1);  // big-endian 1: the field is where we think
  bytes[37] = bytes[38] = bytes[39] = 0xff;
  bytes[40] = 0xfb;
  lcm::LCM raw(kUrl);
  ASSERT_EQ(raw.publish(ProposalChannel(3), bytes.data(),
                        static_cast<unsigned>(bytes.size())),
            0);
  bus.Publish(ProposalChannel(3), p);  // then a good one: it still arrives
  const int64_t deadline = MonotonicMicros() + 5'000'000;
  while (count < 1 && MonotonicMicros() < deadline) bus.HandleTimeout(100);
  bus.HandlePending();
  EXPECT_EQ(count, 1);
  EXPECT_EQ(bus.counters().decode_errors, 1);
}

TEST(LcmBusUdpmTest, HandlerExceptionReachesTheCallerWithoutAbortingLcm) {
  // LCM 1.3.1 resets its in_handle flag and frees the udpm receive buffer
  // after the handler returns; an exception unwinding through it left LCM
  // inconsistent and the next receive aborted (an assertion in lcm_handle
  // or lcm_ringbuf_dealloc).
  LcmBus bus(kUrl);
  std::vector<int64_t> handled;
  bus.Subscribe<proposal_t>(kProposalChannelPattern,
                            [&](const proposal_t& p, const std::string&) {
                              if (p.step == 0) {
                                throw std::runtime_error("cannot write");
                              }
                              handled.push_back(p.step);
                            });
  proposal_t p{};
  p.run_id = 1;
  p.member = 2;
  p.action_dim = 1;
  p.action = {0.f};
  for (int step = 0; step < 5; ++step) {
    p.step = step;
    bus.Publish(ProposalChannel(2), p);
  }
  int thrown = 0;
  const int64_t deadline = MonotonicMicros() + 5'000'000;
  while (handled.size() < 4 && MonotonicMicros() < deadline) {
    try {
      bus.HandleTimeout(100);
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "cannot write");
      thrown++;
    }
  }
  EXPECT_EQ(thrown, 1);
  EXPECT_EQ(handled, (std::vector<int64_t>{1, 2, 3, 4}));
}

// A learner's acting thread (SCHED_FIFO) and its heartbeat thread (normal
// priority) publish through one bus. If the low thread is preempted while
// it holds the bus's publish lock, the control thread must not wait for it
// behind whatever else wants the CPU (priority inversion): in real-time
// runs that held a proposal back by 2 to 8 ms now and then. Here on one
// CPU: a SCHED_IDLE thread publishes large signed messages without pause
// (it holds the lock nearly all the time), a normal-priority thread spins
// for 300 ms, and a SCHED_FIFO 20 thread publishes one small message
// meanwhile. With a plain mutex it waited 226 to 291 ms.
TEST(LcmBusUdpmTest, APublishOfAControlThreadNeverWaitsBehindAPreemptedOne) {
  LcmBus bus(kUrl);
  RunKey key{};
  for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(7 * i);
  bus.SetRunKey(key);  // signing 60 KB keeps the lock held for longer
  const std::vector<uint8_t> large(60000, 0x5a);
  const std::vector<uint8_t> small(64, 0x33);
  std::atomic<bool> refused{false}, stop{false}, spinning{false};
  std::atomic<int> published{0};
  std::thread low([&] {
    if (!testing::ScheduleOnCpu0(SCHED_IDLE, 0)) refused = true;
    while (!stop && !refused) {
      // A full send buffer may refuse one now and then: no matter here.
      bus.PublishRaw("HBF_TEST_LARGE", large.data(),
                     static_cast<int>(large.size()));
      published++;
    }
  });
  while (published < 20 && !refused) std::this_thread::yield();
  std::thread middle([&] {
    if (!testing::ScheduleOnCpu0(SCHED_OTHER, 0)) refused = true;
    spinning = true;
    const int64_t until = MonotonicMicros() + 300'000;
    while (MonotonicMicros() < until) {
    }
  });
  while (!spinning && !refused) std::this_thread::yield();
  int64_t waited = -1;
  std::thread high([&] {
    // The spinning thread has had CPU 0 for 5 ms: the low one is stopped
    // where it was, in the middle of a publish most likely.
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!testing::ScheduleOnCpu0(SCHED_FIFO, 20)) refused = true;
    const int64_t start = MonotonicMicros();
    ASSERT_TRUE(bus.PublishRaw("HBF_TEST_SMALL", small.data(),
                               static_cast<int>(small.size())));
    waited = MonotonicMicros() - start;
  });
  high.join();
  middle.join();
  stop = true;
  low.join();
  if (refused) GTEST_SKIP() << "real-time priorities refused (needs root)";
  // Lifted to FIFO 20, the low thread ends its publish (well under a
  // millisecond) and lets go; without that it would wait for the 300 ms.
  EXPECT_LT(waited, 50'000)
      << "the control thread's publish waited " << waited << " us";
}

}  // namespace
}  // namespace hbf
