// Fuzz target: MessageVerifier::Verify() (common/message_auth.h) on any
// datagram, the first check an authenticated bus makes of what it
// receives. Invariants: an accepted datagram is a trailer's length longer
// than the message it reports; the input signed with the key verifies once
// and is then a replay; with any one byte changed it does not verify.
#include <cstdint>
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
  return 0;
}
