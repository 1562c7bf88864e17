#pragma once

// Raw datagrams for the udpm tests: LCM 1.3.1's short message built by
// hand, and a plain UDP socket to send it (or anything else) to the test
// group, as a stranger on the network would.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hbf {

/// LCM's short message: "LC02", a sequence number, the channel name and
/// its NUL, then `data`.
inline std::vector<uint8_t> ShortLcmDatagram(const std::string& channel,
                                             const std::vector<uint8_t>& data) {
  const uint8_t header[8] = {0x4c, 0x43, 0x30, 0x32, 0, 0, 0, 1};
  std::vector<uint8_t> datagram;
  // Reserved at once: GCC 12 warns falsely about the growing inserts.
  datagram.reserve(sizeof(header) + channel.size() + 1 + data.size());
  datagram.assign(header, header + sizeof(header));
  datagram.insert(datagram.end(), channel.begin(), channel.end());
  datagram.push_back(0);
  datagram.insert(datagram.end(), data.begin(), data.end());
  return datagram;
}

/// Sends `datagram` to LCM's group 239.255.76.67 on `port` with ttl 0.
/// Returns the bytes sent, or -1.
inline ssize_t SendToGroup(int port, const std::vector<uint8_t>& datagram) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return -1;
  unsigned char ttl = 0;
  setsockopt(fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl));
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, "239.255.76.67", &to.sin_addr);
  const ssize_t sent = sendto(fd, datagram.data(), datagram.size(), 0,
                              reinterpret_cast<sockaddr*>(&to), sizeof(to));
  close(fd);
  return sent;
}

}  // namespace hbf
