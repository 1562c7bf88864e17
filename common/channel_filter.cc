#include "common/channel_filter.h"

#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

#include "common/check.h"

namespace hbf {

namespace {

// LCM 1.3.1's wire format: a short message is one datagram of
// magic "LC02" (4 bytes), sequence number (4), the channel name and its
// NUL, then the encoded message.
constexpr uint32_t kLcmShortMagic = 0x4c433032;
constexpr uint32_t kUdpHeaderBytes = 8;
constexpr uint32_t kChannelOffset = kUdpHeaderBytes + 8;
constexpr size_t kMaxChannelBytes = 63;  // LCM_MAX_CHANNEL_NAME_LENGTH
constexpr uint32_t kAcceptAll = 0xffffffffu;
constexpr uint32_t kDrop = 0;

sock_filter Statement(uint16_t code, uint32_t k) {
  return sock_filter{code, 0, 0, k};
}

sock_filter Jump(uint16_t code, uint32_t k, uint8_t jt, uint8_t jf) {
  return sock_filter{code, jt, jf, k};
}

// The bytes a datagram must carry from kChannelOffset on to match `m`.
std::string MatchBytes(const ChannelMatch& m) {
  std::string bytes = m.literal;
  if (!m.prefix) bytes.push_back('\0');  // the channel ends right there
  return bytes;
}

// Instructions of one match's block: a length check, a load and compare per
// chunk of up to 4 bytes (a mismatch skips the rest of the block), accept.
std::vector<sock_filter> MatchBlock(const ChannelMatch& m) {
  const std::string bytes = MatchBytes(m);
  std::vector<std::pair<size_t, size_t>> chunks;  // offset, width
  for (size_t offset = 0; offset < bytes.size();) {
    const size_t left = bytes.size() - offset;
    const size_t width = left >= 4 ? 4 : left >= 2 ? 2 : 1;
    chunks.emplace_back(offset, width);
    offset += width;
  }
  // Instructions after the length check up to and including the ret.
  const size_t rest = 2 * chunks.size() + 1;
  HBF_CHECK(rest < 256);
  std::vector<sock_filter> block;
  block.push_back(Statement(BPF_LD | BPF_W | BPF_LEN, 0));
  block.push_back(Jump(BPF_JMP | BPF_JGE | BPF_K,
                       kChannelOffset + static_cast<uint32_t>(bytes.size()), 0,
                       static_cast<uint8_t>(rest)));
  for (size_t i = 0; i < chunks.size(); ++i) {
    const auto [offset, width] = chunks[i];
    uint32_t value = 0;
    for (size_t b = 0; b < width; ++b) {
      value = (value << 8) | static_cast<uint8_t>(bytes[offset + b]);
    }
    const uint16_t size = width == 4 ? BPF_W : width == 2 ? BPF_H : BPF_B;
    block.push_back(Statement(BPF_LD | size | BPF_ABS,
                              kChannelOffset + static_cast<uint32_t>(offset)));
    // On a mismatch, past the remaining chunks' two instructions and the ret.
    const size_t skip = 2 * (chunks.size() - i - 1) + 1;
    block.push_back(
        Jump(BPF_JMP | BPF_JEQ | BPF_K, value, 0, static_cast<uint8_t>(skip)));
  }
  block.push_back(Statement(BPF_RET | BPF_K, kAcceptAll));
  return block;
}

}  // namespace

std::optional<ChannelMatch> ChannelMatchOf(const std::string& channel_regex) {
  ChannelMatch match;
  std::string literal = channel_regex;
  if (literal.size() >= 2 &&
      literal.compare(literal.size() - 2, 2, ".*") == 0) {
    literal.resize(literal.size() - 2);
    match.prefix = true;
  }
  if (literal.empty() && !match.prefix) return std::nullopt;
  if (literal.size() > kMaxChannelBytes) return std::nullopt;
  for (const char c : literal) {
    if (std::strchr(".[]()*+?{}|^$\\", c) != nullptr || c == '\0') {
      return std::nullopt;
    }
  }
  match.literal = literal;
  return match;
}

bool ChannelMatches(const ChannelMatch& match, const std::string& channel) {
  if (!match.prefix) return channel == match.literal;
  return channel.compare(0, match.literal.size(), match.literal) == 0;
}

std::vector<sock_filter> BuildChannelFilter(
    const std::vector<ChannelMatch>& matches, OtherDatagrams others) {
  HBF_CHECK(!matches.empty());
  std::vector<sock_filter> program;
  // Not a short LCM message (a fragment, or not LCM at all): passed on or
  // dropped, as `others` says.
  program.push_back(Statement(BPF_LD | BPF_W | BPF_ABS, kUdpHeaderBytes));
  program.push_back(Jump(BPF_JMP | BPF_JEQ | BPF_K, kLcmShortMagic, 1, 0));
  program.push_back(Statement(
      BPF_RET | BPF_K, others == OtherDatagrams::kPass ? kAcceptAll : kDrop));
  for (const ChannelMatch& m : matches) {
    HBF_CHECK(m.literal.size() <= kMaxChannelBytes);
    const std::vector<sock_filter> block = MatchBlock(m);
    program.insert(program.end(), block.begin(), block.end());
  }
  program.push_back(Statement(BPF_RET | BPF_K, kDrop));
  return program;
}

std::vector<int> UdpSocketsBoundTo(int port) {
  std::vector<int> fds;
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return fds;
  while (const dirent* entry = readdir(dir)) {
    char* end = nullptr;
    const long fd = std::strtol(entry->d_name, &end, 10);
    if (end == entry->d_name || *end != '\0' || fd == dirfd(dir)) continue;
    struct stat info {};
    if (fstat(static_cast<int>(fd), &info) != 0 || !S_ISSOCK(info.st_mode)) {
      continue;
    }
    int type = 0;
    socklen_t type_size = sizeof(type);
    if (getsockopt(static_cast<int>(fd), SOL_SOCKET, SO_TYPE, &type,
                   &type_size) != 0 ||
        type != SOCK_DGRAM) {
      continue;
    }
    sockaddr_in address{};
    socklen_t address_size = sizeof(address);
    if (getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&address),
                    &address_size) != 0 ||
        address.sin_family != AF_INET) {
      continue;
    }
    if (ntohs(address.sin_port) == port) fds.push_back(static_cast<int>(fd));
  }
  closedir(dir);
  return fds;
}

bool AttachSocketFilter(int fd, const std::vector<sock_filter>& program) {
  if (program.empty() || program.size() > BPF_MAXINSNS) return false;
  sock_fprog fprog{};
  fprog.len = static_cast<unsigned short>(program.size());
  fprog.filter = const_cast<sock_filter*>(program.data());
  return setsockopt(fd, SOL_SOCKET, SO_ATTACH_FILTER, &fprog, sizeof(fprog)) ==
         0;
}

void DetachSocketFilter(int fd) {
  int unused = 0;
  setsockopt(fd, SOL_SOCKET, SO_DETACH_FILTER, &unused, sizeof(unused));
}

}  // namespace hbf
