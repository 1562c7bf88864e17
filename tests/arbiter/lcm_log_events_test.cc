#include "arbiter/lcm_log_events.h"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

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
