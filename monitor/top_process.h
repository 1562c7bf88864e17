#pragma once

#include <cstdint>
#include <string>

#include "common/bus_params.h"

namespace hbf {

/// The command line of hbf-top.
struct TopOptions {
  BusParams bus;             // the run's bus: URL, run key, receive buffer
  int64_t run_id = 0;        // the run to follow, 0 = the first announced
  double interval_s = 0.25;  // seconds between frames
};

/// Listens on `options.bus` (never publishes), feeds a MonitorState with
/// every message of the protocol and draws it until q, Ctrl-C or SIGTERM.
/// Returns the exit code (0). Throws std::runtime_error when LCM cannot
/// start on the URL.
int RunTop(const TopOptions& options);

}  // namespace hbf
