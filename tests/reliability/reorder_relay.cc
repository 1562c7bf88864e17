// hbf-test-reorder-relay: a test transport that disorders LCM traffic.
//
//   hbf-test-reorder-relay --a URL_A --b URL_B [--seed S] [--delay-ms D]
//                          [--duplicate P] [--replay P]
//
// Forwards the sim's and the arbiter's channels (HBF_RUN, HBF_STEP,
// HBF_RUN_END, HBF_CHECKPOINT) from URL_A to URL_B and the learners'
// (HBF_PROPOSAL_*, HBF_LEARNER_STATUS_*, HBF_READY) from URL_B to URL_A.
// Each message is held for a random 0..D ms, so messages close in time
// overtake each other (reordering); with probability P it is sent twice
// (duplication); with probability R a copy is sent again 100-300 ms later
// (a replayed old message). The channel split keeps the relay from
// forwarding its own output. On SIGINT/SIGTERM it prints
// "relay: forwarded N, reordered R, duplicated D, replayed P" and exits 0.
#include <sys/select.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "common/clock.h"
#include "common/random.h"
#include "common/signals.h"

namespace {

struct Held {
  int64_t received_index;
  std::string channel;
  std::vector<uint8_t> data;
  bool to_b;
};

struct Relay {
  std::unique_ptr<lcm::LCM> a, b;
  hbf::Rng rng{1};
  double delay_ms = 15, duplicate = 0.05, replay = 0.01;
  std::multimap<int64_t, Held> queue;  // release time (µs) -> message
  int64_t next_index[2] = {0, 0};
  int64_t forwarded = 0, reordered = 0, duplicated = 0, replayed = 0;

  void Enqueue(const lcm::ReceiveBuffer* rbuf, const std::string& channel,
               bool to_b) {
    const uint8_t* bytes = static_cast<const uint8_t*>(rbuf->data);
    Held h{next_index[to_b ? 1 : 0]++, channel,
           std::vector<uint8_t>(bytes, bytes + rbuf->data_size), to_b};
    const int64_t now = hbf::MonotonicMicros();
    const auto delay = [&] {
      return static_cast<int64_t>(rng.Uniform() * delay_ms * 1000);
    };
    if (rng.Uniform() < duplicate) {
      duplicated++;
      queue.emplace(now + delay(), h);
    }
    if (rng.Uniform() < replay) {
      replayed++;
      Held copy = h;
      copy.received_index = -1;  // not counted as reordered
      queue.emplace(now + 100'000 + static_cast<int64_t>(rng.Uniform() * 2e5),
                    copy);
    }
    queue.emplace(now + delay(), std::move(h));
  }

  void Release() {
    const int64_t now = hbf::MonotonicMicros();
    while (!queue.empty() && queue.begin()->first <= now) {
      Held h = std::move(queue.begin()->second);
      queue.erase(queue.begin());
      if (h.received_index >= 0) {
        // Reordered: an earlier message of the same direction is still held.
        for (const auto& [t, other] : queue) {
          if (other.to_b == h.to_b && other.received_index >= 0 &&
              other.received_index < h.received_index) {
            reordered++;
            break;
          }
        }
      }
      (h.to_b ? b : a)
          ->publish(h.channel, h.data.data(),
                    static_cast<unsigned>(h.data.size()));
      forwarded++;
    }
  }
};

const char* Arg(int argc, char** argv, const char* name, const char* fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
  }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const char* url_a = Arg(argc, argv, "--a", nullptr);
  const char* url_b = Arg(argc, argv, "--b", nullptr);
  if (url_a == nullptr || url_b == nullptr) {
    std::fprintf(stderr, "usage: %s --a URL_A --b URL_B [--seed S] ...\n",
                 argv[0]);
    return 2;
  }
  hbf::InstallStopHandlers();
  Relay relay;
  relay.rng =
      hbf::Rng(std::strtoull(Arg(argc, argv, "--seed", "1"), nullptr, 10));
  relay.delay_ms = std::atof(Arg(argc, argv, "--delay-ms", "15"));
  relay.duplicate = std::atof(Arg(argc, argv, "--duplicate", "0.05"));
  relay.replay = std::atof(Arg(argc, argv, "--replay", "0.01"));
  relay.a = std::make_unique<lcm::LCM>(url_a);
  relay.b = std::make_unique<lcm::LCM>(url_b);
  if (!relay.a->good() || !relay.b->good()) {
    std::fprintf(stderr, "relay: cannot start LCM\n");
    return 1;
  }
  struct Handler {
    Relay* relay;
    bool to_b;
    void On(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
      relay->Enqueue(rbuf, channel, to_b);
    }
  };
  Handler to_b{&relay, true}, to_a{&relay, false};
  for (const char* c :
       {"HBF_RUN", "HBF_STEP", "HBF_RUN_END", "HBF_CHECKPOINT"}) {
    relay.a->subscribe(c, &Handler::On, &to_b)->setQueueCapacity(0);
  }
  for (const char* c :
       {"HBF_PROPOSAL_.*", "HBF_LEARNER_STATUS_.*", "HBF_READY"}) {
    relay.b->subscribe(c, &Handler::On, &to_a)->setQueueCapacity(0);
  }
  std::printf("relay: %s <-> %s\n", url_a, url_b);
  std::fflush(stdout);
  const int fa = relay.a->getFileno(), fb = relay.b->getFileno();
  while (!hbf::StopRequested()) {
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(fa, &fds);
    FD_SET(fb, &fds);
    timeval tv{0, 1000};  // 1 ms: release held messages on time
    if (select(std::max(fa, fb) + 1, &fds, nullptr, nullptr, &tv) > 0) {
      if (FD_ISSET(fa, &fds)) relay.a->handle();
      if (FD_ISSET(fb, &fds)) relay.b->handle();
    }
    relay.Release();
  }
  std::printf(
      "relay: forwarded %lld, reordered %lld, duplicated %lld, "
      "replayed %lld\n",
      static_cast<long long>(relay.forwarded),
      static_cast<long long>(relay.reordered),
      static_cast<long long>(relay.duplicated),
      static_cast<long long>(relay.replayed));
  return 0;
}
