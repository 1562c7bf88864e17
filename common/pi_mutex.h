#pragma once

#include <pthread.h>

#include "common/check.h"

namespace hbf {

/// A mutex with priority inheritance (PTHREAD_PRIO_INHERIT): a thread that
/// holds it runs at the priority of the highest thread waiting for it.
/// Shared between a SCHED_FIFO control thread and a SCHED_IDLE training
/// thread, a plain mutex would let the control thread wait for as long as
/// the idle thread is not scheduled (priority inversion; docs/real-time.md,
/// "Scheduling"). BasicLockable and Lockable: use it with std::lock_guard,
/// std::unique_lock and std::condition_variable_any.
class PiMutex {
 public:
  PiMutex() {
    pthread_mutexattr_t attr;
    HBF_CHECK(pthread_mutexattr_init(&attr) == 0);
    HBF_CHECK(pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT) == 0);
    HBF_CHECK(pthread_mutex_init(&mutex_, &attr) == 0);
    pthread_mutexattr_destroy(&attr);
  }
  ~PiMutex() { pthread_mutex_destroy(&mutex_); }
  PiMutex(const PiMutex&) = delete;
  PiMutex& operator=(const PiMutex&) = delete;

  void lock() { HBF_CHECK(pthread_mutex_lock(&mutex_) == 0); }
  bool try_lock() { return pthread_mutex_trylock(&mutex_) == 0; }
  void unlock() { HBF_CHECK(pthread_mutex_unlock(&mutex_) == 0); }

 private:
  pthread_mutex_t mutex_;
};

}  // namespace hbf
