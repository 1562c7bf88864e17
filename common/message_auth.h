#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/key_file.h"

namespace hbf {

// The authentication trailer of a message (docs/protocol.md,
// "Authentication trailer"): appended after the encoded LCM message, which
// LCM's generated decoders ignore (they stop at the message's end):
//
//   offset from the trailer's start   bytes
//   0   magic "HBA1"                  4
//   4   sender id (big-endian)        8   random per bus, per process
//   12  sequence (big-endian)         8   1, 2, ... per sender
//   20  MAC                           16  keyed BLAKE2b (libsodium
//                                         crypto_generichash) over the
//                                         channel name's length (4 bytes,
//                                         big-endian), the channel name,
//                                         and every byte before the MAC
//
// The MAC covers the whole encoded message, so its run id (every hbf
// message carries one) too.

/// Bytes of the MAC at the end of the trailer.
inline constexpr size_t kAuthMacBytes = 16;
/// Bytes of the whole trailer.
inline constexpr size_t kAuthTrailerBytes = 4 + 8 + 8 + kAuthMacBytes;
/// The trailer's first bytes.
inline constexpr char kAuthMagic[4] = {'H', 'B', 'A', '1'};
/// Sequences older than the newest of their sender by this many or more are
/// refused (a window of recent ones tolerates reordering).
inline constexpr uint64_t kAuthReplayWindow = 64;
/// Senders remembered by a verifier; beyond, the least recently heard is
/// forgotten.
inline constexpr size_t kAuthMaxSenders = 4096;

/// Signs the messages of one sender: appends a trailer with the next
/// sequence. Not thread-safe: the caller serialises (LcmBus does).
class MessageSigner {
 public:
  /// A signer with `key`, as sender `sender_id` (a random one per bus).
  MessageSigner(const RunKey& key, uint64_t sender_id);
  /// Wipes its copy of the key.
  ~MessageSigner();
  MessageSigner(const MessageSigner&) = delete;
  MessageSigner& operator=(const MessageSigner&) = delete;

  /// Appends the trailer for `channel` to the encoded message in `bytes`.
  void Sign(const std::string& channel, std::vector<uint8_t>* bytes);

  uint64_t sender_id() const { return sender_id_; }
  /// The sequence the next Sign() uses.
  uint64_t next_sequence() const { return next_sequence_; }

 private:
  RunKey key_;
  uint64_t sender_id_;
  uint64_t next_sequence_ = 1;
};

/// Why MessageVerifier::Verify() refused a message.
enum class AuthProblem : uint8_t {
  kOk,
  kNoTrailer,  // too short for a trailer, or not the trailer's magic
  kBadMac,     // the MAC is not the key's over these bytes and channel
  kReplayed,   // a sequence its sender used already, or one too old
};

/// The outcome of MessageVerifier::Verify().
struct AuthVerdict {
  AuthProblem problem = AuthProblem::kOk;
  uint64_t sender_id = 0;     // when a trailer was found
  uint64_t sequence = 0;      // when a trailer was found
  int64_t message_bytes = 0;  // kOk: the bytes before the trailer
  bool ok() const { return problem == AuthProblem::kOk; }
};

/// A sentence naming what is wrong, e.g. "a replayed sequence 12 of sender
/// 0x1f...".
std::string DescribeAuth(const AuthVerdict& verdict);

/// Verifies the trailers of received messages with a key and refuses
/// replays: per sender id it keeps the newest sequence and which of the
/// kAuthReplayWindow before it were seen. The first message of an unknown
/// sender is accepted when its MAC is valid. Not thread-safe.
class MessageVerifier {
 public:
  explicit MessageVerifier(const RunKey& key);
  /// Wipes its copy of the key.
  ~MessageVerifier();
  MessageVerifier(const MessageVerifier&) = delete;
  MessageVerifier& operator=(const MessageVerifier&) = delete;

  /// Checks `size` bytes at `data` received on `channel`; on success
  /// records the sequence. Never reads outside [data, data + size), never
  /// allocates more than one table entry.
  AuthVerdict Verify(const std::string& channel, const uint8_t* data,
                     int64_t size);

  /// Senders remembered now.
  size_t senders() const { return senders_.size(); }

 private:
  struct Window {
    uint64_t newest = 0;  // the newest sequence accepted
    uint64_t seen = 0;    // bit i: newest - i was accepted
    uint64_t heard = 0;   // Verify() call count when last accepted
  };
  RunKey key_;
  std::unordered_map<uint64_t, Window> senders_;
  uint64_t calls_ = 0;
};

/// The MAC of a message: keyed BLAKE2b of `channel`'s length and bytes and
/// `size` bytes at `data`, written to `mac` (kAuthMacBytes).
void ComputeMac(const RunKey& key, const std::string& channel,
                const uint8_t* data, size_t size, uint8_t* mac);

/// A random sender id (libsodium's randombytes), never 0.
uint64_t RandomSenderId();

}  // namespace hbf
