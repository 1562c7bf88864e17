#pragma once

#include <string>

namespace hbf {

/// The LCM URL every hbf process uses unless told otherwise: the host only
/// (ttl=0), LCM's default group and port.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

/// Receive buffer asked of the kernel for udpm sockets, bytes. The kernel
/// caps it at net.core.rmem_max; see docs/protocol.md.
inline constexpr int kDefaultReceiveBufferBytes = 8 * 1024 * 1024;

/// Returns `url` with recv_buf_size=`bytes` added when it is a udpm URL
/// without one; other URLs are returned unchanged.
std::string WithReceiveBuffer(const std::string& url, int bytes);

/// Checks that `url` is one hbf can use (udpm://, memq://, file://, tcpq://)
/// and that a udpm ttl, if given, is 0..1 unless `allow_routed_ttl`. Throws
/// std::invalid_argument naming the problem.
void ValidateLcmUrl(const std::string& url, bool allow_routed_ttl = false);

/// The TTL of a udpm URL (0 when absent, as LCM assumes); -1 for others.
int LcmUrlTtl(const std::string& url);

/// The port of a udpm URL (LCM's 7667 when the URL names none), or -1 for a
/// URL of another scheme or with an unreadable port.
int UdpmPort(const std::string& url);

/// The multicast group of a udpm URL (LCM's 239.255.76.67 when the URL
/// names none), or "" for a URL of another scheme.
std::string UdpmGroup(const std::string& url);

/// The recv_buf_size of a udpm URL in bytes, or 0 when it names none (or
/// not a positive integer).
int UdpmReceiveBufferBytes(const std::string& url);

}  // namespace hbf
