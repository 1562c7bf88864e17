// Tests common/wire_check.cc with the layouts generated from lcmtypes/*.lcm
// (hbf/wire_rules.hpp): the layouts agree with lcm-gen's own decoder and
// encoder, every truncation and every forged length of every type is
// refused, and the run id is read where it is.
#include "common/wire_check.h"

#include <dirent.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hbf/wire_rules.hpp"
#include "tests/common/wire_samples.h"

namespace hbf {
namespace {

using testing::ForgedLengths;
using testing::LengthFields;
using testing::SampleEncoding;
using testing::WithLength;

// Calls `f(Msg*)` for every message type.
template <class F, class... T>
void ForEach(WireTypeList<T...>, F&& f) {
  (f(static_cast<T*>(nullptr)), ...);
}
template <class F>
void ForEachType(F&& f) {
  ForEach(AllWireTypes{}, f);
}

template <class Msg>
std::vector<uint8_t> Encode(const Msg& msg) {
  std::vector<uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

TEST(WireCheckTest, EveryLcmFileHasRules) {
  int files = 0;
  const std::string dir = std::string(HBF_SOURCE_DIR) + "/lcmtypes";
  DIR* d = opendir(dir.c_str());
  ASSERT_NE(d, nullptr);
  while (dirent* entry = readdir(d)) {
    const std::string name = entry->d_name;
    if (name.size() > 4 && name.substr(name.size() - 4) == ".lcm") ++files;
  }
  closedir(d);
  EXPECT_EQ(files, kNumWireTypes);
  int types = 0;
  ForEachType([&](auto* type) {
    using Msg = std::remove_pointer_t<decltype(type)>;
    const WireLayout& layout = WireRules<Msg>::Layout();
    EXPECT_EQ(std::string(layout.type_name), Msg::getTypeName());
    EXPECT_TRUE(layout.run_id_at_16) << layout.type_name;
    ++types;
  });
  EXPECT_EQ(types, kNumWireTypes);
}

// Random encodings built from the layout alone decode with lcm-gen's
// decoder to exactly their size and encode back to the same bytes: field
// order, widths and which field sizes which array agree.
TEST(WireCheckTest, LayoutsAgreeWithLcmGen) {
  Rng rng(7);
  ForEachType([&](auto* type) {
    using Msg = std::remove_pointer_t<decltype(type)>;
    const WireLayout& layout = WireRules<Msg>::Layout();
    SCOPED_TRACE(layout.type_name);
    for (int i = 0; i < 200; ++i) {
      const std::vector<uint8_t> bytes =
          SampleEncoding(layout, &rng, 1000 + i, i == 0);
      const auto size = static_cast<int64_t>(bytes.size());
      const WireVerdict verdict = CheckWire(layout, bytes.data(), size);
      ASSERT_TRUE(verdict.ok()) << DescribeVerdict(layout, verdict);
      EXPECT_EQ(verdict.consumed, size);
      Msg msg;
      ASSERT_EQ(CheckedDecode(bytes.data(), size, &msg).problem,
                WireProblem::kOk);
      ASSERT_EQ(msg.decode(bytes.data(), 0, static_cast<int>(size)), size);
      EXPECT_EQ(msg.run_id, 1000 + i);
      EXPECT_EQ(Encode(msg), bytes);
      EXPECT_EQ(PeekRunId(layout, bytes.data(), size), 1000 + i);
    }
  });
}

TEST(WireCheckTest, EveryTruncationIsRefused) {
  Rng rng(8);
  ForEachType([&](auto* type) {
    using Msg = std::remove_pointer_t<decltype(type)>;
    const WireLayout& layout = WireRules<Msg>::Layout();
    const std::vector<uint8_t> bytes = SampleEncoding(layout, &rng, 5);
    for (size_t n = 0; n < bytes.size(); ++n) {
      const WireVerdict v =
          CheckWire(layout, bytes.data(), static_cast<int64_t>(n));
      EXPECT_FALSE(v.ok()) << layout.type_name << " cut to " << n;
    }
    // Trailing bytes are LCM's business, not an error (a trailer may follow).
    std::vector<uint8_t> longer = bytes;
    longer.insert(longer.end(), 40, 0xAB);
    const WireVerdict v =
        CheckWire(layout, longer.data(), static_cast<int64_t>(longer.size()));
    EXPECT_TRUE(v.ok());
    EXPECT_EQ(v.consumed, static_cast<int64_t>(bytes.size()));
    // lcm-gen's C++ decoder ignores them too: it decodes the message alone.
    Msg msg;
    EXPECT_EQ(msg.decode(longer.data(), 0, static_cast<int>(longer.size())),
              static_cast<int>(bytes.size()));
  });
}

// Every length field of every type, forged to 2^28, 2^31 - 1, -1, -2^31 and
// one above its limit, in a minimal message (the 60-byte attack) and in a
// full one: refused, with a sentence that names the field.
TEST(WireCheckTest, EveryForgedLengthIsRefused) {
  Rng rng(9);
  int forged = 0;
  ForEachType([&](auto* type) {
    using Msg = std::remove_pointer_t<decltype(type)>;
    const WireLayout& layout = WireRules<Msg>::Layout();
    for (const bool minimal : {true, false}) {
      const std::vector<uint8_t> base =
          SampleEncoding(layout, &rng, 77, minimal);
      for (const int field : LengthFields(layout)) {
        for (const int64_t length : ForgedLengths(layout, field)) {
          const std::vector<uint8_t> bytes =
              WithLength(layout, base, field, length);
          ASSERT_FALSE(bytes.empty());
          const WireVerdict v = CheckWire(layout, bytes.data(),
                                          static_cast<int64_t>(bytes.size()));
          const std::string why = DescribeVerdict(layout, v);
          EXPECT_FALSE(v.ok()) << why;
          EXPECT_NE(why.find(layout.fields[field].name), std::string::npos)
              << why;
          Msg msg;
          EXPECT_FALSE(CheckedDecode(bytes.data(),
                                     static_cast<int64_t>(bytes.size()), &msg)
                           .ok());
          ++forged;
        }
      }
    }
  });
  // 26 length fields (arrays' and strings': 17 of the run's types, with
  // checkpoint_done_t's file and error; 9 of the plant protocol's:
  // plant_spec_t's name, action_dim, observation_dim; plant_command_t's
  // plant, action_dim; plant_state_t's plant, action_dim, observation_dim,
  // state_dim) x 5 lengths x 2 messages.
  EXPECT_EQ(forged, 26 * 5 * 2);
}

TEST(WireCheckTest, TheStepAttackIsNamed) {
  Rng rng(10);
  const WireLayout& layout = WireRules<step_t>::Layout();
  const std::vector<uint8_t> base = SampleEncoding(layout, &rng, 3, true);
  int dim = -1;
  for (size_t i = 0; i < layout.num_fields; ++i) {
    if (std::string(layout.fields[i].name) == "observation_dim") {
      dim = static_cast<int>(i);
    }
  }
  ASSERT_GE(dim, 0);
  const std::vector<uint8_t> bytes =
      WithLength(layout, base, dim, int64_t{1} << 28);
  EXPECT_LT(bytes.size(), 80u);
  const WireVerdict v =
      CheckWire(layout, bytes.data(), static_cast<int64_t>(bytes.size()));
  EXPECT_EQ(v.problem, WireProblem::kAboveLimit);
  EXPECT_EQ(DescribeVerdict(layout, v),
            "step_t: observation_dim for prev_observation = 268435456 is "
            "above the limit 256");
  // A fingerprint of another type, or garbage: refused, no run id.
  const WireLayout& other = WireRules<proposal_t>::Layout();
  EXPECT_EQ(CheckWire(other, bytes.data(), static_cast<int64_t>(bytes.size()))
                .problem,
            WireProblem::kFingerprint);
  EXPECT_FALSE(PeekRunId(other, bytes.data(), 24).has_value());
  EXPECT_FALSE(PeekRunId(layout, bytes.data(), 23).has_value());
  EXPECT_EQ(PeekRunId(layout, bytes.data(), 24), 3);
  EXPECT_EQ(CheckWire(layout, nullptr, 0).problem, WireProblem::kTruncated);
  EXPECT_EQ(CheckWire(layout, bytes.data(), (int64_t{1} << 28) + 1).problem,
            WireProblem::kTooLarge);
}

TEST(WireCheckTest, StringLengthBelowOneIsRefused) {
  // lcm-gen copies length - 1 bytes: 0 would be 2^64 - 1, -2^31 would be
  // 2^31 - 1 bytes read past the buffer.
  Rng rng(11);
  const WireLayout& layout = WireRules<ready_t>::Layout();
  const std::vector<uint8_t> base = SampleEncoding(layout, &rng, 3);
  const int host = static_cast<int>(layout.num_fields) - 1;
  ASSERT_EQ(std::string(layout.fields[host].name), "host");
  for (const int64_t length : {int64_t{0}, int64_t{INT32_MIN}}) {
    const std::vector<uint8_t> bytes = WithLength(layout, base, host, length);
    const WireVerdict v =
        CheckWire(layout, bytes.data(), static_cast<int64_t>(bytes.size()));
    EXPECT_EQ(v.problem, WireProblem::kNegativeLength);
    EXPECT_NE(DescribeVerdict(layout, v).find("host length"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace hbf
