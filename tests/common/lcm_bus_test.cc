// Tests common/lcm_bus.cc over the in-process transport (memq://).
#include "common/lcm_bus.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/channels.h"
#include "common/sequence_tracker.h"
#include "hbf/proposal_t.hpp"
#include "hbf/run_announce_t.hpp"
#include "hbf/step_t.hpp"
#include "tests/common/wire_samples.h"

namespace hbf {
namespace {

proposal_t MakeProposal(int64_t run_id, int64_t step, int member) {
  proposal_t p{};
  p.utime = 1;
  p.run_id = run_id;
  p.step = step;
  p.member = member;
  p.test = false;
  p.action_dim = 2;
  p.action = {0.5f, -0.25f};
  p.compute_us = 10;
  return p;
}

void Drain(LcmBus* bus) {
  while (bus->HandleTimeout(0) > 0) {
  }
}

TEST(LcmBusTest, TypedPublishSubscribeOverMemq) {
  LcmBus bus("memq://");
  std::vector<proposal_t> got;
  std::vector<std::string> channels;
  bus.Subscribe<proposal_t>(kProposalChannelPattern,
                            [&](const proposal_t& p, const std::string& c) {
                              got.push_back(p);
                              channels.push_back(c);
                            });
  for (int m = 0; m < 16; ++m) {
    ASSERT_TRUE(bus.Publish(ProposalChannel(m), MakeProposal(7, 3, m)));
  }
  Drain(&bus);
  ASSERT_EQ(got.size(), 16u);
  EXPECT_EQ(channels[12], "HBF_PROPOSAL_12");
  EXPECT_EQ(got[12].member, 12);
  EXPECT_EQ(got[12].action, (std::vector<float>{0.5f, -0.25f}));
  EXPECT_EQ(bus.counters().delivered, 16);
}

TEST(LcmBusTest, MoreThanLcmsDefaultQueueIsNotDropped) {
  // LCM 1.3.1 keeps ~30 messages per subscription by default and drops the
  // newest; the bus makes queues unbounded.
  LcmBus bus("memq://");
  int count = 0;
  bus.Subscribe<proposal_t>(
      kProposalChannelPattern,
      [&](const proposal_t&, const std::string&) { ++count; });
  for (int i = 0; i < 500; ++i) {
    bus.Publish(ProposalChannel(i % 16), MakeProposal(1, i, i % 16));
  }
  Drain(&bus);
  EXPECT_EQ(count, 500);
}

TEST(LcmBusTest, ForeignRunIsCountedAndIgnored) {
  LcmBus bus("memq://");
  bus.SetRunFilter(42);
  int count = 0;
  bus.Subscribe<proposal_t>(kProposalChannelPattern,
                            [&](const proposal_t& p, const std::string&) {
                              EXPECT_EQ(p.run_id, 42);
                              ++count;
                            });
  bus.Publish(ProposalChannel(0), MakeProposal(42, 0, 0));
  bus.Publish(ProposalChannel(0), MakeProposal(43, 0, 0));
  bus.Publish(ProposalChannel(1), MakeProposal(42, 0, 1));
  Drain(&bus);
  EXPECT_EQ(count, 2);
  EXPECT_EQ(bus.counters().foreign_run, 1);
}

TEST(LcmBusTest, GarbageDatagramIsCountedNotFatal) {
  LcmBus bus("memq://");
  int count = 0;
  bus.Subscribe<proposal_t>(
      kProposalChannelPattern,
      [&](const proposal_t&, const std::string&) { ++count; });
  // memq is per handle, so the garbage goes through the bus' own handle: a
  // message of another type on the subscribed channel does not decode.
  run_announce_t wrong_type{};
  wrong_type.env = "pendulum";
  wrong_type.action_dim = 0;
  bus.Publish(ProposalChannel(3), wrong_type);  // fingerprint mismatch
  bus.Publish(ProposalChannel(3), MakeProposal(1, 1, 3));
  Drain(&bus);
  EXPECT_EQ(count, 1);
  EXPECT_EQ(bus.counters().decode_errors, 1);
}

// The attack of issue 17: a 60-byte step_t whose observation_dim says 2^28.
// Of this run it is undecodable (refused on its raw bytes, before lcm-gen's
// decoder could allocate a gigabyte); of another run it is foreign, dropped
// before any decoding. Real steps still arrive.
TEST(LcmBusTest, ForgedLengthsAreRefusedBeforeDecoding) {
  LcmBus bus("memq://");
  bus.SetRunFilter(42);
  int count = 0;
  bus.Subscribe<step_t>(kStepChannel,
                        [&](const step_t&, const std::string&) { ++count; });
  const WireLayout& layout = WireRules<step_t>::Layout();
  Rng rng(3);
  int dim = -1;
  for (size_t i = 0; i < layout.num_fields; ++i) {
    if (std::string(layout.fields[i].name) == "observation_dim") {
      dim = static_cast<int>(i);
    }
  }
  ASSERT_GE(dim, 0);
  for (const int64_t run : {42, 43}) {
    for (const int64_t length :
         {int64_t{1} << 28, int64_t{INT32_MAX}, int64_t{-1}}) {
      const std::vector<uint8_t> bytes = testing::WithLength(
          layout, testing::SampleEncoding(layout, &rng, run, true), dim,
          length);
      ASSERT_TRUE(bus.PublishRaw(kStepChannel, bytes.data(),
                                 static_cast<int>(bytes.size())));
    }
  }
  const std::vector<uint8_t> good = testing::SampleEncoding(layout, &rng, 42);
  bus.PublishRaw(kStepChannel, good.data(), static_cast<int>(good.size()));
  Drain(&bus);
  EXPECT_EQ(count, 1);
  EXPECT_EQ(bus.counters().decode_errors, 3);
  EXPECT_EQ(bus.counters().foreign_run, 3);
  EXPECT_EQ(bus.last_decode_error(),
            "HBF_STEP: step_t: observation_dim for prev_observation = -1 is "
            "negative");
}

TEST(LcmBusTest, HandlerExceptionIsRethrownFromHandleAndTheBusGoesOn) {
  // A handler that cannot write its file throws; the exception must not
  // unwind through LCM's C code but reach the caller of HandleTimeout.
  LcmBus bus("memq://");
  std::vector<int64_t> handled;
  bus.Subscribe<proposal_t>(kProposalChannelPattern,
                            [&](const proposal_t& p, const std::string&) {
                              if (p.step == 1) {
                                throw std::runtime_error(
                                    "cannot write 'x.csv': No space left on "
                                    "device");
                              }
                              handled.push_back(p.step);
                            });
  for (int step = 0; step < 4; ++step) {
    ASSERT_TRUE(bus.Publish(ProposalChannel(0), MakeProposal(1, step, 0)));
  }
  EXPECT_EQ(bus.HandleTimeout(0), 1);
  try {
    bus.HandlePending();
    FAIL() << "the handler's exception must reach the caller";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "cannot write 'x.csv': No space left on device");
  }
  EXPECT_EQ(handled, (std::vector<int64_t>{0}));
  // The caller decides: LCM's state is intact, the rest still arrives.
  Drain(&bus);
  EXPECT_EQ(handled, (std::vector<int64_t>{0, 2, 3}));
  ASSERT_TRUE(bus.Publish(ProposalChannel(0), MakeProposal(1, 4, 0)));
  Drain(&bus);
  EXPECT_EQ(handled, (std::vector<int64_t>{0, 2, 3, 4}));
}

}  // namespace
}  // namespace hbf
