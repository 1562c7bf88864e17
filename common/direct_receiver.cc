#include "common/direct_receiver.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include "common/lcm_url.h"

namespace hbf {

namespace {

constexpr uint32_t kLcmShortMagic = 0x4c433032;  // "LC02"
constexpr size_t kHeaderBytes = 8;               // magic, sequence number
constexpr size_t kMaxChannelBytes = 63;          // LCM_MAX_CHANNEL_NAME_LENGTH
constexpr size_t kMaxDatagramBytes = 65536;

std::string Errno(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

}  // namespace

bool ParseShortLcmMessage(const uint8_t* datagram, size_t size,
                          ShortLcmMessage* out) {
  if (size < kHeaderBytes + 2) return false;  // a 1-byte name and its NUL
  uint32_t magic = 0;
  std::memcpy(&magic, datagram, sizeof(magic));
  if (ntohl(magic) != kLcmShortMagic) return false;
  const auto* name = reinterpret_cast<const char*>(datagram + kHeaderBytes);
  const size_t room = std::min(size - kHeaderBytes, kMaxChannelBytes + 1);
  const void* nul = std::memchr(name, '\0', room);
  if (nul == nullptr) return false;
  const size_t length =
      static_cast<size_t>(static_cast<const char*>(nul) - name);
  if (length == 0) return false;
  out->channel.assign(name, length);
  out->data = datagram + kHeaderBytes + length + 1;
  out->size = size - kHeaderBytes - length - 1;
  return true;
}

std::unique_ptr<DirectReceiver> DirectReceiver::Open(
    const std::string& url, const std::vector<ChannelMatch>& matches,
    int receive_buffer_bytes, std::string* why) {
  const int port = UdpmPort(url);
  const std::string group = UdpmGroup(url);
  in_addr group_address{};
  if (port <= 0 || group.empty() ||
      inet_pton(AF_INET, group.c_str(), &group_address) != 1) {
    *why = "not a udpm URL with a readable group and port";
    return nullptr;
  }
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    *why = Errno("socket");
    return nullptr;
  }
  std::unique_ptr<DirectReceiver> receiver(new DirectReceiver(fd));
  receiver->buffer_.resize(kMaxDatagramBytes);
  // As LCM 1.3.1 does: every socket of the host on the port, LCM's among
  // them, gets its own copy of each datagram of the group.
  const int one = 1;
  if (setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one)) != 0) {
    *why = Errno("SO_REUSEADDR");
    return nullptr;
  }
  if (receive_buffer_bytes > 0) {
    // Capped by the kernel at net.core.rmem_max, as LCM's is.
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes,
               sizeof(receive_buffer_bytes));
  }
  // The filter before the bind: nothing of another channel is ever queued.
  if (!receiver->SetMatches(matches)) {
    *why = "the kernel refused the channel filter";
    return nullptr;
  }
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_ANY);  // LCM 1.3.1's bind
  address.sin_port = htons(static_cast<uint16_t>(port));
  if (bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) !=
      0) {
    *why = Errno("bind");
    return nullptr;
  }
  ip_mreq membership{};
  membership.imr_multiaddr = group_address;
  membership.imr_interface.s_addr = htonl(INADDR_ANY);  // the route's
  if (setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &membership,
                 sizeof(membership)) != 0) {
    *why = Errno("IP_ADD_MEMBERSHIP");
    return nullptr;
  }
  return receiver;
}

DirectReceiver::~DirectReceiver() { close(fd_); }

bool DirectReceiver::SetMatches(const std::vector<ChannelMatch>& matches) {
  if (matches.empty()) return false;
  if (!AttachSocketFilter(fd_,
                          BuildChannelFilter(matches, OtherDatagrams::kDrop))) {
    return false;
  }
  matches_ = matches;
  return true;
}

DirectReceiver::Result DirectReceiver::Receive(ShortLcmMessage* out) {
  while (true) {
    const ssize_t got =
        recv(fd_, buffer_.data(), buffer_.size(), MSG_DONTWAIT | MSG_TRUNC);
    if (got < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return Result::kNone;
      throw std::runtime_error(Errno("direct udpm receive failed"));
    }
    const size_t size = static_cast<size_t>(got);
    if (size > buffer_.size()) return Result::kMalformed;  // cannot be LCM
    if (!ParseShortLcmMessage(buffer_.data(), size, out)) {
      return Result::kMalformed;
    }
    for (const ChannelMatch& match : matches_) {
      if (ChannelMatches(match, out->channel)) return Result::kMessage;
    }
    return Result::kMalformed;
  }
}

}  // namespace hbf
