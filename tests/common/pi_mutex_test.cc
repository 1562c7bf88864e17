#include "common/pi_mutex.h"

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "common/clock.h"
#include "tests/common/schedule_on_cpu0.h"

namespace hbf {
namespace {

void Spin(int64_t us) {
  const int64_t until = MonotonicMicros() + us;
  while (MonotonicMicros() < until) {
  }
}

// Priority inversion on one CPU: a SCHED_IDLE thread holds the lock and
// needs 100 ms of CPU to let go; a SCHED_FIFO 10 thread spins for 1.5 s; a
// SCHED_FIFO 20 thread wants the lock. Returns how long the last one
// waited, microseconds (-1: priorities refused).
template <class Mutex>
int64_t WaitOfTheHighThread() {
  Mutex mutex;
  std::atomic<int> stage{0};
  std::atomic<bool> refused{false};
  int64_t waited = 0;
  std::thread low([&] {
    if (!testing::ScheduleOnCpu0(SCHED_IDLE, 0)) refused = true;
    std::lock_guard<Mutex> lock(mutex);
    stage = 1;
    // 100 ms of CPU, counted in this thread's own CPU time.
    const double until = ThreadCpuSeconds() + 0.1;
    while (ThreadCpuSeconds() < until) {
    }
  });
  while (stage < 1 && !refused) std::this_thread::yield();
  std::thread middle([&] {
    if (!testing::ScheduleOnCpu0(SCHED_FIFO, 10)) refused = true;
    stage = 2;
    Spin(1'500'000);
  });
  while (stage < 2 && !refused) std::this_thread::yield();
  std::thread high([&] {
    if (!testing::ScheduleOnCpu0(SCHED_FIFO, 20)) refused = true;
    const int64_t start = MonotonicMicros();
    std::lock_guard<Mutex> lock(mutex);
    waited = MonotonicMicros() - start;
  });
  high.join();
  middle.join();
  low.join();
  return refused ? -1 : waited;
}

TEST(PiMutexTest, IsAMutex) {
  PiMutex mutex;
  std::condition_variable_any ready;
  int counter = 0;
  std::thread other([&] {
    for (int i = 0; i < 100000; ++i) {
      std::lock_guard<PiMutex> lock(mutex);
      counter++;
    }
    ready.notify_all();
  });
  for (int i = 0; i < 100000; ++i) {
    std::lock_guard<PiMutex> lock(mutex);
    counter++;
  }
  other.join();
  EXPECT_EQ(counter, 200000);
  EXPECT_TRUE(mutex.try_lock());
  EXPECT_FALSE(mutex.try_lock());
  mutex.unlock();
}

TEST(PiMutexTest, AnIdleHolderIsLiftedToTheWaitersPriority) {
  const int64_t pi = WaitOfTheHighThread<PiMutex>();
  if (pi < 0) GTEST_SKIP() << "real-time priorities refused (needs root)";
  // The holder inherits FIFO 20, finishes its 100 ms and lets go.
  EXPECT_LT(pi, 500'000);
  // The same with a plain mutex: the holder waits behind the spinning
  // FIFO 10 thread, which is what the control threads must never do. It
  // runs only in what the kernel keeps from real-time threads for the
  // others (5 % by RT throttling; kernels with a fair server have given it
  // more: its 100 ms took 0.79 s in one CI run, 1.35 s here), so the wait
  // is several times the priority-inheriting one, not a fixed figure.
  const int64_t plain = WaitOfTheHighThread<std::mutex>();
  EXPECT_GT(plain, 3 * pi);
  std::printf(
      "wait of the high thread: %lld us with priority inheritance, "
      "%lld us without\n",
      static_cast<long long>(pi), static_cast<long long>(plain));
}

}  // namespace
}  // namespace hbf
