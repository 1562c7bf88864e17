// Tests common/direct_receiver.cc: the parse of LCM's short message, and,
// over real UDP multicast inside the test's private network namespace
// (hbf_test NETNS), LcmBus::SubscribeDirect(): every message once, in the
// order sent, beside LCM's own subscriptions, and the ways it falls back.
#include "common/direct_receiver.h"

#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/channels.h"
#include "common/clock.h"
#include "common/lcm_bus.h"
#include "common/thread_priority.h"
#include "hbf/run_end_t.hpp"
#include "hbf/step_t.hpp"
#include "tests/common/raw_datagram.h"

namespace hbf {
namespace {

constexpr int kPort = 7675;
constexpr const char* kUrl = "udpm://239.255.76.67:7675?ttl=0";

TEST(ParseShortLcmMessageTest, ChannelAndDataOfAShortMessage) {
  const std::vector<uint8_t> datagram = ShortLcmDatagram("HBF_STEP", {1, 2, 3});
  ShortLcmMessage message;
  ASSERT_TRUE(ParseShortLcmMessage(datagram.data(), datagram.size(), &message));
  EXPECT_EQ(message.channel, "HBF_STEP");
  ASSERT_EQ(message.size, 3u);
  EXPECT_EQ(message.data, datagram.data() + 8 + 9);
  EXPECT_EQ(message.data[2], 3);
  // No data at all is still a message (its decoder refuses it).
  const std::vector<uint8_t> empty = ShortLcmDatagram("A", {});
  ASSERT_TRUE(ParseShortLcmMessage(empty.data(), empty.size(), &message));
  EXPECT_EQ(message.channel, "A");
  EXPECT_EQ(message.size, 0u);
  // The longest name LCM allows, 63 bytes.
  const std::vector<uint8_t> longest =
      ShortLcmDatagram(std::string(63, 'C'), {9});
  ASSERT_TRUE(ParseShortLcmMessage(longest.data(), longest.size(), &message));
  EXPECT_EQ(message.channel.size(), 63u);
  EXPECT_EQ(message.size, 1u);
}

TEST(ParseShortLcmMessageTest, RefusesWhatIsNotOne) {
  ShortLcmMessage message;
  const std::vector<uint8_t> good = ShortLcmDatagram("HBF_STEP", {1});
  for (size_t size = 0; size < 10; ++size) {
    EXPECT_FALSE(ParseShortLcmMessage(good.data(), size, &message)) << size;
  }
  std::vector<uint8_t> fragment = good;
  fragment[3] = 0x33;  // "LC03": a fragment of a large message
  EXPECT_FALSE(
      ParseShortLcmMessage(fragment.data(), fragment.size(), &message));
  const std::vector<uint8_t> nameless = ShortLcmDatagram("", {1, 2});
  EXPECT_FALSE(
      ParseShortLcmMessage(nameless.data(), nameless.size(), &message));
  // A name of 64 bytes has no NUL where LCM allows one.
  const std::vector<uint8_t> too_long =
      ShortLcmDatagram(std::string(64, 'C'), {});
  EXPECT_FALSE(
      ParseShortLcmMessage(too_long.data(), too_long.size(), &message));
  // A name that runs to the end of the datagram.
  std::vector<uint8_t> unterminated = ShortLcmDatagram("HBF_STEP", {});
  unterminated.pop_back();
  EXPECT_FALSE(
      ParseShortLcmMessage(unterminated.data(), unterminated.size(), &message));
}

step_t Step(int64_t step) {
  step_t s{};
  s.utime = WallMicros();
  s.run_id = 1;
  s.step = step;
  s.needs_action = true;
  s.observation_dim = 2;
  s.state_dim = 1;
  s.action_dim = 1;
  s.prev_observation.assign(2, 0.f);
  s.prev_action.assign(1, 0.f);
  s.observation.assign(2, 0.5f);
  s.state.assign(1, 0.25);
  return s;
}

// Dispatches on `bus` until `done()` or 5 s pass.
template <class Done>
void DispatchUntil(LcmBus& bus, Done done) {
  const int64_t deadline = MonotonicMicros() + 5'000'000;
  while (!done() && MonotonicMicros() < deadline) bus.HandleTimeout(50);
}

// Sends `datagram` to the test's group and port from a plain UDP socket.
void SendRaw(const std::vector<uint8_t>& datagram) {
  EXPECT_EQ(SendToGroup(kPort, datagram),
            static_cast<ssize_t>(datagram.size()));
}

class DirectReceiveTest : public ::testing::Test {
 protected:
  // The default (on) unless a test says otherwise.
  void SetUp() override {
    unsetenv("HBF_DIRECT_RECEIVE");
    unsetenv("HBF_KERNEL_FILTER");
  }
  void TearDown() override { SetUp(); }
};

// A step on the direct socket, the run's end through LCM, from one
// publisher: each message once, and the end only after every step sent
// before it (what the learner's and the arbiter's ends rely on).
TEST_F(DirectReceiveTest, EveryMessageOnceInTheOrderSent) {
  LcmBus receiver(kUrl);
  std::vector<int64_t> steps;
  int64_t steps_at_end = -1;
  receiver.SubscribeDirect<step_t>(
      kStepChannel,
      [&](const step_t& s, const std::string&) { steps.push_back(s.step); });
  receiver.Subscribe<run_end_t>(
      kRunEndChannel, [&](const run_end_t&, const std::string&) {
        steps_at_end = static_cast<int64_t>(steps.size());
      });
  ASSERT_TRUE(receiver.direct_receive_active());
  EXPECT_EQ(receiver.direct_receive_status(), "direct receive: on (HBF_STEP)");
  // LCM's socket and the direct one.
  EXPECT_EQ(UdpSocketsBoundTo(kPort).size(), 2u);

  LcmBus publisher(kUrl);
  constexpr int kSteps = 300;
  for (int i = 0; i < kSteps; ++i) {
    ASSERT_TRUE(publisher.Publish(kStepChannel, Step(i)));
    if (i % 50 == 49) {
      run_end_t end{};
      end.run_id = 1;
      end.reason = "a test";
      ASSERT_TRUE(publisher.Publish(kRunEndChannel, end));
      DispatchUntil(receiver, [&] { return steps_at_end == i + 1; });
      EXPECT_EQ(steps_at_end, i + 1) << "the end overtook a step";
    }
  }
  ASSERT_EQ(steps.size(), static_cast<size_t>(kSteps));
  for (int i = 0; i < kSteps; ++i) EXPECT_EQ(steps[i], i);
  receiver.HandlePending();
  EXPECT_EQ(steps.size(), static_cast<size_t>(kSteps)) << "a step twice";
  EXPECT_EQ(receiver.counters().decode_errors.load(), 0);
}

// Direct steps and LCM's run ends, each handled as its name in `*order`.
void SubscribeStepsAndEnds(LcmBus* bus, std::vector<std::string>* order) {
  bus->SubscribeDirect<step_t>(
      kStepChannel,
      [order](const step_t&, const std::string&) { order->push_back("step"); });
  bus->Subscribe<run_end_t>(kRunEndChannel,
                            [order](const run_end_t&, const std::string&) {
                              order->push_back("end");
                            });
}

// HandlePending() takes everything already there from both sockets, the
// direct one's first, and returns how many it dispatched; HandleTimeoutUs()
// one at a time, the direct one's first.
TEST_F(DirectReceiveTest, PendingMessagesOfBothSocketsAreAllDispatched) {
  LcmBus receiver(kUrl);
  std::vector<std::string> order;
  SubscribeStepsAndEnds(&receiver, &order);
  ASSERT_TRUE(receiver.direct_receive_active());
  EXPECT_EQ(receiver.HandlePending(), 0);
  LcmBus publisher(kUrl);
  run_end_t end{};
  end.run_id = 1;
  end.reason = "a test";
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(publisher.Publish(kRunEndChannel, end));
    ASSERT_TRUE(publisher.Publish(kStepChannel, Step(i)));
  }
  // Loopback delivers in the sender's call; LCM's thread queues the ends
  // in microseconds.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(receiver.HandlePending(), 6);
  EXPECT_EQ(order, (std::vector<std::string>{"step", "step", "step", "end",
                                             "end", "end"}));
  EXPECT_EQ(receiver.HandlePending(), 0);
  EXPECT_EQ(receiver.HandleTimeoutUs(1000), 0);

  order.clear();
  ASSERT_TRUE(publisher.Publish(kRunEndChannel, end));
  ASSERT_TRUE(publisher.Publish(kStepChannel, Step(3)));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(receiver.HandleTimeoutUs(0), 1);
  EXPECT_EQ(receiver.HandleTimeout(0), 1);
  EXPECT_EQ(receiver.HandleTimeout(0), 0);
  EXPECT_EQ(order, (std::vector<std::string>{"step", "end"}));
}

// A real-time process's LCM receive thread carries no control message
// once the control path is read directly: it goes back to SCHED_OTHER,
// while the caller keeps its SCHED_FIFO.
TEST_F(DirectReceiveTest, TheReceiveThreadOfARealtimeProcessIsLowered) {
  std::thread process([] {
    sched_param fifo{};
    fifo.sched_priority = 1;
    if (sched_setscheduler(0, SCHED_FIFO, &fifo) != 0) {
      GTEST_SKIP() << "SCHED_FIFO refused (needs root or CAP_SYS_NICE)";
    }
    LcmBus bus(kUrl);
    bus.SubscribeDirect<step_t>(kStepChannel,
                                [](const step_t&, const std::string&) {});
    bus.Subscribe<run_end_t>(kRunEndChannel,
                             [](const run_end_t&, const std::string&) {});
    const pid_t lcm_thread = bus.receive_thread();
    ASSERT_NE(lcm_thread, 0);
    const std::vector<pid_t> threads = ProcessThreads();
    EXPECT_NE(std::find(threads.begin(), threads.end(), lcm_thread),
              threads.end());
    EXPECT_NE(lcm_thread, static_cast<pid_t>(syscall(SYS_gettid)));
    // Started by a SCHED_FIFO thread, it was SCHED_FIFO.
    EXPECT_EQ(sched_getscheduler(lcm_thread), SCHED_FIFO);
    EXPECT_EQ(ConfigureRealtimeReceive(&bus, /*realtime_priority=*/false),
              "direct receive: on (HBF_STEP)");
    EXPECT_EQ(sched_getscheduler(lcm_thread), SCHED_FIFO);
    EXPECT_EQ(ConfigureRealtimeReceive(&bus, true),
              "direct receive: on (HBF_STEP); LCM's receive thread (no "
              "control message passes it) SCHED_OTHER: granted");
    EXPECT_EQ(sched_getscheduler(lcm_thread), SCHED_OTHER);
    EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);
  });
  process.join();
}

// Within a real-time step only the control path wakes the caller: what
// LCM has waits for the next other Handle*() call.
TEST_F(DirectReceiveTest, AControlWaitIsEndedByTheDirectSocketOnly) {
  LcmBus receiver(kUrl);
  std::vector<std::string> order;
  SubscribeStepsAndEnds(&receiver, &order);
  ASSERT_TRUE(receiver.direct_receive_active());
  LcmBus publisher(kUrl);
  run_end_t end{};
  end.run_id = 1;
  end.reason = "a test";
  ASSERT_TRUE(publisher.Publish(kRunEndChannel, end));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const int64_t start = MonotonicMicros();
  EXPECT_EQ(receiver.HandleControlTimeoutUs(50'000), 0);
  EXPECT_GE(MonotonicMicros() - start, 45'000) << "woken by LCM's queue";
  EXPECT_TRUE(order.empty());
  ASSERT_TRUE(publisher.Publish(kStepChannel, Step(0)));
  EXPECT_EQ(receiver.HandleControlTimeoutUs(1'000'000), 1);
  EXPECT_EQ(order, (std::vector<std::string>{"step"}));
  EXPECT_EQ(receiver.HandlePending(), 1);
  EXPECT_EQ(order, (std::vector<std::string>{"step", "end"}));
}

TEST_F(DirectReceiveTest, TwoBusesOfAProcessEachGetEveryMessage) {
  LcmBus first(kUrl);
  LcmBus second(kUrl);
  int first_got = 0;
  int second_got = 0;
  first.SubscribeDirect<step_t>(
      kStepChannel, [&](const step_t&, const std::string&) { ++first_got; });
  second.SubscribeDirect<step_t>(
      kStepChannel, [&](const step_t&, const std::string&) { ++second_got; });
  ASSERT_TRUE(first.direct_receive_active());
  ASSERT_TRUE(second.direct_receive_active());
  LcmBus publisher(kUrl);
  for (int i = 0; i < 20; ++i)
    ASSERT_TRUE(publisher.Publish(kStepChannel, Step(i)));
  DispatchUntil(first, [&] { return first_got == 20; });
  DispatchUntil(second, [&] { return second_got == 20; });
  EXPECT_EQ(first_got, 20);
  EXPECT_EQ(second_got, 20);
}

// The kernel filter keeps other channels and other datagrams off the
// direct socket; garbage on its own channel is counted, not passed on.
TEST_F(DirectReceiveTest, OnlyItsChannelsAndGarbageCounted) {
  LcmBus receiver(kUrl);
  std::vector<std::string> channels;
  receiver.SubscribeDirect<step_t>(
      "HBF_DIRECT_.*",
      [&](const step_t&, const std::string& ch) { channels.push_back(ch); });
  ASSERT_TRUE(receiver.direct_receive_active());
  EXPECT_EQ(receiver.direct_receive_status(),
            "direct receive: on (HBF_DIRECT_*)");
  LcmBus publisher(kUrl);
  ASSERT_TRUE(publisher.Publish("HBF_OTHER", Step(0)));
  ASSERT_TRUE(publisher.Publish("HBF_DIRECT", Step(1)));
  SendRaw({'n', 'o', 't', ' ', 'L', 'C', 'M'});
  SendRaw(ShortLcmDatagram("HBF_DIRECT_GARBAGE", {1, 2, 3, 4, 5, 6, 7, 8, 9}));
  ASSERT_TRUE(publisher.Publish("HBF_DIRECT_02", Step(2)));
  DispatchUntil(receiver, [&] { return !channels.empty(); });
  receiver.HandlePending();
  ASSERT_EQ(channels.size(), 1u);
  EXPECT_EQ(channels[0], "HBF_DIRECT_02");
  EXPECT_EQ(receiver.counters().decode_errors.load(), 1);
}

// The widest step the protocol accepts (4 KB) is still one datagram: LCM
// 1.3.1 fragments only above 65 499 bytes with the channel name.
TEST_F(DirectReceiveTest, TheWidestStepArrives) {
  LcmBus receiver(kUrl);
  size_t width = 0;
  receiver.SubscribeDirect<step_t>(kStepChannel,
                                   [&](const step_t& s, const std::string&) {
                                     width = s.observation.size();
                                   });
  ASSERT_TRUE(receiver.direct_receive_active());
  step_t wide = Step(0);
  wide.observation_dim = kMaxObservationDim;
  wide.state_dim = kMaxStateDim;
  wide.prev_observation.assign(kMaxObservationDim, 0.5f);
  wide.observation.assign(kMaxObservationDim, 0.25f);
  wide.state.assign(kMaxStateDim, 1.0);
  ASSERT_GT(wide.getEncodedSize(), 4000);
  LcmBus publisher(kUrl);
  ASSERT_TRUE(publisher.Publish(kStepChannel, wide));
  DispatchUntil(receiver, [&] { return width > 0; });
  EXPECT_EQ(width, static_cast<size_t>(kMaxObservationDim));
  EXPECT_EQ(receiver.counters().decode_errors.load(), 0);
}

TEST_F(DirectReceiveTest, HandlerErrorReachesTheCaller) {
  LcmBus receiver(kUrl);
  std::vector<int64_t> handled;
  receiver.SubscribeDirect<step_t>(kStepChannel,
                                   [&](const step_t& s, const std::string&) {
                                     if (s.step == 0)
                                       throw std::runtime_error("cannot write");
                                     handled.push_back(s.step);
                                   });
  LcmBus publisher(kUrl);
  ASSERT_TRUE(publisher.Publish(kStepChannel, Step(0)));
  ASSERT_TRUE(publisher.Publish(kStepChannel, Step(1)));
  int thrown = 0;
  const int64_t deadline = MonotonicMicros() + 5'000'000;
  while (handled.empty() && MonotonicMicros() < deadline) {
    try {
      receiver.HandleTimeout(50);
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "cannot write");
      ++thrown;
    }
  }
  EXPECT_EQ(thrown, 1);
  EXPECT_EQ(handled, std::vector<int64_t>{1});
}

// Each way it falls back still delivers every message, through LCM.
void ExpectDeliveredThroughLcm(const std::string& pattern,
                               const std::string& status) {
  LcmBus receiver(kUrl);
  int got = 0;
  receiver.SubscribeDirect<step_t>(
      pattern, [&](const step_t&, const std::string&) { ++got; });
  EXPECT_FALSE(receiver.direct_receive_active()) << pattern;
  EXPECT_EQ(receiver.direct_receive_status(), status);
  EXPECT_EQ(UdpSocketsBoundTo(kPort).size(), 1u) << "LCM's socket only";
  LcmBus publisher(kUrl);
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(publisher.Publish(kStepChannel, Step(i)));
  }
  DispatchUntil(receiver, [&] { return got == 10; });
  EXPECT_EQ(got, 10) << pattern;
}

TEST_F(DirectReceiveTest, SwitchedOffByTheEnvironment) {
  setenv("HBF_DIRECT_RECEIVE", "0", 1);
  ExpectDeliveredThroughLcm(kStepChannel,
                            "direct receive: off (HBF_DIRECT_RECEIVE=0)");
  unsetenv("HBF_DIRECT_RECEIVE");
  setenv("HBF_KERNEL_FILTER", "0", 1);
  ExpectDeliveredThroughLcm(kStepChannel,
                            "direct receive: off (HBF_KERNEL_FILTER=0)");
}

TEST_F(DirectReceiveTest, APatternTheFilterCannotExpressGoesThroughLcm) {
  ExpectDeliveredThroughLcm("HBF_(STEP|ACTION)",
                            "direct receive: off ('HBF_(STEP|ACTION)' is not "
                            "a channel or a prefix of channels)");
  ExpectDeliveredThroughLcm(
      ".*",
      "direct receive: off ('.*' is not a channel or a prefix of "
      "channels)");
}

TEST_F(DirectReceiveTest, NotUdpmMeansLcm) {
  LcmBus receiver("memq://");
  int got = 0;
  receiver.SubscribeDirect<step_t>(
      kStepChannel, [&](const step_t&, const std::string&) { ++got; });
  EXPECT_FALSE(receiver.direct_receive_active());
  EXPECT_EQ(receiver.direct_receive_status(),
            "direct receive: off (not a udpm bus)");
  ASSERT_TRUE(receiver.Publish(kStepChannel, Step(0)));
  DispatchUntil(receiver, [&] { return got == 1; });
  EXPECT_EQ(got, 1);
}

}  // namespace
}  // namespace hbf
