// Tests common/channel_filter.cc: the channel matches it can express, and,
// over real UDP multicast inside the test's private network namespace
// (hbf_test NETNS), that the kernel drops what a bus did not subscribe to
// and passes everything it did.
#include "common/channel_filter.h"

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/channels.h"
#include "common/clock.h"
#include "common/lcm_bus.h"
#include "hbf/proposal_t.hpp"
#include "hbf/step_t.hpp"
#include "tests/common/raw_datagram.h"

namespace hbf {
namespace {

constexpr int kPort = 7673;
constexpr const char* kUrl = "udpm://239.255.76.67:7673?ttl=0";

TEST(ChannelMatchTest, LiteralsAndPrefixes) {
  const std::optional<ChannelMatch> exact = ChannelMatchOf("HBF_STEP");
  ASSERT_TRUE(exact.has_value());
  EXPECT_EQ(exact->literal, "HBF_STEP");
  EXPECT_FALSE(exact->prefix);
  const std::optional<ChannelMatch> prefix = ChannelMatchOf("HBF_PROPOSAL_.*");
  ASSERT_TRUE(prefix.has_value());
  EXPECT_EQ(prefix->literal, "HBF_PROPOSAL_");
  EXPECT_TRUE(prefix->prefix);
  const std::optional<ChannelMatch> everything = ChannelMatchOf(".*");
  ASSERT_TRUE(everything.has_value());
  EXPECT_EQ(everything->literal, "");
  EXPECT_TRUE(everything->prefix);
  EXPECT_FALSE(ChannelMatchOf("").has_value());
  EXPECT_FALSE(ChannelMatchOf("HBF_(A|B)").has_value());
  EXPECT_FALSE(ChannelMatchOf("HBF_A.").has_value());
  EXPECT_FALSE(ChannelMatchOf("HBF_[0-9]+").has_value());
  EXPECT_FALSE(ChannelMatchOf(std::string(64, 'A')).has_value());
}

// The `drops` column of /proc/net/udp for socket `fd`: datagrams the
// kernel did not queue on it (filtered out, or a full buffer).
long SocketDrops(int fd) {
  struct stat info {};
  if (fstat(fd, &info) != 0) return -1;
  std::ifstream table("/proc/self/net/udp");
  std::string line;
  std::getline(table, line);  // header
  while (std::getline(table, line)) {
    std::istringstream fields(line);
    std::vector<std::string> columns;
    std::string column;
    while (fields >> column) columns.push_back(column);
    if (columns.size() >= 13 && columns[9] == std::to_string(info.st_ino)) {
      return std::stol(columns.back());
    }
  }
  return -1;
}

proposal_t Proposal(int step) {
  proposal_t p{};
  p.utime = WallMicros();
  p.run_id = 1;
  p.step = step;
  p.member = 3;
  p.action_dim = 1;
  p.action.assign(1, 0.25f);
  return p;
}

// Dispatches on `bus` until `done()` or 5 s pass.
template <class Done>
void DispatchUntil(LcmBus& bus, Done done) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    bus.HandleTimeout(50);
  }
}

// The one socket bound to the test port: the receiving bus's (publishers
// never subscribe, so their sockets are not bound to it).
int ReceiveSocket() {
  const std::vector<int> fds = UdpSocketsBoundTo(kPort);
  EXPECT_EQ(fds.size(), 1u);
  return fds.empty() ? -1 : fds[0];
}

// Publishes the same mix of wanted and unwanted traffic; returns how many
// datagrams were on channels the receiver of the tests did not subscribe to.
int PublishMix(LcmBus& publisher) {
  int unwanted = 0;
  for (int i = 0; i < 100; ++i) {
    // Wanted: the exact channel and two names under the prefix.
    EXPECT_TRUE(publisher.Publish("HBF_WANTED", Proposal(i)));
    EXPECT_TRUE(publisher.Publish("HBF_PROPOSAL_03", Proposal(i)));
    EXPECT_TRUE(publisher.Publish("HBF_PROPOSAL_", Proposal(i)));
    // Unwanted: longer and shorter than the exact name, other channels.
    EXPECT_TRUE(publisher.Publish("HBF_WANTEDX", Proposal(i)));
    EXPECT_TRUE(publisher.Publish("HBF_WANTE", Proposal(i)));
    EXPECT_TRUE(publisher.Publish("HBF_PROPOSAL", Proposal(i)));
    EXPECT_TRUE(publisher.Publish("HBF_ACTION", Proposal(i)));
    unwanted += 4;
    // Keep well inside the receive buffer: drops must come from the filter.
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return unwanted;
}

struct Received {
  int wanted = 0;
  int prefixed = 0;
  int other = 0;
};

// Dispatches until the mix's wanted messages arrived and checks them all.
void ExpectEveryWantedMessage(LcmBus& receiver, const Received& got) {
  DispatchUntil(receiver,
                [&] { return got.wanted == 100 && got.prefixed == 200; });
  EXPECT_EQ(got.wanted, 100);
  EXPECT_EQ(got.prefixed, 200);
  EXPECT_EQ(got.other, 0);
}

void SubscribeReceiver(LcmBus& bus, Received& got) {
  bus.Subscribe<proposal_t>(
      "HBF_WANTED",
      [&](const proposal_t&, const std::string&) { got.wanted++; });
  bus.Subscribe<proposal_t>("HBF_PROPOSAL_.*",
                            [&](const proposal_t&, const std::string& ch) {
                              if (ch.rfind("HBF_PROPOSAL_", 0) == 0) {
                                got.prefixed++;
                              } else {
                                got.other++;
                              }
                            });
}

// A bus subscribed to the mix's wanted channels, and the kernel's drop count
// of its socket from StartCounting() on.
struct Receiver {
  Receiver() : bus(kUrl) { SubscribeReceiver(bus, got); }
  void StartCounting() {
    fd = ReceiveSocket();
    drops_before = SocketDrops(fd);
  }
  long NewDrops() const { return SocketDrops(fd) - drops_before; }

  LcmBus bus;
  Received got;
  int fd = -1;
  long drops_before = -1;
};

TEST(ChannelFilterUdpmTest, KernelDropsOnlyUnsubscribedChannels) {
  unsetenv("HBF_KERNEL_FILTER");
  Receiver receiver;
  ASSERT_TRUE(receiver.bus.kernel_filter_active());
  receiver.StartCounting();
  ASSERT_GE(receiver.fd, 0);
  ASSERT_GE(receiver.drops_before, 0);

  LcmBus publisher(kUrl);
  const int unwanted = PublishMix(publisher);
  // A datagram that is not LCM passes the filter (LCM ignores it).
  const std::string junk = "not an LCM datagram";
  ASSERT_GT(SendToGroup(kPort, std::vector<uint8_t>(junk.begin(), junk.end())),
            0);

  ExpectEveryWantedMessage(receiver.bus, receiver.got);
  EXPECT_EQ(receiver.bus.counters().decode_errors.load(), 0);
  // Exactly the unwanted datagrams were dropped in the kernel.
  EXPECT_EQ(receiver.NewDrops(), unwanted);
}

TEST(ChannelFilterUdpmTest, LargeMessageOnSubscribedChannelArrives) {
  unsetenv("HBF_KERNEL_FILTER");
  LcmBus receiver(kUrl);
  int steps = 0;
  size_t width = 0;
  receiver.Subscribe<step_t>("HBF_STEP",
                             [&](const step_t& s, const std::string&) {
                               steps++;
                               width = s.observation.size();
                             });
  ASSERT_TRUE(receiver.kernel_filter_active());
  LcmBus publisher(kUrl);
  step_t big{};
  big.run_id = 1;
  // The widest step the protocol accepts, 4 KB: one LCM datagram (LCM
  // 1.3.1 splits only above 65 499 bytes), fragmented by IP on the wire.
  big.observation_dim = kMaxObservationDim;
  big.state_dim = kMaxStateDim;
  big.action_dim = 1;
  big.prev_observation.assign(kMaxObservationDim, 0.5f);
  big.prev_action.assign(1, 0.0f);
  big.observation.assign(kMaxObservationDim, 0.25f);
  big.state.assign(kMaxStateDim, 1.0);
  ASSERT_GT(big.getEncodedSize(), 1400);
  ASSERT_TRUE(publisher.Publish("HBF_STEP", big));
  DispatchUntil(receiver, [&] { return steps == 1; });
  EXPECT_EQ(steps, 1);
  EXPECT_EQ(width, static_cast<size_t>(kMaxObservationDim));
}

TEST(ChannelFilterUdpmTest, SwitchedOffByTheEnvironment) {
  setenv("HBF_KERNEL_FILTER", "0", 1);
  Receiver receiver;
  EXPECT_FALSE(receiver.bus.kernel_filter_active());
  receiver.StartCounting();
  ASSERT_GE(receiver.fd, 0);
  LcmBus publisher(kUrl);
  PublishMix(publisher);
  ExpectEveryWantedMessage(receiver.bus, receiver.got);
  EXPECT_EQ(receiver.NewDrops(), 0);
  unsetenv("HBF_KERNEL_FILTER");
}

TEST(ChannelFilterUdpmTest, RawSubscriptionToEverythingRemovesTheFilter) {
  unsetenv("HBF_KERNEL_FILTER");
  Receiver receiver;
  ASSERT_TRUE(receiver.bus.kernel_filter_active());
  int raw_seen = 0;
  receiver.bus.SubscribeRaw(
      ".*", [&](const lcm::ReceiveBuffer&, const std::string&) { raw_seen++; });
  EXPECT_FALSE(receiver.bus.kernel_filter_active());
  receiver.StartCounting();
  ASSERT_GE(receiver.fd, 0);
  LcmBus publisher(kUrl);
  PublishMix(publisher);
  DispatchUntil(receiver.bus, [&] { return raw_seen == 700; });
  EXPECT_EQ(raw_seen, 700);  // every datagram of the mix
  EXPECT_EQ(receiver.NewDrops(), 0);
}

}  // namespace
}  // namespace hbf
