#pragma once

namespace hbf {

/// Installs SIGINT/SIGTERM/SIGHUP handlers that only record the request, so
/// a process can finish its step, write its files and exit cleanly.
void InstallStopHandlers();

/// True once a stop signal arrived.
bool StopRequested();

/// The signal that asked to stop (0 = none).
int StopSignal();

}  // namespace hbf
