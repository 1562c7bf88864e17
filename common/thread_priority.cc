#include "common/thread_priority.h"

#include <dirent.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace hbf {

namespace {

pid_t ThreadId() { return static_cast<pid_t>(::syscall(SYS_gettid)); }

std::string Refusal(int error) {
  return std::string("refused (") + std::strerror(error) +
         (error == EPERM ? ": needs root or CAP_SYS_NICE" : "") + ")";
}

// "0-3,6" for the CPUs in `set`.
std::string CpuList(const cpu_set_t& set) {
  std::string list;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (!CPU_ISSET(cpu, &set)) continue;
    int last = cpu;
    while (last + 1 < CPU_SETSIZE && CPU_ISSET(last + 1, &set)) last++;
    if (!list.empty()) list += ",";
    list += std::to_string(cpu);
    if (last > cpu) list += "-" + std::to_string(last);
    cpu = last;
  }
  return list;
}

}  // namespace

std::vector<pid_t> ProcessThreads() {
  std::vector<pid_t> tids;
  if (DIR* dir = ::opendir("/proc/self/task")) {
    while (const dirent* entry = ::readdir(dir)) {
      const long tid = std::strtol(entry->d_name, nullptr, 10);
      if (tid > 0) tids.push_back(static_cast<pid_t>(tid));
    }
    ::closedir(dir);
  }
  if (tids.empty()) tids.push_back(ThreadId());
  return tids;
}

PriorityGrant MakeProcessRealtime(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  int moved = 0;
  int error = 0;
  for (const pid_t tid : ProcessThreads()) {
    if (::sched_setscheduler(tid, SCHED_FIFO, &param) == 0) {
      moved++;
    } else if (error == 0) {
      error = errno;
    }
  }
  PriorityGrant grant;
  grant.granted = moved > 0 && error == 0;
  grant.what = "SCHED_FIFO " + std::to_string(priority) + ": " +
               (grant.granted ? "granted" : Refusal(error));
  return grant;
}

PriorityGrant MakeThreadBackground() {
  sched_param param{};
  PriorityGrant grant;
  if (::sched_setscheduler(ThreadId(), SCHED_IDLE, &param) == 0) {
    grant.granted = true;
    grant.what = "SCHED_IDLE: granted";
    return grant;
  }
  const int error = errno;
  // A thread may always lower its own priority.
  ::sched_setscheduler(ThreadId(), SCHED_OTHER, &param);
  grant.granted =
      ::setpriority(PRIO_PROCESS, static_cast<id_t>(ThreadId()), 19) == 0;
  grant.what = "SCHED_IDLE " + Refusal(error) + ", nice 19" +
               (grant.granted ? " instead" : " refused too");
  return grant;
}

PriorityGrant PinThreadToCpu(int index) {
  PriorityGrant grant;
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (::sched_getaffinity(0, sizeof(allowed), &allowed) != 0) {
    grant.what = "CPU affinity unknown (" + std::string(std::strerror(errno)) +
                 "): not pinned";
    return grant;
  }
  const int n = CPU_COUNT(&allowed);
  if (n < 1 || index < 0) {
    grant.what = "not pinned";
    return grant;
  }
  int chosen = -1;
  for (int cpu = 0, seen = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &allowed) && seen++ == index % n) {
      chosen = cpu;
      break;
    }
  }
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(chosen, &one);
  grant.granted = ::sched_setaffinity(0, sizeof(one), &one) == 0;
  grant.what = grant.granted ? "CPU " + std::to_string(chosen) + " (of " +
                                   CpuList(allowed) + ")"
                             : "CPU " + std::to_string(chosen) + " refused (" +
                                   std::strerror(errno) + "): not pinned";
  return grant;
}

PriorityGrant MakeThreadNormal() { return MakeThreadNormal(ThreadId()); }

PriorityGrant MakeThreadNormal(pid_t tid) {
  sched_param param{};
  PriorityGrant grant;
  grant.granted = ::sched_setscheduler(tid, SCHED_OTHER, &param) == 0;
  grant.what = grant.granted ? "SCHED_OTHER: granted" : Refusal(errno);
  return grant;
}

}  // namespace hbf
