// bench_fanout: what one multicast datagram costs its sender when many
// sockets on the host listen on the run's group and port (figures, not a
// test; docs/real-time.md, "Figures"). Every process of a run shares one
// group and port, so the kernel hands each datagram to every socket bound
// there (in a 16-member run: two per learner, the sim's, the arbiter's, the
// logger's), runs each socket's channel filter and drops it where the
// channel is not wanted, and on loopback it does that in the sender's own
// system call. This measures the time of one send of a proposal-sized
// short LCM message with K such sockets whose filters drop it. Run it in a
// private network namespace (tests/tools/run_in_netns.sh), as every
// benchmark here.
//
//   bench_fanout [--sends N] [--bytes B]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "common/channel_filter.h"
#include "common/number_parse.h"

namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kGroup = "239.255.76.67";
constexpr int kPort = 7693;

[[noreturn]] void Die(const std::string& what) {
  std::fprintf(stderr, "bench_fanout: %s: %s\n", what.c_str(),
               std::strerror(errno));
  std::exit(1);
}

sockaddr_in GroupAddress() {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(kPort);
  inet_pton(AF_INET, kGroup, &addr.sin_addr);
  return addr;
}

// A socket joined to the group on the port, as LCM's and hbf's direct
// receive sockets are, whose kernel filter takes only a channel that is
// never sent.
int OpenListener() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) Die("socket");
  const int one = 1;
  if (setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one)) != 0) {
    Die("SO_REUSEADDR");
  }
  sockaddr_in bind_addr{};
  bind_addr.sin_family = AF_INET;
  bind_addr.sin_port = htons(kPort);
  bind_addr.sin_addr.s_addr = htonl(INADDR_ANY);
  if (bind(fd, reinterpret_cast<sockaddr*>(&bind_addr), sizeof(bind_addr)) !=
      0) {
    Die("bind");
  }
  ip_mreq mreq{};
  inet_pton(AF_INET, kGroup, &mreq.imr_multiaddr);
  mreq.imr_interface.s_addr = htonl(INADDR_ANY);
  if (setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof(mreq)) != 0) {
    Die("IP_ADD_MEMBERSHIP (is there a multicast route?)");
  }
  const auto program = hbf::BuildChannelFilter({{"HBF_NEVER_SENT", false}},
                                               hbf::OtherDatagrams::kDrop);
  if (!hbf::AttachSocketFilter(fd, program)) Die("SO_ATTACH_FILTER");
  return fd;
}

// A short LCM message (LCM 1.3.1's "LC02" header: magic, sequence number,
// the channel's name and its NUL, then the payload) on `channel`.
std::vector<uint8_t> ShortMessage(const std::string& channel, int bytes) {
  std::vector<uint8_t> datagram = {0x4c, 0x43, 0x30, 0x32, 0, 0, 0, 0};
  datagram.insert(datagram.end(), channel.begin(), channel.end());
  datagram.push_back(0);
  datagram.resize(datagram.size() + static_cast<size_t>(bytes), 0x5a);
  return datagram;
}

double Quantile(const std::vector<double>& sorted, double q) {
  const size_t i =
      std::min(sorted.size() - 1,
               static_cast<size_t>(q * static_cast<double>(sorted.size())));
  return sorted[i];
}

}  // namespace

int main(int argc, char** argv) {
  int64_t sends = 20000;
  int64_t bytes = 300;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--sends" || arg == "--bytes") && i + 1 < argc) {
      const hbf::Parsed<int64_t> n = hbf::ParseInt64(
          argv[++i], arg == "--sends" ? hbf::IntRange{100, 100000000}
                                      : hbf::IntRange{0, 60000});
      if (!n.ok()) {
        std::fprintf(stderr, "bench_fanout: %s\n", n.Message(arg).c_str());
        return 2;
      }
      (arg == "--sends" ? sends : bytes) = n.value;
    } else {
      std::fprintf(stderr, "usage: bench_fanout [--sends N] [--bytes B]\n");
      return 2;
    }
  }
  const int sender = socket(AF_INET, SOCK_DGRAM, 0);
  if (sender < 0) Die("socket");
  const unsigned char ttl = 0, loop = 1;
  setsockopt(sender, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl));
  setsockopt(sender, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop));
  const sockaddr_in group = GroupAddress();
  const std::vector<uint8_t> datagram =
      ShortMessage("HBF_PROPOSAL_03", static_cast<int>(bytes));

  std::printf(
      "one send of a %zu-byte datagram, K listening sockets that "
      "drop it in their filters (%lld sends each)\n",
      datagram.size(), static_cast<long long>(sends));
  std::printf("%6s %10s %10s %10s\n", "K", "p50 us", "p99 us", "mean us");
  std::vector<int> listeners;
  for (const int k : {0, 1, 4, 16, 37, 64}) {
    while (static_cast<int>(listeners.size()) < k) {
      listeners.push_back(OpenListener());
    }
    std::vector<double> us;
    us.reserve(static_cast<size_t>(sends));
    for (int64_t i = 0; i < sends; ++i) {
      const auto start = Clock::now();
      if (sendto(sender, datagram.data(), datagram.size(), 0,
                 reinterpret_cast<const sockaddr*>(&group),
                 sizeof(group)) != static_cast<ssize_t>(datagram.size())) {
        Die("sendto");
      }
      us.push_back(
          std::chrono::duration<double, std::micro>(Clock::now() - start)
              .count());
    }
    double sum = 0;
    for (const double x : us) sum += x;
    std::sort(us.begin(), us.end());
    std::printf("%6d %10.2f %10.2f %10.2f\n", k, Quantile(us, 0.5),
                Quantile(us, 0.99), sum / static_cast<double>(us.size()));
  }
  for (const int fd : listeners) close(fd);
  close(sender);
  return 0;
}
