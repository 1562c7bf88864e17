#pragma once

#include <pthread.h>
#include <sched.h>

namespace hbf {
namespace testing {

/// Runs the calling thread on CPU 0 under `policy` at `priority`, for the
/// priority-inversion tests; false when the scheduler refuses (no root or
/// CAP_SYS_NICE, or CPU 0 not allowed).
inline bool ScheduleOnCpu0(int policy, int priority) {
  cpu_set_t cpu;
  CPU_ZERO(&cpu);
  CPU_SET(0, &cpu);
  if (pthread_setaffinity_np(pthread_self(), sizeof(cpu), &cpu) != 0) {
    return false;
  }
  sched_param param{};
  param.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), policy, &param) == 0;
}

}  // namespace testing
}  // namespace hbf
