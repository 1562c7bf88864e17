// Tests common/message_auth.cc: the authentication trailer, without sockets.
#include "common/message_auth.h"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hbf/final_action_t.hpp"

namespace hbf {
namespace {

RunKey KeyOf(uint8_t first) {
  RunKey key{};
  for (size_t i = 0; i < key.size(); ++i) {
    key[i] = static_cast<uint8_t>(first + 7 * i);
  }
  return key;
}

// An encoded final action of run `run_id`.
std::vector<uint8_t> Encoded(int64_t run_id, int64_t step) {
  final_action_t msg{};
  msg.run_id = run_id;
  msg.step = step;
  msg.action_dim = 2;
  msg.action = {0.25f, -1.f};
  std::vector<uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
  EXPECT_EQ(msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  return bytes;
}

AuthVerdict VerifyBytes(MessageVerifier* verifier, const std::string& channel,
                        const std::vector<uint8_t>& bytes) {
  return verifier->Verify(channel, bytes.data(),
                          static_cast<int64_t>(bytes.size()));
}

TEST(MessageAuthTest, SignedMessageVerifiesAndStillDecodes) {
  MessageSigner signer(KeyOf(1), 0x1234);
  MessageVerifier verifier(KeyOf(1));
  std::vector<uint8_t> bytes = Encoded(5, 9);
  const size_t plain = bytes.size();
  signer.Sign("HBF_ACTION", &bytes);
  ASSERT_EQ(bytes.size(), plain + kAuthTrailerBytes);
  const AuthVerdict verdict = VerifyBytes(&verifier, "HBF_ACTION", bytes);
  ASSERT_TRUE(verdict.ok()) << DescribeAuth(verdict);
  EXPECT_EQ(verdict.message_bytes, static_cast<int64_t>(plain));
  EXPECT_EQ(verdict.sender_id, 0x1234u);
  EXPECT_EQ(verdict.sequence, 1u);
  EXPECT_EQ(signer.next_sequence(), 2u);
  // lcm-gen's decoder reads the message and ignores the trailer.
  final_action_t decoded{};
  EXPECT_EQ(decoded.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(plain));
  EXPECT_EQ(decoded.step, 9);
  EXPECT_EQ(decoded.action[1], -1.f);
}

TEST(MessageAuthTest, TheTrailerIsTheDocumentedFormat) {
  // docs/protocol.md, "Authentication trailer"; the MAC computed apart
  // with Python's hashlib.blake2b(length + channel + bytes, key=key,
  // digest_size=16), an implementation independent of libsodium.
  MessageSigner signer(KeyOf(1), 0x1234);
  std::vector<uint8_t> bytes(40);
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>(i);
  signer.Sign("HBF_ACTION", &bytes);
  ASSERT_EQ(bytes.size(), 40 + kAuthTrailerBytes);
  const uint8_t* trailer = bytes.data() + 40;
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(trailer), 4), "HBA1");
  const std::vector<uint8_t> ids(trailer + 4, trailer + 20);
  EXPECT_EQ(ids, (std::vector<uint8_t>{0, 0, 0, 0, 0, 0, 0x12, 0x34, 0, 0, 0, 0,
                                       0, 0, 0, 1}));
  std::string mac;
  for (size_t i = 20; i < kAuthTrailerBytes; ++i) {
    char hex[3];
    std::snprintf(hex, sizeof(hex), "%02x", trailer[i]);
    mac += hex;
  }
  EXPECT_EQ(mac, "3ed67dc3d9adbff7ffb5bbdeee888ae3");
}

TEST(MessageAuthTest, WrongKeyIsRefused) {
  MessageSigner signer(KeyOf(2), 7);
  MessageVerifier verifier(KeyOf(1));
  std::vector<uint8_t> bytes = Encoded(5, 9);
  signer.Sign("HBF_ACTION", &bytes);
  const AuthVerdict verdict = VerifyBytes(&verifier, "HBF_ACTION", bytes);
  EXPECT_EQ(verdict.problem, AuthProblem::kBadMac);
  EXPECT_NE(DescribeAuth(verdict).find("not the run key's"), std::string::npos);
  EXPECT_EQ(verifier.senders(), 0u);  // a refused sender is not remembered
}

TEST(MessageAuthTest, EveryTamperedByteIsRefused) {
  MessageSigner signer(KeyOf(1), 7);
  std::vector<uint8_t> bytes = Encoded(5, 9);
  signer.Sign("HBF_ACTION", &bytes);
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::vector<uint8_t> tampered = bytes;
    tampered[i] ^= 0x01;
    MessageVerifier verifier(KeyOf(1));
    const AuthVerdict verdict = VerifyBytes(&verifier, "HBF_ACTION", tampered);
    EXPECT_FALSE(verdict.ok()) << "byte " << i;
    // A flipped magic byte reads as no trailer, every other as a bad MAC.
    const bool magic = i >= bytes.size() - kAuthTrailerBytes &&
                       i < bytes.size() - kAuthTrailerBytes + 4;
    EXPECT_EQ(verdict.problem,
              magic ? AuthProblem::kNoTrailer : AuthProblem::kBadMac)
        << "byte " << i;
  }
  // The channel is covered too: the same bytes on another channel.
  MessageVerifier verifier(KeyOf(1));
  EXPECT_EQ(VerifyBytes(&verifier, "HBF_STEP", bytes).problem,
            AuthProblem::kBadMac);
  EXPECT_EQ(VerifyBytes(&verifier, "HBF_ACTION", bytes).problem,
            AuthProblem::kOk);
}

TEST(MessageAuthTest, ReplayedSequencesAreRefusedReorderedOnesAccepted) {
  MessageSigner signer(KeyOf(1), 7);
  std::vector<std::vector<uint8_t>> sent;
  for (int i = 0; i < 100; ++i) {
    sent.push_back(Encoded(5, i));
    signer.Sign("HBF_ACTION", &sent.back());
  }
  MessageVerifier verifier(KeyOf(1));
  // Out of order within the window: accepted once each.
  for (const int i : {1, 0, 3, 2, 10, 5}) {
    EXPECT_TRUE(VerifyBytes(&verifier, "HBF_ACTION", sent[i]).ok()) << i;
  }
  for (const int i : {0, 1, 2, 3, 5, 10}) {
    const AuthVerdict verdict = VerifyBytes(&verifier, "HBF_ACTION", sent[i]);
    EXPECT_EQ(verdict.problem, AuthProblem::kReplayed) << i;
    EXPECT_EQ(verdict.sequence, static_cast<uint64_t>(i + 1));
  }
  // One never heard but within the window still counts once.
  EXPECT_TRUE(VerifyBytes(&verifier, "HBF_ACTION", sent[4]).ok());
  EXPECT_EQ(VerifyBytes(&verifier, "HBF_ACTION", sent[4]).problem,
            AuthProblem::kReplayed);
  // Past the window, an old sequence never heard is refused.
  EXPECT_TRUE(VerifyBytes(&verifier, "HBF_ACTION", sent[99]).ok());
  EXPECT_EQ(VerifyBytes(&verifier, "HBF_ACTION", sent[6]).problem,
            AuthProblem::kReplayed);
  EXPECT_TRUE(
      VerifyBytes(&verifier, "HBF_ACTION", sent[99 - kAuthReplayWindow + 1])
          .ok());
  EXPECT_EQ(verifier.senders(), 1u);
}

TEST(MessageAuthTest, AnotherRunsMessageCarriesItsOwnRunIdUnderTheMac) {
  // A message of run 5 cannot be turned into one of run 6: the run id is
  // covered by the MAC (the run filter then drops run 5's own).
  MessageSigner signer(KeyOf(1), 7);
  std::vector<uint8_t> bytes = Encoded(5, 9);
  signer.Sign("HBF_ACTION", &bytes);
  std::vector<uint8_t> other = bytes;
  const std::vector<uint8_t> run6 = Encoded(6, 9);
  std::copy(run6.begin(), run6.end(), other.begin());  // same size
  MessageVerifier verifier(KeyOf(1));
  EXPECT_EQ(VerifyBytes(&verifier, "HBF_ACTION", other).problem,
            AuthProblem::kBadMac);
  EXPECT_TRUE(VerifyBytes(&verifier, "HBF_ACTION", bytes).ok());
}

TEST(MessageAuthTest, TruncatedOrMissingTrailerIsRefused) {
  MessageSigner signer(KeyOf(1), 7);
  std::vector<uint8_t> bytes = Encoded(5, 9);
  const std::vector<uint8_t> plain = bytes;
  signer.Sign("HBF_ACTION", &bytes);
  MessageVerifier verifier(KeyOf(1));
  EXPECT_EQ(VerifyBytes(&verifier, "HBF_ACTION", plain).problem,
            AuthProblem::kNoTrailer);
  for (size_t cut = 1; cut <= bytes.size(); ++cut) {
    const std::vector<uint8_t> shorter(bytes.begin(), bytes.end() - cut);
    EXPECT_FALSE(VerifyBytes(&verifier, "HBF_ACTION", shorter).ok()) << cut;
  }
  EXPECT_EQ(verifier.Verify("HBF_ACTION", nullptr, 0).problem,
            AuthProblem::kNoTrailer);
  EXPECT_EQ(verifier.senders(), 0u);
}

TEST(MessageAuthTest, TheSenderTableIsBounded) {
  MessageVerifier verifier(KeyOf(1));
  for (uint64_t sender = 1; sender <= kAuthMaxSenders + 10; ++sender) {
    MessageSigner signer(KeyOf(1), sender);
    std::vector<uint8_t> bytes = Encoded(5, 1);
    signer.Sign("HBF_ACTION", &bytes);
    ASSERT_TRUE(VerifyBytes(&verifier, "HBF_ACTION", bytes).ok());
  }
  EXPECT_EQ(verifier.senders(), kAuthMaxSenders);
}

TEST(MessageAuthTest, RandomSenderIdsDiffer) {
  EXPECT_NE(RandomSenderId(), RandomSenderId());
  EXPECT_NE(RandomSenderId(), 0u);
}

}  // namespace
}  // namespace hbf
