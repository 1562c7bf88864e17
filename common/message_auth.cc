#include "common/message_auth.h"

#include <sodium.h>

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace hbf {
namespace {

constexpr size_t kSenderOffset = 4;
constexpr size_t kSequenceOffset = 12;
constexpr size_t kMacOffset = 20;

void InitSodium() {
  static const int status = sodium_init();
  if (status < 0) throw std::runtime_error("libsodium cannot initialise");
}

void PutBigEndian64(uint64_t value, uint8_t* out) {
  for (int i = 7; i >= 0; --i) {
    out[i] = static_cast<uint8_t>(value & 0xff);
    value >>= 8;
  }
}

uint64_t GetBigEndian64(const uint8_t* in) {
  uint64_t value = 0;
  for (int i = 0; i < 8; ++i) value = (value << 8) | in[i];
  return value;
}

std::string Hex(uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof(text), "%016" PRIx64, value);
  return text;
}

}  // namespace

void ComputeMac(const RunKey& key, const std::string& channel,
                const uint8_t* data, size_t size, uint8_t* mac) {
  crypto_generichash_state state;
  crypto_generichash_init(&state, key.data(), key.size(), kAuthMacBytes);
  uint8_t length[4];
  const auto n = static_cast<uint32_t>(channel.size());
  length[0] = static_cast<uint8_t>(n >> 24);
  length[1] = static_cast<uint8_t>(n >> 16);
  length[2] = static_cast<uint8_t>(n >> 8);
  length[3] = static_cast<uint8_t>(n);
  crypto_generichash_update(&state, length, sizeof(length));
  crypto_generichash_update(
      &state, reinterpret_cast<const uint8_t*>(channel.data()), channel.size());
  crypto_generichash_update(&state, data, size);
  crypto_generichash_final(&state, mac, kAuthMacBytes);
}

uint64_t RandomSenderId() {
  InitSodium();
  uint64_t id = 0;
  while (id == 0) randombytes_buf(&id, sizeof(id));
  return id;
}

MessageSigner::MessageSigner(const RunKey& key, uint64_t sender_id)
    : key_(key), sender_id_(sender_id) {
  InitSodium();
}

MessageSigner::~MessageSigner() { sodium_memzero(key_.data(), key_.size()); }

void MessageSigner::Sign(const std::string& channel,
                         std::vector<uint8_t>* bytes) {
  const size_t start = bytes->size();
  bytes->resize(start + kAuthTrailerBytes);
  uint8_t* trailer = bytes->data() + start;
  std::memcpy(trailer, kAuthMagic, sizeof(kAuthMagic));
  PutBigEndian64(sender_id_, trailer + kSenderOffset);
  PutBigEndian64(next_sequence_++, trailer + kSequenceOffset);
  ComputeMac(key_, channel, bytes->data(), start + kMacOffset,
             trailer + kMacOffset);
}

MessageVerifier::MessageVerifier(const RunKey& key) : key_(key) {
  InitSodium();
}

MessageVerifier::~MessageVerifier() {
  sodium_memzero(key_.data(), key_.size());
}

AuthVerdict MessageVerifier::Verify(const std::string& channel,
                                    const uint8_t* data, int64_t size) {
  AuthVerdict verdict;
  ++calls_;
  if (size < static_cast<int64_t>(kAuthTrailerBytes)) {
    verdict.problem = AuthProblem::kNoTrailer;
    return verdict;
  }
  const size_t start = static_cast<size_t>(size) - kAuthTrailerBytes;
  const uint8_t* trailer = data + start;
  if (std::memcmp(trailer, kAuthMagic, sizeof(kAuthMagic)) != 0) {
    verdict.problem = AuthProblem::kNoTrailer;
    return verdict;
  }
  verdict.sender_id = GetBigEndian64(trailer + kSenderOffset);
  verdict.sequence = GetBigEndian64(trailer + kSequenceOffset);
  uint8_t mac[kAuthMacBytes];
  ComputeMac(key_, channel, data, start + kMacOffset, mac);
  if (crypto_verify_16(mac, trailer + kMacOffset) != 0) {
    verdict.problem = AuthProblem::kBadMac;
    return verdict;
  }
  auto found = senders_.find(verdict.sender_id);
  if (found == senders_.end()) {
    if (senders_.size() >= kAuthMaxSenders) {
      auto oldest = senders_.begin();
      for (auto it = senders_.begin(); it != senders_.end(); ++it) {
        if (it->second.heard < oldest->second.heard) oldest = it;
      }
      senders_.erase(oldest);
    }
    found = senders_.emplace(verdict.sender_id, Window{}).first;
    found->second.newest = verdict.sequence;
    found->second.seen = 1;
  } else {
    Window& w = found->second;
    if (verdict.sequence > w.newest) {
      const uint64_t shift = verdict.sequence - w.newest;
      w.seen = shift >= kAuthReplayWindow ? 0 : w.seen << shift;
      w.seen |= 1;
      w.newest = verdict.sequence;
    } else {
      const uint64_t age = w.newest - verdict.sequence;
      if (age >= kAuthReplayWindow || (w.seen >> age & 1) != 0) {
        verdict.problem = AuthProblem::kReplayed;
        return verdict;
      }
      w.seen |= uint64_t{1} << age;
    }
  }
  found->second.heard = calls_;
  verdict.message_bytes = static_cast<int64_t>(start);
  return verdict;
}

std::string DescribeAuth(const AuthVerdict& verdict) {
  switch (verdict.problem) {
    case AuthProblem::kOk:
      return "authenticated";
    case AuthProblem::kNoTrailer:
      return "no authentication trailer (a sender without the run key?)";
    case AuthProblem::kBadMac:
      return "a MAC that is not the run key's (sender " +
             Hex(verdict.sender_id) + ", sequence " +
             std::to_string(verdict.sequence) +
             "): forged, altered or signed with another key";
    case AuthProblem::kReplayed:
      return "a replayed message: sequence " +
             std::to_string(verdict.sequence) + " of sender " +
             Hex(verdict.sender_id) + " was heard already or is too old";
  }
  return "unknown";
}

}  // namespace hbf
