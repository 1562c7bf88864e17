#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace hbf {

/// Real-time priorities of hbf's control threads (docs/real-time.md,
/// "Scheduling"): a plant process's tick loop (the clock of the run) above
/// the sim's tick thread above the learners' acting threads above the
/// arbiter, all above every normal thread. The arbiter is below the
/// learners because it can decide only once their proposals are in: below
/// them it takes the proposals in a few wake-ups after they are sent,
/// instead of preempting a member for each one (a context switch costs
/// tens of microseconds on a virtual machine).
constexpr int kPlantFifoPriority = 31;
constexpr int kSimFifoPriority = 30;
constexpr int kLearnerFifoPriority = 29;
constexpr int kArbiterFifoPriority = 28;

/// What was asked of the scheduler and what it granted.
struct PriorityGrant {
  bool granted = false;
  std::string what;  // e.g. "SCHED_FIFO 30 for 2 threads: granted"
};

/// Moves every thread of this process (the caller and the threads it
/// started so far, e.g. LCM's receive thread) to SCHED_FIFO at `priority`.
/// Threads started later inherit it. Never throws: without root or
/// CAP_SYS_NICE the scheduler refuses, and the grant says why.
PriorityGrant MakeProcessRealtime(int priority);

/// Moves the calling thread to SCHED_IDLE (it runs only when nothing else
/// wants the CPU), or, where that is refused, to nice 19.
PriorityGrant MakeThreadBackground();

/// Moves the calling thread back to normal scheduling (SCHED_OTHER, nice
/// 0), e.g. a heartbeat thread started by a real-time thread.
PriorityGrant MakeThreadNormal();

/// The same for thread `tid` of this process, e.g. LCM's receive thread
/// where the control path does not pass through it (LcmBus::
/// receive_thread()).
PriorityGrant MakeThreadNormal(pid_t tid);

/// Keeps the calling thread to one of the CPUs it may run on (its affinity
/// mask, e.g. as `taskset` or a cpuset left it): the (`index` mod n)-th of
/// those n. Threads it starts later inherit that CPU. `what` says which,
/// e.g. "CPU 1 (of 0-1)"; never throws.
PriorityGrant PinThreadToCpu(int index);

/// The kernel's ids of this process's threads (/proc/self/task).
std::vector<pid_t> ProcessThreads();

}  // namespace hbf
