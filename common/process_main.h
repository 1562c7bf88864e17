#pragma once

#include <cstdio>
#include <exception>
#include <stdexcept>

#include "common/settings.h"

namespace hbf {

/// Exit codes shared by hbf's processes (docs/running.md).
enum ExitCode : int {
  kExitOk = 0,           // finished normally
  kExitFailure = 1,      // failed at run time (a peer lost, a file error)
  kExitBadInput = 2,     // bad configuration, arguments or input files
  kExitStopped = 3,      // stopped by a signal (SIGINT/SIGTERM)
  kExitMembersLost = 4,  // hbf-sim: the run completed, but not as asked
                         // (members lost for part of it, ticks skipped
                         // beyond run.max_skipped_ticks; run_local.sh's
                         // code 4 too)
};

/// Runs `body` (which returns an exit code) and turns exceptions into the
/// exit codes above, with the message on stderr prefixed by `program`.
template <class Body>
int RunMain(const char* program, Body&& body) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {  // includes ConfigError
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: failed: %s\n", program, e.what());
    return kExitFailure;
  }
}

}  // namespace hbf
