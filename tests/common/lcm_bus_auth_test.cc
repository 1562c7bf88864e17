// Tests LcmBus's authenticated traffic (common/lcm_bus.cc with
// common/message_auth.cc) over real UDP multicast, inside the private
// network namespace the test runs in (hbf_test NETNS).
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/clock.h"
#include "common/lcm_bus.h"
#include "hbf/proposal_t.hpp"

namespace hbf {
namespace {

constexpr const char* kUrl = "udpm://239.255.76.67:7674?ttl=0";

RunKey KeyOf(uint8_t first) {
  RunKey key{};
  for (size_t i = 0; i < key.size(); ++i) {
    key[i] = static_cast<uint8_t>(first + 11 * i);
  }
  return key;
}

proposal_t Proposal(int64_t step) {
  proposal_t p{};
  p.run_id = 7;
  p.step = step;
  p.member = 1;
  p.action_dim = 1;
  p.action = {0.5f};
  return p;
}

// Dispatches on every bus until `done` or 3 s.
template <class Done>
void Pump(const std::vector<LcmBus*>& buses, Done done) {
  const int64_t until = MonotonicMicros() + 3'000'000;
  while (!done() && MonotonicMicros() < until) {
    for (LcmBus* bus : buses) bus->HandleTimeout(5);
  }
  // Whatever is still in flight.
  for (int i = 0; i < 20; ++i) {
    for (LcmBus* bus : buses) bus->HandlePending();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

TEST(LcmBusAuthTest, OnlyMessagesSignedWithTheKeyAndNotReplayedArrive) {
  LcmBus receiver(kUrl), sender(kUrl), stranger(kUrl), wrong(kUrl),
      recorder(kUrl);
  receiver.SetRunKey(KeyOf(1));
  sender.SetRunKey(KeyOf(1));
  wrong.SetRunKey(KeyOf(2));
  // Two subscriptions of one channel: each message reaches both once (it
  // is verified once per dispatch, not taken for its own replay).
  std::vector<int64_t> first, second;
  receiver.Subscribe<proposal_t>(
      "HBF_PROPOSAL_01",
      [&](const proposal_t& p, const std::string&) { first.push_back(p.step); },
      false);
  receiver.Subscribe<proposal_t>(
      "HBF_PROPOSAL_.*",
      [&](const proposal_t& p, const std::string&) {
        second.push_back(p.step);
      },
      false);
  // An unkeyed recorder keeps the signed datagrams as they travel.
  std::vector<std::string> recorded;
  recorder.SubscribeRaw(
      "HBF_PROPOSAL_01", [&](const lcm::ReceiveBuffer& b, const std::string&) {
        recorded.emplace_back(static_cast<const char*>(b.data),
                              static_cast<size_t>(b.data_size));
      });
  for (int i = 0; i < 5; ++i)
    ASSERT_TRUE(sender.Publish("HBF_PROPOSAL_01", Proposal(i)));
  Pump({&receiver, &recorder},
       [&] { return first.size() == 5 && recorded.size() == 5; });
  EXPECT_EQ(first, (std::vector<int64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(second, first);
  EXPECT_EQ(receiver.counters().unauthenticated, 0);
  ASSERT_EQ(recorded.size(), 5u);
  // What travels is the message and a trailer: the recorder decodes it.
  proposal_t decoded{};
  const int used = decoded.decode(recorded[0].data(), 0,
                                  static_cast<int>(recorded[0].size()));
  EXPECT_EQ(used, decoded.getEncodedSize());
  EXPECT_EQ(decoded.step, 0);
  EXPECT_EQ(recorded[0].size(), decoded.getEncodedSize() + kAuthTrailerBytes);

  // Without a key, with a wrong key, and the recorded ones replayed.
  for (int i = 10; i < 13; ++i) {
    ASSERT_TRUE(stranger.Publish("HBF_PROPOSAL_01", Proposal(i)));
    ASSERT_TRUE(wrong.Publish("HBF_PROPOSAL_01", Proposal(i)));
  }
  for (const std::string& bytes : recorded) {
    ASSERT_TRUE(stranger.PublishRaw(
        "HBF_PROPOSAL_01", reinterpret_cast<const uint8_t*>(bytes.data()),
        static_cast<int>(bytes.size())));
  }
  // A recorded message on another channel: its MAC covers the channel.
  ASSERT_TRUE(stranger.PublishRaw(
      "HBF_PROPOSAL_02", reinterpret_cast<const uint8_t*>(recorded[0].data()),
      static_cast<int>(recorded[0].size())));
  Pump({&receiver}, [&] { return receiver.counters().unauthenticated >= 12; });
  EXPECT_EQ(receiver.counters().unauthenticated, 3 + 3 + 5 + 1);
  EXPECT_EQ(first.size(), 5u);
  EXPECT_EQ(second.size(), 5u);
  EXPECT_EQ(receiver.counters().decode_errors, 0);
  EXPECT_NE(receiver.last_auth_error().find("HBF_PROPOSAL_02: a MAC"),
            std::string::npos)
      << receiver.last_auth_error();

  // And the sender goes on being heard.
  ASSERT_TRUE(sender.Publish("HBF_PROPOSAL_01", Proposal(20)));
  Pump({&receiver}, [&] { return first.size() == 6; });
  ASSERT_EQ(first.size(), 6u);
  EXPECT_EQ(first.back(), 20);
}

TEST(LcmBusAuthTest, ABusWithoutAKeyAddsAndChecksNothing) {
  LcmBus receiver(kUrl), sender(kUrl);
  std::vector<std::string> raw;
  receiver.SubscribeRaw("HBF_PROPOSAL_01",
                        [&](const lcm::ReceiveBuffer& b, const std::string&) {
                          raw.emplace_back(static_cast<const char*>(b.data),
                                           static_cast<size_t>(b.data_size));
                        });
  const proposal_t p = Proposal(3);
  ASSERT_TRUE(sender.Publish("HBF_PROPOSAL_01", p));
  Pump({&receiver}, [&] { return raw.size() == 1; });
  ASSERT_EQ(raw.size(), 1u);
  std::vector<uint8_t> plain(static_cast<size_t>(p.getEncodedSize()));
  p.encode(plain.data(), 0, static_cast<int>(plain.size()));
  EXPECT_EQ(raw[0], std::string(plain.begin(), plain.end()));  // bit-identical
  EXPECT_FALSE(receiver.authenticated());
}

}  // namespace
}  // namespace hbf
