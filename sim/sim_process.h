#pragma once

#include <memory>
#include <optional>
#include <string>

#include "common/settings.h"
#include "run/run_config.h"
#include "sim/resume_point.h"

namespace hbf {

/// hbf-sim: owns the environment and the experiment loop of one run, in
/// lockstep with the ensemble over LCM (docs/protocol.md):
///   announce the run; wait for the members and the arbiter; then per step
///   publish the step (transition + observation), wait for the arbiter's
///   final action, apply it; publish every episode's result; end the run.
/// It writes the run folder as it goes (docs/running.md).
class SimProcess {
 public:
  /// `settings` resolved to `config`; its INI text is the effective
  /// configuration announced to the others. With run.env = external the
  /// plant's control step fills in an empty run.control_period_ms once it
  /// has joined.
  /// With `resume` the run continues from that set (docs/resume.md):
  /// its files are cut back to it and appended to.
  SimProcess(RunConfig config, Settings settings,
             std::optional<ResumePoint> resume = std::nullopt);
  ~SimProcess();

  /// Runs the whole experiment. Returns the process exit code (ExitCode).
  /// Throws std::invalid_argument for a bad run folder or environment, and
  /// std::runtime_error when LCM cannot start.
  int Run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hbf
