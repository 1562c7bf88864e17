#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/channel_filter.h"

namespace hbf {

// A udpm receive socket of the process's own, for the few channels on a
// run's control path.
//
// LCM 1.3.1 reads every udpm datagram in a receive thread of its own and
// hands it to the thread that calls handle() through a pipe: each message
// wakes two threads, and on a virtual machine a wake-up costs tens of
// microseconds (docs/real-time.md, "Figures"). With 16 members a step's
// proposals make the arbiter pay that 16 times, each member pays it for
// the step, and the sim for the final action. A DirectReceiver is read by
// the handling thread itself: it joins the run's group on the run's port
// as LCM's socket does (so both get every datagram the group carries), and
// its kernel filter (common/channel_filter.h) keeps only short LCM messages
// on its own channels. The channels it takes are not subscribed through
// LCM, so no message arrives twice. Messages on them that need LCM
// fragments (above 65 499 bytes with the channel name) would be dropped:
// the control path's messages are a few hundred bytes.

/// A short LCM message (LCM 1.3.1's udpm wire format: magic "LC02", a
/// sequence number, the channel name and its NUL, the encoded message),
/// as views into the datagram.
struct ShortLcmMessage {
  std::string channel;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

/// Parses `datagram` as a short LCM message. Returns false when it is not
/// one (too short, another magic, no NUL within LCM's 63-byte channel
/// limit, an empty channel name).
bool ParseShortLcmMessage(const uint8_t* datagram, size_t size,
                          ShortLcmMessage* out);

class DirectReceiver {
 public:
  /// Opens a socket on the group and port of udpm URL `url`, with
  /// `receive_buffer_bytes` asked of the kernel (0: its default), taking
  /// short messages on `matches` only. Returns nullptr, with the reason in
  /// `*why`, when it cannot (not udpm, a socket call refused, a filter the
  /// kernel refuses).
  static std::unique_ptr<DirectReceiver> Open(
      const std::string& url, const std::vector<ChannelMatch>& matches,
      int receive_buffer_bytes, std::string* why);
  ~DirectReceiver();
  DirectReceiver(const DirectReceiver&) = delete;
  DirectReceiver& operator=(const DirectReceiver&) = delete;

  /// Replaces the channels taken (the kernel filter). Returns false when
  /// the kernel refuses the new filter (the old one stays).
  bool SetMatches(const std::vector<ChannelMatch>& matches);

  int fd() const { return fd_; }

  enum class Result { kNone, kMessage, kMalformed };

  /// Reads one pending datagram without waiting. kMessage: `*out` points
  /// into this receiver's buffer until the next call; kMalformed: a
  /// datagram came that is not a short LCM message on one of the channels
  /// (so never for a filter the kernel applies); kNone: nothing pending.
  /// Throws std::runtime_error when the socket fails.
  Result Receive(ShortLcmMessage* out);

 private:
  explicit DirectReceiver(int fd) : fd_(fd) {}

  int fd_;
  std::vector<ChannelMatch> matches_;
  std::vector<uint8_t> buffer_;
};

}  // namespace hbf
