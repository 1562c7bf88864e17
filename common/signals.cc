#include "common/signals.h"

#include <csignal>
#include <ctime>

namespace hbf {

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
volatile std::sig_atomic_t g_stop_repeated = 0;
// Written by the handler only (signals of one process run one at a time:
// sa_mask blocks the others while it runs); 64-bit stores are single
// instructions on the platforms hbf supports.
volatile int64_t g_first_stop_us = 0;

// Async-signal-safe: clock_gettime is, MonotonicMicros() is not promised.
int64_t NowMicros() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000 + ts.tv_nsec / 1000;
}

extern "C" void RecordStop(int signal_number) {
  const int64_t now = NowMicros();
  if (g_stop_signal == 0) {
    g_first_stop_us = now;
    g_stop_signal = signal_number;
  } else if (now - g_first_stop_us >= kStopRepeatUs) {
    g_stop_repeated = 1;
  }
}

}  // namespace

void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = RecordStop;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  sigaddset(&action.sa_mask, SIGHUP);
  action.sa_flags = 0;  // no SA_RESTART: blocking waits return early
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGHUP, &action, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool StopRequested() { return g_stop_signal != 0; }

int StopSignal() { return g_stop_signal; }

int64_t FirstStopMicros() { return g_first_stop_us; }

bool StopRepeated() { return g_stop_repeated != 0; }

}  // namespace hbf
