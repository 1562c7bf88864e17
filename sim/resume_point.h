#pragma once

#include <string>
#include <vector>

#include "common/settings.h"
#include "run/resume_set.h"
#include "run/run_config.h"
#include "run/sim_checkpoint.h"

namespace hbf {

/// Where a resumed run continues (hbf-sim --resume RUN, docs/resume.md):
/// the newest complete set of its folder and hbf-sim's part of it.
struct ResumePoint {
  std::string run_folder;
  ResumeManifest manifest;
  SimCheckpoint state;
  std::vector<std::string> passed_over;  // newer sets that were damaged
};

/// The settings of the run in `run_folder` (its config.ini), with the
/// command line's `--section.key value` pairs in `overrides` on top. A
/// resumed run keeps its configuration: only the transport's keys (lcm.*)
/// and run.progress may change; any other key given with another value is
/// refused with ConfigError naming it. Throws std::invalid_argument when the
/// folder is not a run.
Settings ResumeSettings(const std::string& run_folder,
                        const std::vector<std::string>& overrides);

/// Finds and checks where the run in `run_folder`, configured as `config`,
/// continues. Throws std::invalid_argument (bad input: exit 2, nothing in
/// the folder changed) with the reason: a completed run, a real-time or
/// plant-process run, a run of another hbf version or model, no complete
/// set (naming why each set was refused).
ResumePoint FindResumePoint(const std::string& run_folder,
                            const RunConfig& config);

}  // namespace hbf
