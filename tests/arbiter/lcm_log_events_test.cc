#include "arbiter/lcm_log_events.h"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/message_auth.h"
#include "hbf/proposal_t.hpp"

namespace hbf {
namespace {

std::string TempPath(const std::string& name) {
  return testing::TempDir() + "hbf_log_events_" + name;
}

// Writes three proposals on HBF_PROPOSAL_0<i>, steps 10, 11, 12.
void WriteThreeEvents(const std::string& path) {
  lcm::LogFile log(path, "w");
  ASSERT_TRUE(log.good());
  for (int i = 0; i < 3; ++i) {
    proposal_t p{};
    p.run_id = 5;
    p.step = 10 + i;
    p.member = i;
    p.action_dim = 1;
    p.action = {0.5f};
    std::vector<uint8_t> buf(p.getEncodedSize());
    ASSERT_GE(p.encode(buf.data(), 0, static_cast<int>(buf.size())), 0);
    lcm::LogEvent e;
    e.timestamp = 100 + i;
    e.channel = "HBF_PROPOSAL_0" + std::to_string(i);
    e.datalen = static_cast<int32_t>(buf.size());
    e.data = buf.data();
    ASSERT_EQ(log.writeEvent(&e), 0);
  }
}

// An event of `channel` with `bytes` as its payload, to `log`.
void WriteEvent(lcm::LogFile* log, const std::string& channel,
                std::vector<uint8_t> bytes) {
  lcm::LogEvent e;
  e.timestamp = 100;
  e.channel = channel;
  e.datalen = static_cast<int32_t>(bytes.size());
  e.data = bytes.data();
  ASSERT_EQ(log->writeEvent(&e), 0);
}

std::vector<uint8_t> Proposal(int64_t step) {
  proposal_t p{};
  p.run_id = 5;
  p.step = step;
  p.member = 1;
  p.action_dim = 1;
  p.action = {0.25f};
  std::vector<uint8_t> buf(p.getEncodedSize());
  p.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

RunKey Key(uint8_t first) {
  RunKey key{};
  for (size_t i = 0; i < key.size(); ++i) {
    key[i] = static_cast<uint8_t>(first + i);
  }
  return key;
}

// An authenticated log as hbf-logger records one without the key: events
// with their trailers (steps 1-4 signed by one sender), LCM's unsigned self
// test, and then what the run's processes refused: step 3 again (a
// replay), step 5 with one byte changed, step 6 without a trailer and step
// 7 signed with another key.
void WriteSignedLog(const std::string& path) {
  lcm::LogFile log(path, "w");
  ASSERT_TRUE(log.good());
  MessageSigner signer(Key(1), 77);
  MessageSigner stranger(Key(100), 78);
  WriteEvent(&log, kLcmSelfTestChannel, {'l', 'c', 'm'});
  std::vector<uint8_t> third;
  for (int64_t step = 1; step <= 5; ++step) {
    std::vector<uint8_t> bytes = Proposal(step);
    signer.Sign("HBF_PROPOSAL_01", &bytes);
    if (step == 3) third = bytes;
    if (step == 5) bytes[20] ^= 1;
    WriteEvent(&log, "HBF_PROPOSAL_01", bytes);
  }
  WriteEvent(&log, "HBF_PROPOSAL_01", third);
  WriteEvent(&log, "HBF_PROPOSAL_01", Proposal(6));
  std::vector<uint8_t> seventh = Proposal(7);
  stranger.Sign("HBF_PROPOSAL_01", &seventh);
  WriteEvent(&log, "HBF_PROPOSAL_01", seventh);
}

TEST(LcmLogEventsTest, WithAKeyOnlyAuthenticEventsAreVisitedWithoutTrailers) {
  const std::string path = TempPath("signed.lcmlog");
  WriteSignedLog(path);
  const RunKey key = Key(1);
  LogAuth auth;
  auth.key = &key;
  std::vector<int64_t> steps;
  for (int pass = 0; pass < 2; ++pass) {  // every pass finds the same
    steps.clear();
    const LogExtent extent = ForEachLogEvent(
        path,
        [&](const lcm::LogEvent& e) {
          EXPECT_EQ(e.datalen, static_cast<int32_t>(Proposal(1).size()));
          proposal_t p{};
          DecodeLogEvent(path, e, &p);
          steps.push_back(p.step);
          return true;
        },
        &auth);
    EXPECT_EQ(extent.events, 9);
    EXPECT_EQ(steps, (std::vector<int64_t>{1, 2, 3, 4}));
    EXPECT_EQ(auth.verified, 4);
    EXPECT_EQ(auth.replayed, 1);
    EXPECT_EQ(auth.bad_mac, 2);  // step 5 changed, step 7 another key's
    EXPECT_EQ(auth.no_trailer, 1);
    EXPECT_EQ(auth.self_test, 1);
    EXPECT_EQ(auth.refused(), 4);
  }
  const std::string text = DescribeLogAuth(auth);
  EXPECT_NE(text.find("authentication: 4 events verified, 4 refused (1 "
                      "without a trailer, 2 with a MAC that is not the "
                      "key's, 1 replayed), 1 LCM self-test event skipped; "
                      "first refused: event 5 on HBF_PROPOSAL_01"),
            std::string::npos)
      << text;
  EXPECT_NO_THROW(RequireSomeVerified(path, auth));
}

TEST(LcmLogEventsTest, WithoutAKeyEveryEventIsVisitedAndTrailersCounted) {
  const std::string path = TempPath("signed_nokey.lcmlog");
  WriteSignedLog(path);
  LogAuth auth;
  int visited = 0;
  ForEachLogEvent(
      path,
      [&](const lcm::LogEvent& e) {
        if (IsProposalChannel(e.channel)) {
          proposal_t p{};
          DecodeLogEvent(path, e, &p);  // the decoder ignores a trailer
        }
        ++visited;
        return true;
      },
      &auth);
  EXPECT_EQ(visited, 9);
  EXPECT_EQ(auth.unverified, 7);
  EXPECT_EQ(auth.verified, 0);
  EXPECT_EQ(DescribeLogAuth(auth),
            "7 events carry an authentication trailer; none was verified (no "
            "key given)");
  // A log without trailers read without a key: nothing to say.
  const std::string plain = TempPath("plain.lcmlog");
  WriteThreeEvents(plain);
  ForEachLogEvent(
      plain, [](const lcm::LogEvent&) { return true; }, &auth);
  EXPECT_EQ(DescribeLogAuth(auth), "");
}

TEST(LcmLogEventsTest, NotOneVerifiedEventIsAnErrorNamingTheCause) {
  const std::string signed_log = TempPath("signed_wrongkey.lcmlog");
  WriteSignedLog(signed_log);
  const std::string plain = TempPath("plain_key.lcmlog");
  WriteThreeEvents(plain);
  const RunKey wrong = Key(50);
  for (const auto& [path, cause] :
       {std::pair<std::string, std::string>{signed_log, "another key"},
        {plain, "recorded in a run without a key"}}) {
    LogAuth auth;
    auth.key = &wrong;
    int visited = 0;
    ForEachLogEvent(
        path,
        [&](const lcm::LogEvent&) {
          ++visited;
          return true;
        },
        &auth);
    EXPECT_EQ(visited, 0);
    try {
      RequireSomeVerified(path, auth);
      FAIL() << "no error for " << path;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path + ": not one event verifies with the key"),
                std::string::npos)
          << what;
      EXPECT_NE(what.find(cause), std::string::npos) << what;
    }
  }
}

TEST(LcmLogEventsTest, VisitsEveryEventInOrderAndStopsEarly) {
  const std::string path = TempPath("three.lcmlog");
  WriteThreeEvents(path);
  std::vector<int64_t> steps;
  ForEachLogEvent(path, [&](const lcm::LogEvent& e) {
    EXPECT_TRUE(IsProposalChannel(e.channel));
    proposal_t p{};
    DecodeLogEvent(path, e, &p);
    steps.push_back(p.step);
    return true;
  });
  EXPECT_EQ(steps, (std::vector<int64_t>{10, 11, 12}));
  int visited = 0;
  ForEachLogEvent(path, [&](const lcm::LogEvent&) { return ++visited < 2; });
  EXPECT_EQ(visited, 2);
  EXPECT_FALSE(IsProposalChannel("HBF_ACTION"));
  EXPECT_FALSE(IsProposalChannel("HBF_PROPOSAL"));
}

// LCM 1.3.1's reader allocates an event's payload length + 1 bytes in int32
// and reads into it unchecked: 2^31 - 1 crashed it. An event whose lengths
// do not fit in the file ends the whole events instead.
TEST(LcmLogEventsTest, AnEventLongerThanTheFileEndsTheWholeEvents) {
  const std::string path = TempPath("forged.lcmlog");
  WriteThreeEvents(path);
  const LogExtent three =
      ForEachLogEvent(path, [](const lcm::LogEvent&) { return true; });
  for (const uint32_t data_bytes : {0x7fffffffu, 0x80000000u, 1u << 28}) {
    for (const uint32_t channel_bytes : {7u, 0u, 5000u, 0xffffffffu}) {
      {
        std::ofstream out(path, std::ios::binary | std::ios::app);
        const unsigned char header[28] = {
            0xED,
            0xA1,
            0xDA,
            0x01,
            0,
            0,
            0,
            0,
            0,
            0,
            0,
            3,
            0,
            0,
            0,
            0,
            0,
            0,
            0,
            0,
            static_cast<unsigned char>(channel_bytes >> 24),
            static_cast<unsigned char>(channel_bytes >> 16),
            static_cast<unsigned char>(channel_bytes >> 8),
            static_cast<unsigned char>(channel_bytes),
            static_cast<unsigned char>(data_bytes >> 24),
            static_cast<unsigned char>(data_bytes >> 16),
            static_cast<unsigned char>(data_bytes >> 8),
            static_cast<unsigned char>(data_bytes)};
        out.write(reinterpret_cast<const char*>(header), sizeof(header));
        out << "HBF_RUN and a few bytes, far fewer than it says";
      }
      int visited = 0;
      const LogExtent extent = ForEachLogEvent(path, [&](const lcm::LogEvent&) {
        ++visited;
        return true;
      });
      EXPECT_EQ(visited, 3) << data_bytes << " " << channel_bytes;
      EXPECT_TRUE(extent.cut());
      EXPECT_EQ(extent.whole_bytes, three.whole_bytes);
      WriteThreeEvents(path);
    }
  }
}

TEST(LcmLogEventsTest, ACutLogYieldsItsWholeEventsAndSaysWhereItWasCut) {
  const std::string path = TempPath("cut.lcmlog");
  WriteThreeEvents(path);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)),
                          std::istreambuf_iterator<char>());
  const LogExtent whole =
      ForEachLogEvent(path, [](const lcm::LogEvent&) { return true; });
  EXPECT_FALSE(whole.cut());
  EXPECT_EQ(whole.events, 3);
  EXPECT_EQ(whole.whole_bytes, static_cast<int64_t>(bytes.size()));
  // A logger killed in the middle of writing its third event.
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() - 3);
  std::vector<int64_t> steps;
  const LogExtent cut = ForEachLogEvent(path, [&](const lcm::LogEvent& e) {
    proposal_t p{};
    DecodeLogEvent(path, e, &p);
    steps.push_back(p.step);
    return true;
  });
  EXPECT_EQ(steps, (std::vector<int64_t>{10, 11}));
  EXPECT_TRUE(cut.cut());
  EXPECT_EQ(cut.file_bytes, static_cast<int64_t>(bytes.size()) - 3);
  const std::string warning = CutWarning(path, cut);
  EXPECT_NE(warning.find(path + ": only 2 whole events ("), std::string::npos)
      << warning;
  // Stopping early is no cut.
  EXPECT_FALSE(
      ForEachLogEvent(path, [](const lcm::LogEvent&) { return false; }).cut());
}

TEST(LcmLogEventsTest, AMissingFileThrowsNamingIt) {
  const std::string path = TempPath("none.lcmlog");
  try {
    ForEachLogEvent(path, [](const lcm::LogEvent&) { return true; });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hbf
