#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "common/key_file.h"
#include "hbf/wire_rules.hpp"

namespace hbf {

/// How much of an LCM log file was read as whole events.
struct LogExtent {
  int64_t events = 0;          // whole events visited
  int64_t whole_bytes = 0;     // bytes they take on disk
  int64_t file_bytes = 0;      // the file's size
  bool stopped_early = false;  // the visitor stopped before the end

  /// Read to the end, and something after the whole events is left: the
  /// log was cut (a logger killed mid-write, a full disk) or is corrupt.
  bool cut() const { return !stopped_early && whole_bytes != file_bytes; }
};

/// The channel of LCM's own self test (LCM 1.3.1's udpm sends one message
/// on it when a process starts receiving; a logger records it). LCM's, not
/// hbf's: never signed, never read by hbf.
inline constexpr const char* kLcmSelfTestChannel = "LCM_SELF_TEST";

/// How ForEachLogEvent() authenticates the events of a log
/// (docs/security.md, "Logs and tools"), and what it found.
struct LogAuth {
  /// With a key, every event's trailer is verified as LcmBus verifies a
  /// received message (common/message_auth.h): its MAC over the channel and
  /// the bytes, then its sequence against its sender's replay window, over
  /// the log's events in file order (one verifier per pass, so every pass
  /// over a log finds the same). An event that passes is visited without
  /// its trailer; one that fails is counted and not visited. Events of
  /// kLcmSelfTestChannel are skipped (counted in `self_test`).
  /// Without a key nothing is verified and every event is visited as it
  /// is (a message's decoder ignores a trailer after it); `unverified`
  /// counts those that end in what looks like a trailer (its magic).
  const RunKey* key = nullptr;

  // Counted by ForEachLogEvent(), from zero at each call.
  int64_t verified = 0;       // with a key: events that passed
  int64_t no_trailer = 0;     // with a key: refused, no trailer
  int64_t bad_mac = 0;        // with a key: refused, a MAC not the key's
  int64_t replayed = 0;       // with a key: refused, a sequence seen already
  int64_t self_test = 0;      // with a key: LCM self-test events skipped
  int64_t unverified = 0;     // without a key: events that carry a trailer
  std::string first_refusal;  // "event N on CHANNEL: why" (DescribeAuth)

  int64_t refused() const { return no_trailer + bad_mac + replayed; }
};

/// Calls `visit` for every whole event of the LCM log at `path`, in file
/// order; stops early when `visit` returns false. A log cut in the middle
/// of an event (or corrupt after some point) yields its whole events and
/// says where they end (LogExtent::cut(), CutWarning()). With `auth` (and
/// its key), only the events that authenticate are visited (LogAuth).
/// Throws std::runtime_error naming the file when it cannot be opened.
LogExtent ForEachLogEvent(
    const std::string& path,
    const std::function<bool(const lcm::LogEvent&)>& visit,
    LogAuth* auth = nullptr);

/// With a key: "authentication: N events verified, M refused (a without a
/// trailer, b with a MAC that is not the key's, c replayed; first: ...)".
/// Without: "" when no event carries a trailer, else a note that N events
/// carry one and nothing was verified.
std::string DescribeLogAuth(const LogAuth& auth);

/// Throws std::runtime_error when `auth` has a key and not one event of the
/// log at `path` verified although some were refused: a log recorded
/// without a key, or with another run's key (the message says which
/// refusals it found and what to do).
void RequireSomeVerified(const std::string& path, const LogAuth& auth);

/// "<path>: only N whole events (X of Y bytes): the log was cut or is
/// corrupt after them; the rest is ignored".
std::string CutWarning(const std::string& path, const LogExtent& extent);

/// True for the channel of a member's proposals (HBF_PROPOSAL_NN).
bool IsProposalChannel(const std::string& channel);

/// Decodes `event` of the log at `path` into `msg`, its lengths checked
/// before anything is allocated (common/wire_check.h). Throws
/// std::runtime_error naming the file, the event, the type and what is
/// wrong when the payload does not decode.
template <typename Message>
void DecodeLogEvent(const std::string& path, const lcm::LogEvent& event,
                    Message* msg) {
  const WireVerdict verdict = CheckedDecode(event.data, event.datalen, msg);
  if (!verdict.ok()) {
    throw std::runtime_error(
        path + ": event " + std::to_string(event.eventnum) + " on " +
        event.channel + ": cannot decode as " + Message::getTypeName() + " (" +
        DescribeVerdict(WireRules<Message>::Layout(), verdict) + ")");
  }
}

}  // namespace hbf
