#pragma once

#include <cstdint>

namespace hbf {

/// Installs SIGINT/SIGTERM/SIGHUP handlers that only record the request, so
/// a process can finish its step, write its files and exit cleanly.
void InstallStopHandlers();

/// True once a stop signal arrived.
bool StopRequested();

/// The signal that asked to stop (0 = none).
int StopSignal();

/// Monotonic time (us, MonotonicMicros()) the first stop signal arrived; 0
/// before one did.
int64_t FirstStopMicros();

/// True once a stop signal arrived at least kStopRepeatUs after the first:
/// the user asked again. Signals closer together are one request: a Ctrl-C
/// reaches every process of the terminal's group and run_local.sh passes
/// it on to hbf-sim as well.
bool StopRepeated();
inline constexpr int64_t kStopRepeatUs = 1'000'000;

}  // namespace hbf
