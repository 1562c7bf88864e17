// bench_step_chain: the floor of a real-time step's observation-to-action
// latency on this host, with no hbf code in the chain (figures, not a test;
// docs/real-time.md, "Figures"). It builds the chain of a real-time run out
// of bare processes and sockets: a "sim" process ticks on the wall clock and
// sends a step datagram; M "member" processes, each a SCHED_FIFO acting
// thread beside a SCHED_IDLE "training" thread, read it, run the forward
// pass of a 3-400-300-1 network (the pendulum good group's widest actor)
// and send a proposal; an "arbiter" process waits for all M and sends the
// final action, which the sim times. Each hop is one UDP datagram on its
// own multicast port on loopback (no fan-out to sockets that drop it, no
// LCM, no channel filter, no serialisation), so what the chain costs here
// beyond what an hbf run costs is the machine's: its wake-ups and kernel
// entries with M + 2 processes on the CPUs. Run it in a private network
// namespace (tests/tools/run_in_netns.sh), as every benchmark here, as root
// (SCHED_FIFO).
//
//   bench_step_chain [--members M] [--steps N] [--period-ms P]
//                    [--train-duty F] [--train-mib S] [--huge-pages] [--pin]
//
// --train-duty F: the share of each CPU's time in every period that the
// training threads together try to use (0: no training threads; 1: always
// busy, the overload case). --train-mib S: each training thread reads
// random rows of a buffer of S MiB besides its matrix products, as replay
// sampling does (default 32). --huge-pages: that buffer in transparent
// huge pages (MADV_HUGEPAGE), as run.huge_pages does for a learner's heap.
// --pin: member k's threads on CPU k mod n, as run.pin_members does for
// the acting threads.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "common/memory_monitor.h"
#include "common/number_parse.h"
#include "common/thread_priority.h"
#include "run/latency_record.h"

namespace {

constexpr const char* kGroup = "239.255.76.69";
constexpr int kStepPort = 7711;      // sim -> members
constexpr int kProposalPort = 7712;  // members -> arbiter
constexpr int kFinalPort = 7713;     // arbiter -> sim
constexpr int kWarmupSteps = 100;

struct Datagram {
  int64_t step;
  int32_t member;
  float value[3];
};

[[noreturn]] void Die(const std::string& what) {
  std::fprintf(stderr, "bench_step_chain: %s: %s\n", what.c_str(),
               std::strerror(errno));
  std::exit(1);
}

int64_t NowNs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

int64_t ThreadCpuNs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

sockaddr_in GroupAddress(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (inet_pton(AF_INET, kGroup, &a.sin_addr) != 1) Die("inet_pton");
  return a;
}

int ReceiveSocket(int port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) Die("socket");
  const int one = 1;
  if (setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one)) != 0) {
    Die("SO_REUSEADDR");
  }
  sockaddr_in bind_to{};
  bind_to.sin_family = AF_INET;
  bind_to.sin_port = htons(static_cast<uint16_t>(port));
  bind_to.sin_addr.s_addr = htonl(INADDR_ANY);
  if (bind(fd, reinterpret_cast<sockaddr*>(&bind_to), sizeof(bind_to)) != 0) {
    Die("bind");
  }
  ip_mreq join{};
  join.imr_multiaddr = GroupAddress(port).sin_addr;
  join.imr_interface.s_addr = htonl(INADDR_LOOPBACK);
  if (setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof(join)) != 0) {
    Die("IP_ADD_MEMBERSHIP (is there a multicast route on lo?)");
  }
  return fd;
}

int SendSocket() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) Die("socket");
  const unsigned char ttl = 0;
  setsockopt(fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl));
  const unsigned char loop = 1;
  setsockopt(fd, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop));
  in_addr lo{};
  lo.s_addr = htonl(INADDR_LOOPBACK);
  if (setsockopt(fd, IPPROTO_IP, IP_MULTICAST_IF, &lo, sizeof(lo)) != 0) {
    Die("IP_MULTICAST_IF");
  }
  return fd;
}

void Send(int fd, int port, const Datagram& d) {
  const sockaddr_in to = GroupAddress(port);
  if (sendto(fd, &d, sizeof(d), 0, reinterpret_cast<const sockaddr*>(&to),
             sizeof(to)) != static_cast<ssize_t>(sizeof(d))) {
    Die("sendto");
  }
}

void MakeFifo(int priority) {
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    Die("SCHED_FIFO (run as root)");
  }
}

void PinTo(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof(set), &set) != 0) Die("sched_setaffinity");
}

// A dense 3-400-300-1 network with ReLU hidden layers and a tanh output,
// float32 as hbf's actors: its forward pass is the member's own work.
class Actor {
 public:
  Actor() : w1_(3 * 400), w2_(400 * 300), w3_(300), h1_(400), h2_(300) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-0.05f, 0.05f);
    for (float& w : w1_) w = u(rng);
    for (float& w : w2_) w = u(rng);
    for (float& w : w3_) w = u(rng);
  }
  float Forward(const float* x) {
    for (int j = 0; j < 400; ++j) {
      float s = 0;
      for (int i = 0; i < 3; ++i) s += w1_[i * 400 + j] * x[i];
      h1_[j] = std::max(s, 0.0f);
    }
    std::fill(h2_.begin(), h2_.end(), 0.0f);
    for (int i = 0; i < 400; ++i) {
      const float h = h1_[i];
      const float* row = &w2_[static_cast<size_t>(i) * 300];
      for (int j = 0; j < 300; ++j) h2_[j] += row[j] * h;
    }
    float out = 0;
    for (int j = 0; j < 300; ++j) out += w3_[j] * std::max(h2_[j], 0.0f);
    return std::tanh(out);
  }

 private:
  std::vector<float> w1_, w2_, w3_, h1_, h2_;
};

struct Training {
  double duty = 0.5;  // of each period, this thread's CPU time
  int64_t period_ns = 0;
  size_t replay_mib = 32;
  bool huge_pages = false;
};

// `mib` MiB of floats, 2 MiB-aligned, in huge pages or kept out of them.
float* ReplayBuffer(size_t mib, bool huge_pages) {
  constexpr size_t kHuge = size_t{2} << 20;
  const size_t bytes = mib << 20;
  void* raw = mmap(nullptr, bytes + kHuge, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) Die("mmap");
  const uintptr_t aligned =
      (reinterpret_cast<uintptr_t>(raw) + kHuge - 1) & ~(kHuge - 1);
  auto* buffer = reinterpret_cast<float*>(aligned);
  // Refused where the kernel has no huge pages: the figures then say
  // nothing about them (the learner says so in its log; this does not).
  madvise(buffer, bytes, huge_pages ? MADV_HUGEPAGE : MADV_NOHUGEPAGE);
  std::fill(buffer, buffer + bytes / sizeof(float), 1.0f);
  return buffer;
}

// Stands in for replay updates: 64 x 400 x 300 matrix products and random
// reads from a "replay memory", for `duty` of every period of its CPU time
// (always, when duty is 1), at SCHED_IDLE.
void Train(Training t) {
  const double duty = t.duty;
  const int64_t period_ns = t.period_ns;
  sched_param p{};
  pthread_setschedparam(pthread_self(), SCHED_IDLE, &p);
  std::vector<float> a(64 * 400, 0.01f), b(400 * 300, 0.02f), c(64 * 300);
  const size_t replay_size = (t.replay_mib << 20) / sizeof(float);
  const float* replay = ReplayBuffer(t.replay_mib, t.huge_pages);
  std::mt19937 rng(11);
  const int64_t budget = static_cast<int64_t>(duty * period_ns);
  int64_t window = NowNs() / period_ns;
  int64_t used_at_window = ThreadCpuNs();
  float sink = 0;
  for (;;) {
    for (int r = 0; r < 64; ++r) {  // one 64 x 400 x 300 product
      for (int j = 0; j < 300; ++j) c[r * 300 + j] = 0;
      for (int i = 0; i < 400; ++i) {
        const float x = a[r * 400 + i];
        for (int j = 0; j < 300; ++j) c[r * 300 + j] += x * b[i * 300 + j];
      }
    }
    for (int k = 0; k < 64; ++k) sink += replay[rng() % replay_size];
    a[0] = c[0] * 1e-9f + sink * 1e-12f;
    if (duty >= 1.0) continue;
    if (ThreadCpuNs() - used_at_window >= budget) {
      const int64_t next = (window + 1) * period_ns;
      const timespec until{static_cast<time_t>(next / 1'000'000'000),
                           static_cast<long>(next % 1'000'000'000)};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr);
    }
    const int64_t now_window = NowNs() / period_ns;
    if (now_window != window) {
      window = now_window;
      used_at_window = ThreadCpuNs();
    }
  }
}

[[noreturn]] void Member(int member, const Training& training, bool train) {
  const int in = ReceiveSocket(kStepPort);
  const int out = SendSocket();
  MakeFifo(hbf::kLearnerFifoPriority);
  Actor actor;
  if (train) std::thread(Train, training).detach();
  Datagram d{};
  for (;;) {
    if (recv(in, &d, sizeof(d), 0) != static_cast<ssize_t>(sizeof(d))) {
      Die("member recv");
    }
    d.value[0] = actor.Forward(d.value);
    d.member = member;
    Send(out, kProposalPort, d);
  }
}

[[noreturn]] void Arbiter(int members) {
  const int in = ReceiveSocket(kProposalPort);
  const int out = SendSocket();
  MakeFifo(hbf::kArbiterFifoPriority);
  int64_t step = -1;
  int got = 0;
  float sum = 0;
  Datagram d{};
  for (;;) {
    if (recv(in, &d, sizeof(d), 0) != static_cast<ssize_t>(sizeof(d))) {
      Die("arbiter recv");
    }
    if (d.step != step) {  // a late member's old step starts nothing
      if (d.step < step) continue;
      step = d.step;
      got = 0;
      sum = 0;
    }
    sum += d.value[0];
    if (++got == members) {
      d.value[0] = sum / static_cast<float>(members);
      d.member = -1;
      Send(out, kFinalPort, d);
    }
  }
}

template <class T>
bool ParseFlag(const char* flag, const hbf::Parsed<T>& parsed, T* out) {
  if (!parsed.ok()) {
    std::fprintf(stderr, "bench_step_chain: %s\n",
                 parsed.Message(flag).c_str());
    return false;
  }
  *out = parsed.value;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int64_t members = 16;
  int64_t steps = 3000;
  double period_ms = 30;
  double duty = 0.5;
  int64_t train_mib = 32;
  bool huge_pages = false;
  bool pin = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    bool ok = true;
    if (arg == "--members" && has_value) {
      ++i;
      ok = ParseFlag("--members",
                     hbf::ParseInt64(argv[i], hbf::IntRange{1, 64}), &members);
    } else if (arg == "--steps" && has_value) {
      ++i;
      ok = ParseFlag("--steps",
                     hbf::ParseInt64(argv[i], hbf::IntRange{1, 1'000'000}),
                     &steps);
    } else if (arg == "--period-ms" && has_value) {
      ++i;
      ok = ParseFlag(
          "--period-ms",
          hbf::ParseDouble(argv[i], hbf::DoubleRange::Closed(1, 1000)),
          &period_ms);
    } else if (arg == "--train-duty" && has_value) {
      ++i;
      ok = ParseFlag("--train-duty",
                     hbf::ParseDouble(argv[i], hbf::DoubleRange::Closed(0, 1)),
                     &duty);
    } else if (arg == "--train-mib" && has_value) {
      ++i;
      ok = ParseFlag("--train-mib",
                     hbf::ParseInt64(argv[i], hbf::IntRange{1, 1024}),
                     &train_mib);
    } else if (arg == "--huge-pages") {
      huge_pages = true;
    } else if (arg == "--pin") {
      pin = true;
    } else if (arg == "-h" || arg == "--help") {
      std::printf(
          "usage: bench_step_chain [--members M] [--steps N] [--period-ms "
          "P] [--train-duty F] [--train-mib S] [--huge-pages] [--pin]\n");
      return 0;
    } else {
      std::fprintf(stderr, "bench_step_chain: unknown argument '%s'\n",
                   arg.c_str());
      return 2;
    }
    if (!ok) return 2;
  }
  const int cpus = std::max(1u, std::thread::hardware_concurrency());
  const int64_t period_ns = static_cast<int64_t>(period_ms * 1e6);
  // The training threads together use `duty` of every CPU: one per member
  // at duty * cpus / members each, or none.
  const double member_duty =
      std::min(1.0, duty * cpus / static_cast<double>(members));

  const int final_in = ReceiveSocket(kFinalPort);
  const int step_out = SendSocket();
  std::vector<pid_t> children;
  for (int m = 0; m < members; ++m) {
    const pid_t pid = fork();
    if (pid < 0) Die("fork");
    if (pid == 0) {
      if (pin) PinTo(m % cpus);
      Training training;
      training.duty = duty >= 1 ? 1.0 : member_duty;
      training.period_ns = period_ns;
      training.replay_mib = static_cast<size_t>(train_mib);
      training.huge_pages = huge_pages;
      Member(m, training, duty > 0);
    }
    children.push_back(pid);
  }
  const pid_t arbiter = fork();
  if (arbiter < 0) Die("fork");
  if (arbiter == 0) Arbiter(static_cast<int>(members));
  children.push_back(arbiter);
  MakeFifo(hbf::kSimFifoPriority);
  usleep(300'000);  // every socket joined

  const timeval wait{0, static_cast<suseconds_t>(period_ns / 1000 * 2 / 3)};
  setsockopt(final_in, SOL_SOCKET, SO_RCVTIMEO, &wait, sizeof(wait));
  // Measured as hbf-sim measures a run's (run/latency_record.h), so that
  // the two p99s compare.
  hbf::LatencyRecord latency;
  // And split by the machine's memory monitor, as hbf-sim splits a run's
  // (docs/real-time.md, "The machine's memory monitor").
  const hbf::MemoryMonitors monitors = hbf::FindMemoryMonitors();
  hbf::MemoryMonitorWatch monitor_watch(monitors.pids);
  hbf::LatencyRecord after_monitor, other;
  int64_t missed = 0;
  int64_t next = NowNs() + period_ns;
  for (int64_t step = 0; step < steps + kWarmupSteps; ++step) {
    const timespec until{static_cast<time_t>(next / 1'000'000'000),
                         static_cast<long>(next % 1'000'000'000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr);
    next += period_ns;
    Datagram d{};
    d.step = step;
    d.member = -1;
    d.value[0] = std::sin(0.01f * step);
    d.value[1] = std::cos(0.01f * step);
    d.value[2] = 0.1f;
    const int64_t sent = NowNs();
    Send(step_out, kStepPort, d);
    bool answered = false;
    for (;;) {
      Datagram r{};
      const ssize_t n = recv(final_in, &r, sizeof(r), 0);
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      if (n != static_cast<ssize_t>(sizeof(r))) Die("sim recv");
      if (r.step == step) {
        answered = true;
        break;
      }
    }
    const bool monitor_ran = monitor_watch.RanSinceLastAsked();
    if (step < kWarmupSteps) continue;
    if (answered) {
      const int64_t us = (NowNs() - sent) / 1000;
      latency.Add(us);
      (monitor_ran ? after_monitor : other).Add(us);
    } else {
      missed++;
    }
  }
  for (pid_t pid : children) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  char training_what[160];
  std::snprintf(training_what, sizeof(training_what),
                "%.0f %% of each CPU (SCHED_IDLE), %lld MiB of replay each "
                "on %s pages",
                duty * 100, static_cast<long long>(train_mib),
                huge_pages ? "huge" : "4 KiB");
  if (latency.count() == 0) {
    std::printf("bench_step_chain: no step answered (%lld missed)\n",
                static_cast<long long>(missed));
    return 1;
  }
  std::printf(
      "bench_step_chain: %lld members%s on %d CPUs, %.1f ms period, "
      "training %s, %lld steps after %d of warm-up\n",
      static_cast<long long>(members), pin ? " (pinned)" : "", cpus, period_ms,
      duty > 0 ? training_what : "off", static_cast<long long>(steps),
      kWarmupSteps);
  std::printf(
      "observation to action: p50 %.3f ms, p90 %.3f ms, p99 %.3f ms, max "
      "%.3f ms; unanswered within 2/3 of the period: %lld\n",
      latency.Quantile(0.5) / 1e3, latency.Quantile(0.9) / 1e3,
      latency.Quantile(0.99) / 1e3, latency.Quantile(1.0) / 1e3,
      static_cast<long long>(missed));
  if (after_monitor.count() > 0) {
    std::printf(
        "%s\n  the %lld steps right after it ran: %s\n  the other "
        "%lld steps: %s\n",
        monitors.Describe().c_str(),
        static_cast<long long>(after_monitor.count()),
        hbf::DescribeLatency(after_monitor.Summarize()).c_str(),
        static_cast<long long>(other.count()),
        hbf::DescribeLatency(other.Summarize()).c_str());
  }
  return 0;
}
