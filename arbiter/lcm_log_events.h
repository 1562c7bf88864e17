#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include <lcm/lcm-cpp.hpp>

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

/// Calls `visit` for every whole event of the LCM log at `path`, in file
/// order; stops early when `visit` returns false. A log cut in the middle
/// of an event (or corrupt after some point) yields its whole events and
/// says where they end (LogExtent::cut(), CutWarning()). Throws
/// std::runtime_error naming the file when it cannot be opened.
LogExtent ForEachLogEvent(
    const std::string& path,
    const std::function<bool(const lcm::LogEvent&)>& visit);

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
