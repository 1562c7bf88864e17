// bench_cpu_gaps: how much of its CPU a real-time thread does not get on
// this machine, with nothing of hbf running (figures, not a test;
// docs/real-time.md, "Figures"). One thread per CPU, pinned, at the sim's
// tick priority (SCHED_FIFO 30) where permitted, reads the clock in a
// tight loop; every jump between two readings is time the thread did not
// run: an interrupt, the kernel's own work or, on a virtual machine, the
// hypervisor running something else on the physical CPU. Nothing in hbf
// can be faster than this floor: an observation-to-action latency is a
// chain of wake-ups across both CPUs, and a gap on either CPU while it
// runs lengthens it by the gap.
//
// The threads spin in bursts (90 ms, then 15 ms asleep), under the
// kernel's real-time throttling (95 % of each second), which would
// otherwise show up as gaps of its own. Printed per CPU: the share of the
// time lost in gaps over 10 µs, how many gaps over 0.1, 0.5, 1 and 2 ms a
// minute, the longest, and the share of 30 ms windows in which a gap over
// 1 ms fell (what a 30 ms control step would meet).
//
//   bench_cpu_gaps [--seconds S]
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "common/number_parse.h"
#include "common/thread_priority.h"

namespace {

using Clock = std::chrono::steady_clock;

constexpr int64_t kBurstNs = 90'000'000;
constexpr int64_t kRestNs = 15'000'000;
constexpr int64_t kWindowNs = 30'000'000;
constexpr int64_t kCountedGapNs = 10'000;

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             Clock::now().time_since_epoch())
      .count();
}

struct CpuGaps {
  int cpu = 0;
  bool realtime = false;
  int64_t spun_ns = 0;           // time inside bursts
  int64_t lost_ns = 0;           // in gaps over kCountedGapNs
  std::vector<int64_t> gaps_ns;  // every gap over kCountedGapNs
  int64_t unlisted_gaps = 0;     // beyond the room of gaps_ns
  int64_t windows = 0;           // 30 ms windows spun
  int64_t windows_with_1ms_gap = 0;
};

void Spin(CpuGaps* out, int64_t seconds) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(out->cpu, &set);
  if (pthread_setaffinity_np(pthread_self(), sizeof(set), &set) != 0) {
    std::fprintf(stderr, "bench_cpu_gaps: cannot pin a thread to CPU %d\n",
                 out->cpu);
    std::exit(1);
  }
  sched_param param{};
  param.sched_priority = hbf::kSimFifoPriority;
  out->realtime =
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
  // Room for every gap up front: a vector growing inside the timed loop
  // would copy itself there and count that as a gap of the machine.
  out->gaps_ns.reserve(1 << 20);
  const int64_t end = NowNs() + seconds * 1'000'000'000;
  while (NowNs() < end) {
    const int64_t burst_start = NowNs();
    int64_t prev = burst_start;
    int64_t window_start = burst_start;
    bool window_hit = false;
    while (prev - burst_start < kBurstNs) {
      const int64_t now = NowNs();
      const int64_t gap = now - prev;
      if (gap > kCountedGapNs) {
        out->lost_ns += gap;
        if (out->gaps_ns.size() < out->gaps_ns.capacity()) {
          out->gaps_ns.push_back(gap);
        } else {
          ++out->unlisted_gaps;
        }
        if (gap > 1'000'000) window_hit = true;
      }
      if (now - window_start >= kWindowNs) {
        out->windows++;
        if (window_hit) out->windows_with_1ms_gap++;
        window_start = now;
        window_hit = false;
      }
      prev = now;
    }
    out->spun_ns += prev - burst_start;
    std::this_thread::sleep_for(std::chrono::nanoseconds(kRestNs));
  }
}

}  // namespace

int main(int argc, char** argv) {
  int64_t seconds = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--seconds" && i + 1 < argc) {
      const hbf::Parsed<int64_t> n =
          hbf::ParseInt64(argv[++i], hbf::IntRange{1, 3600});
      if (!n.ok()) {
        std::fprintf(stderr, "bench_cpu_gaps: %s\n",
                     n.Message("--seconds").c_str());
        return 2;
      }
      seconds = n.value;
    } else if (arg == "-h" || arg == "--help") {
      std::printf("usage: bench_cpu_gaps [--seconds S]\n");
      return 0;
    } else {
      std::fprintf(stderr, "bench_cpu_gaps: unknown argument '%s'\n",
                   arg.c_str());
      return 2;
    }
  }
  const int cpus = static_cast<int>(std::thread::hardware_concurrency());
  std::vector<CpuGaps> results(static_cast<size_t>(std::max(1, cpus)));
  std::vector<std::thread> threads;
  for (size_t i = 0; i < results.size(); ++i) {
    results[i].cpu = static_cast<int>(i);
    threads.emplace_back(Spin, &results[i], seconds);
  }
  for (std::thread& t : threads) t.join();
  std::printf("bench_cpu_gaps: %lld s, one spinning thread per CPU\n",
              static_cast<long long>(seconds));
  for (const CpuGaps& r : results) {
    const double minutes = r.spun_ns / 60e9;
    auto per_minute = [&](int64_t over_ns) {
      return std::count_if(r.gaps_ns.begin(), r.gaps_ns.end(),
                           [&](int64_t g) { return g > over_ns; }) /
             std::max(minutes, 1e-9);
    };
    const int64_t longest =
        r.gaps_ns.empty()
            ? 0
            : *std::max_element(r.gaps_ns.begin(), r.gaps_ns.end());
    std::printf(
        "CPU %d (%s): lost %.2f %% of the time in gaps over 10 us; gaps a "
        "minute: over 0.1 ms %.0f, over 0.5 ms %.1f, over 1 ms %.1f, over 2 "
        "ms %.1f; longest %.3f ms; 30 ms windows with a gap over 1 ms: "
        "%.2f %% of %lld\n",
        r.cpu, r.realtime ? "SCHED_FIFO 30" : "normal priority: not permitted",
        100.0 * r.lost_ns / std::max<int64_t>(1, r.spun_ns),
        per_minute(100'000), per_minute(500'000), per_minute(1'000'000),
        per_minute(2'000'000), longest / 1e6,
        100.0 * r.windows_with_1ms_gap / std::max<int64_t>(1, r.windows),
        static_cast<long long>(r.windows));
    if (r.unlisted_gaps > 0) {
      std::printf(
          "CPU %d: %lld more gaps over 10 us were not kept, so the counts "
          "and the longest above leave them out (the lost time counts "
          "them)\n",
          r.cpu, static_cast<long long>(r.unlisted_gaps));
    }
  }
  return 0;
}
