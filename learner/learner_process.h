#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/bus_params.h"

namespace hbf {

/// What hbf-learner is told on its command line; its hyperparameters come
/// from the run's announcement ([ddpg] and [member.N] of the config).
struct LearnerOptions {
  BusParams bus;              // the run's bus: URL, run key, receive buffer
  int member = -1;            // member id, 0..N-1
  int64_t run_id = 0;         // 0 = join the first run announced
  std::string out;            // folder for learner files ("" = run.out)
  double join_timeout_s = 0;  // 0 = wait for a run forever
  // Start from this member's own checkpoint in the run's checkpoint folder
  // when there is one (a learner restarted in the middle of a run).
  bool resume = false;
  // Seconds to wait for a lost sim to come back; negative = the run's
  // learner.rejoin_timeout_s (run_local.sh gives its own members 0).
  double rejoin_timeout_s = -1;
};

/// hbf-learner: one ensemble member (docs/protocol.md). For each step it
/// first publishes its proposal for the new observation (noise-free in test
/// episodes), then stores the shared transition and runs its replay updates
/// (the original order). A thread publishes its status heartbeat throughout,
/// also while it trains. It checkpoints on request, at the end of the run
/// and on SIGTERM, and writes per-episode statistics.
class LearnerProcess {
 public:
  explicit LearnerProcess(LearnerOptions options);
  ~LearnerProcess();

  /// Runs until the run ends. Returns the exit code (ExitCode).
  int Run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hbf
