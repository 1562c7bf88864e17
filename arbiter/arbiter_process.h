#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/bus_params.h"

namespace hbf {

/// What hbf-arbiter is told on its command line; the rest (strategy, ensemble
/// size, bounds, deadlines) comes from the run's announcement.
struct ArbiterOptions {
  BusParams bus;              // the run's bus: URL, run key, receive buffer
  int64_t run_id = 0;         // 0 = join the first run announced
  std::string out;            // folder for arbiter files ("" = run.out)
  double join_timeout_s = 0;  // 0 = wait for a run forever
};

/// hbf-arbiter: gathers the members' proposals for each step, runs the
/// ensemble strategy and publishes the final action (docs/protocol.md):
///  * waits for every live member up to arbiter.deadline_ms; a member whose
///    heartbeat is older than arbiter.heartbeat_timeout_ms, or that missed
///    arbiter.silent_steps steps in a row, is not waited for until it
///    speaks again;
///  * ignores (and counts) proposals for other runs, other steps, duplicates;
///  * with no usable proposal publishes the safe action and says so.
/// Per episode it writes how often each member was in the active set and
/// its moving average (arbiter.csv in the run folder).
class ArbiterProcess {
 public:
  explicit ArbiterProcess(ArbiterOptions options);
  ~ArbiterProcess();

  /// Runs until the run ends. Returns the exit code (ExitCode).
  int Run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hbf
