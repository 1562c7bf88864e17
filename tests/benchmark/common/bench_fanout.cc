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
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "common/direct_receiver.h"
#include "common/number_parse.h"
#include "tests/common/raw_datagram.h"

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kPort = 7693;
constexpr const char* kUrl = "udpm://239.255.76.67:7693?ttl=0";

[[noreturn]] void Die(const std::string& what) {
  std::fprintf(stderr, "bench_fanout: %s: %s\n", what.c_str(),
               std::strerror(errno));
  std::exit(1);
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
  // hbf's own direct-receive socket (joined to the group, bound to the
  // port, with its kernel filter), taking a channel that is never sent.
  const auto open_listener = [] {
    std::string why;
    auto listener =
        hbf::DirectReceiver::Open(kUrl, {{"HBF_NEVER_SENT", false}}, 0, &why);
    if (!listener) {
      std::fprintf(stderr, "bench_fanout: %s (is there a multicast route?)\n",
                   why.c_str());
      std::exit(1);
    }
    return listener;
  };
  const int sender = socket(AF_INET, SOCK_DGRAM, 0);
  if (sender < 0) Die("socket");
  const unsigned char ttl = 0, loop = 1;
  setsockopt(sender, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl));
  setsockopt(sender, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop));
  sockaddr_in group{};
  group.sin_family = AF_INET;
  group.sin_port = htons(kPort);
  inet_pton(AF_INET, "239.255.76.67", &group.sin_addr);
  const std::vector<uint8_t> datagram = hbf::ShortLcmDatagram(
      "HBF_PROPOSAL_03",
      std::vector<uint8_t>(static_cast<size_t>(bytes), 0x5a));

  std::printf(
      "one send of a %zu-byte datagram, K listening sockets that "
      "drop it in their filters (%lld sends each)\n",
      datagram.size(), static_cast<long long>(sends));
  std::printf("%6s %10s %10s %10s\n", "K", "p50 us", "p99 us", "mean us");
  std::vector<std::unique_ptr<hbf::DirectReceiver>> listeners;
  for (const int k : {0, 1, 4, 16, 37, 64}) {
    while (static_cast<int>(listeners.size()) < k) {
      listeners.push_back(open_listener());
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
  close(sender);
  return 0;
}
