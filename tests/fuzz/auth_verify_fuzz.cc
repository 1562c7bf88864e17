// Fuzz target: MessageVerifier::Verify() (common/message_auth.h) on any
// datagram, the first check an authenticated bus makes of what it
// receives. Invariants: an accepted datagram is a trailer's length longer
// than the message it reports; the input signed with the key verifies once
// and is then a replay; with any one byte changed it does not verify.
// And the replay window, differentially: the input read as a series of
// (sender, sequence) pairs, each signed with a valid MAC, goes to a fresh
// verifier, which must accept exactly what a plain model accepts (a new
// sender; a sequence above its sender's newest; one at most
// kAuthReplayWindow - 1 below it that was not accepted before).
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/message_auth.h"
#include "tests/fuzz/fuzz_target.h"

namespace hbf {
namespace {

RunKey FuzzKey() {
  RunKey key{};
  for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(i);
  return key;
}

void PutBigEndian64(uint64_t value, uint8_t* out) {
  for (int i = 7; i >= 0; --i) {
    out[i] = static_cast<uint8_t>(value & 0xff);
    value >>= 8;
  }
}

// A message of sender `sender` with sequence `sequence`, its trailer
// written by hand (common/message_auth.h's layout) with a valid MAC.
std::vector<uint8_t> Signed(const RunKey& key, const std::string& channel,
                            uint64_t sender, uint64_t sequence) {
  std::vector<uint8_t> bytes = {'m', 's', 'g'};
  const size_t start = bytes.size();
  bytes.resize(start + kAuthTrailerBytes);
  std::memcpy(bytes.data() + start, kAuthMagic, sizeof(kAuthMagic));
  PutBigEndian64(sender, bytes.data() + start + 4);
  PutBigEndian64(sequence, bytes.data() + start + 12);
  ComputeMac(key, channel, bytes.data(), start + 20, bytes.data() + start + 20);
  return bytes;
}

// The replay window as the documentation states it.
struct WindowModel {
  std::map<uint64_t, std::set<uint64_t>> accepted;  // by sender
  bool Accept(uint64_t sender, uint64_t sequence) {
    auto found = accepted.find(sender);
    if (found == accepted.end()) {
      accepted[sender].insert(sequence);
      return true;
    }
    std::set<uint64_t>& seen = found->second;
    const uint64_t newest = *seen.rbegin();
    if (sequence <= newest &&
        (newest - sequence >= kAuthReplayWindow || seen.count(sequence))) {
      return false;
    }
    seen.insert(sequence);
    return true;
  }
};

// Each 3 bytes of `data`: a sender (1 of 4) and a sequence (a 16-bit
// number, or near 2^64 for a high bit), verified against the model.
void CheckWindow(const uint8_t* data, size_t size) {
  const RunKey key = FuzzKey();
  MessageVerifier verifier(key);
  WindowModel model;
  for (size_t at = 0; at + 3 <= size && at < 3 * 512; at += 3) {
    const uint64_t sender = 1000 + (data[at] & 3);
    uint64_t sequence = (uint64_t{data[at + 1]} << 8) | data[at + 2];
    if ((data[at] & 0x80) != 0) sequence = ~uint64_t{0} - sequence;
    const std::vector<uint8_t> bytes = Signed(key, "HBF_W", sender, sequence);
    const AuthVerdict verdict = verifier.Verify(
        "HBF_W", bytes.data(), static_cast<int64_t>(bytes.size()));
    const bool expected = model.Accept(sender, sequence);
    if (verdict.problem != AuthProblem::kOk &&
        verdict.problem != AuthProblem::kReplayed) {
      fuzz::Finding("a validly signed message refused: " +
                    DescribeAuth(verdict));
    }
    if (verdict.ok() != expected) {
      fuzz::Finding("sequence " + std::to_string(sequence) + " of sender " +
                    std::to_string(sender) + ": the verifier " +
                    (verdict.ok() ? "accepted" : "refused") +
                    " it, the window model " +
                    (expected ? "accepts" : "refuses") + " it");
    }
  }
}

}  // namespace
}  // namespace hbf

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using hbf::AuthProblem;
  if (size < 1 || size > 65536) return 0;
  static hbf::MessageVerifier verifier(hbf::FuzzKey());
  static hbf::MessageSigner signer(hbf::FuzzKey(), 99);
  const std::string channel = "HBF_" + std::to_string(data[0] % 4);
  const uint8_t* datagram = data + 1;
  const auto datagram_size = static_cast<int64_t>(size - 1);
  const hbf::AuthVerdict verdict =
      verifier.Verify(channel, datagram, datagram_size);
  if (verdict.ok() &&
      verdict.message_bytes + static_cast<int64_t>(hbf::kAuthTrailerBytes) !=
          datagram_size) {
    hbf::fuzz::Finding(
        "accepted a datagram of " + std::to_string(datagram_size) +
        " bytes as a message of " + std::to_string(verdict.message_bytes));
  }
  // The input as a message, signed: verifies once, then is a replay.
  std::vector<uint8_t> signed_bytes(datagram, datagram + datagram_size);
  signer.Sign(channel, &signed_bytes);
  const auto signed_size = static_cast<int64_t>(signed_bytes.size());
  const hbf::AuthVerdict good =
      verifier.Verify(channel, signed_bytes.data(), signed_size);
  if (!good.ok() || good.message_bytes != datagram_size) {
    hbf::fuzz::Finding("a signed message did not verify: " +
                       hbf::DescribeAuth(good));
  }
  if (verifier.Verify(channel, signed_bytes.data(), signed_size).problem !=
      AuthProblem::kReplayed) {
    hbf::fuzz::Finding("a signed message verified twice");
  }
  // One changed byte (chosen by the input) is refused.
  const size_t at = (data[0] * 131u + size) % signed_bytes.size();
  signed_bytes[at] ^= 0x80;
  if (verifier.Verify(channel, signed_bytes.data(), signed_size).ok()) {
    hbf::fuzz::Finding("a message with byte " + std::to_string(at) +
                       " changed verified");
  }
  hbf::CheckWindow(data + 1, size - 1);
  return 0;
}
