#pragma once

#include <linux/filter.h>

#include <optional>
#include <string>
#include <vector>

namespace hbf {

// A kernel-side channel filter for LCM's udpm receive socket.
//
// Every process of a run shares one multicast group and port, so without a
// filter every datagram wakes every process: with 16 members a step's 18
// datagrams cost 18 x 18 receive-thread wake-ups, most of them for channels
// the process never subscribed to (a learner hears every other member's
// proposal). A classic BPF socket filter lets the kernel drop those before
// they are queued. Datagrams that are not short LCM messages (fragments of
// large messages, anything else) pass, except those of under 4 bytes, which
// cannot be LCM; LCM itself still decides what reaches a handler. Dropped
// datagrams count in the socket's `drops` column of /proc/net/udp and in the
// UDP InErrors of `netstat -su`.

/// One subscription the filter can express: a literal channel name, or a
/// literal prefix (the LCM regular expression `PREFIX.*`).
struct ChannelMatch {
  std::string literal;
  bool prefix = false;
};

/// The ChannelMatch of an LCM channel regular expression (implicitly
/// anchored), or nothing when it is not a literal or `literal.*`.
std::optional<ChannelMatch> ChannelMatchOf(const std::string& channel_regex);

/// Whether `channel` is one that `match` expresses.
bool ChannelMatches(const ChannelMatch& match, const std::string& channel);

/// What a filter does with datagrams that are not short LCM messages
/// (fragments of large messages, anything else): LCM's own socket must
/// pass them, a socket that takes only short messages drops them.
enum class OtherDatagrams { kPass, kDrop };

/// The BPF program (offsets from the UDP header, as a UDP socket's filter
/// sees a datagram) that accepts short LCM messages on a channel of
/// `matches`, passes or drops every datagram that is not a short LCM
/// message as `others` says, and drops the rest. Aborts on an empty list
/// or a name longer than LCM allows.
std::vector<sock_filter> BuildChannelFilter(
    const std::vector<ChannelMatch>& matches,
    OtherDatagrams others = OtherDatagrams::kPass);

/// File descriptors of this process's IPv4 UDP sockets bound to `port`.
std::vector<int> UdpSocketsBoundTo(int port);

/// Attaches `program` to socket `fd`, replacing any filter. Returns false
/// when the kernel refuses it.
bool AttachSocketFilter(int fd, const std::vector<sock_filter>& program);

/// Removes the filter of socket `fd` (no-op without one).
void DetachSocketFilter(int fd);

}  // namespace hbf
