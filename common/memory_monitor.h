#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hbf {

// The machine's memory monitors (docs/real-time.md, "The machine's memory
// monitor").
//
// DAMON, the kernel's data access monitor, samples which memory is in use
// by clearing the accessed bits of page-table entries at its sampling
// interval, from a kernel thread (kdamond) of its own; virtual machines run
// it to give cold memory back to their host. On this project's machine
// (a virtual machine with shadow page tables) each process pays once, at
// its first run after a sample (docs/real-time.md, "Figures"). A
// real-time run says so, marks the ticks right after a sample, and wakes
// its processes between two ticks to pay it there (run/monitor_wakeup.h);
// a real-time machine should not run one.

struct MemoryMonitors {
  int running = 0;                 // kdamonds whose state is "on"
  int64_t shortest_sample_us = 0;  // of their contexts; 0 when unknown
  std::vector<int64_t> pids;       // of the running kdamond threads, known

  /// One line for the run's output, "" when none runs, e.g. "this machine
  /// runs a DAMON memory monitor (1 kdamond, sampling every 500 ms): ...".
  std::string Describe() const;
};

/// Where DAMON's sysfs interface is: /sys/kernel/mm/damon/admin, or the
/// folder $HBF_DAMON_ADMIN names (a test's monitor of its own: a folder of
/// the same layout whose kdamond is a process of the test's).
std::string DamonAdminDir();

/// Reads DAMON's sysfs interface (Linux 5.18 and later): kdamonds/N/state,
/// kdamonds/N/pid and kdamonds/N/contexts/M/monitoring_attrs/intervals/
/// sample_us under `damon_admin`. Never throws: no interface, or one this
/// process may not read, reads as no monitor.
MemoryMonitors FindMemoryMonitors(
    const std::string& damon_admin = DamonAdminDir());

/// Tells, each time it is asked, whether any of the monitor's threads got a
/// CPU since the last time (the run count of /proc/PID/schedstat, the third
/// field; world-readable), so that a real-time run can tell the ticks right
/// after a sample from the others. One read of an open file per thread and
/// call. Threads whose file cannot be read are left out.
class MemoryMonitorWatch {
 public:
  /// Watches the schedstat files of `pids` under `proc` (/proc).
  explicit MemoryMonitorWatch(const std::vector<int64_t>& pids,
                              const std::string& proc = "/proc");
  ~MemoryMonitorWatch();
  MemoryMonitorWatch(const MemoryMonitorWatch&) = delete;
  MemoryMonitorWatch& operator=(const MemoryMonitorWatch&) = delete;

  /// Whether any of the threads got a CPU since the last call (or since
  /// the watch was made).
  bool RanSinceLastAsked();
  /// How many threads it watches.
  int watched() const { return static_cast<int>(files_.size()); }

 private:
  struct Watched {
    int fd;
    int64_t runs;
  };
  std::vector<Watched> files_;
};

}  // namespace hbf
